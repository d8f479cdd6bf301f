"""The delta-weighted curvature of a lattice droplet after 1-6 smoothing passes of its normals,
recomputed in NumPy from the solver's normals at the first step (R = 10, 20, 40 dx), and the
kernel's transfer function per pass for interface waves. Prints what README and
surface_tension_adami2010.hpp quote; output: curvature_bias.txt beside this file.

    python results/accuracy/surface_delta/curvature_bias.py
"""
import numpy as np
from scipy.spatial import cKDTree

from sphstudy import _core
from sphstudy.cases import droplet
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

Q = _core.KernelKind.QUINTIC


def smooth(x, V, nrm, valid, s, tree):
    out = nrm.copy()
    for a in np.nonzero(nrm[:, 2] > 0)[0]:
        nb = np.array(tree.query_ball_point(x[a], s))
        nb = nb[valid[nb]]
        if len(nb) == 0:
            continue
        w = _core.kernel_values(Q, s, np.ascontiguousarray(np.hypot(*(x[a] - x[nb]).T)), False) * V[nb]
        v = (w[:, None] * nrm[nb, :2]).sum(0)
        if np.hypot(*v) > 0:
            out[a, :2] = v / np.hypot(*v)
    return out


def curvature(x, V, nrm, valid, s, tree):
    """div n by the tensor form G A^-1 over neighbours with a valid normal."""
    kap = np.zeros(len(x))
    for a in np.nonzero((nrm[:, 2] > 0) & ((nrm[:, 0] != 0) | (nrm[:, 1] != 0)))[0]:
        nb = np.array([b for b in tree.query_ball_point(x[a], s) if b != a and valid[b]])
        if len(nb) == 0:
            continue
        d = x[a] - x[nb]
        g = (_core.kernel_values(Q, s, np.ascontiguousarray(np.hypot(d[:, 0], d[:, 1])), True) * V[nb])[:, None] * d
        kap[a] = np.trace(((nrm[nb, :2] - nrm[a, :2]).T @ g) @ np.linalg.inv((-d).T @ g))
    return kap


for n in (10, 20, 40):
    sim = Simulation(droplet.droplet_scene("laplace", n, radius=droplet.RADIUS, at_laplace=True), threads=1)
    sim.step()
    nrm = np.asarray(sim._solver.interface_normals).reshape(-1, 3)
    valid = np.asarray(sim._solver.interface_valid).astype(bool)
    x, V, s = sim.positions.copy(), sim.volume.copy(), sim._solver.support
    tree = cKDTree(x)
    w = nrm[:, 2] * V
    delta_integral = w.sum() / (2 * np.pi * droplet.RADIUS)
    # the solver's normals have had its passes already: start again from one
    one = Simulation(droplet.droplet_scene("laplace", n, radius=droplet.RADIUS, at_laplace=True,
                                           numerics=Numerics(normal_smoothing_passes=1)), threads=1)
    one.step()
    nrm = np.asarray(one._solver.interface_normals).reshape(-1, 3)
    row = []
    for passes in range(1, 7):
        if passes > 1:
            nrm = smooth(x, V, nrm, valid, s, tree)
        k = curvature(x, V, nrm, valid, s, tree)
        row.append(f"{passes}: {np.sum(w * -k) / w.sum() * droplet.RADIUS * delta_integral:.4f}")
    print(f"R = {n} dx, delta integral {delta_integral:.4f}; (sum delta V kappa) R / (2 pi R) by passes:", ", ".join(row))

i, j = np.meshgrid(np.arange(-4, 5), np.arange(-4, 5))
W = _core.kernel_values(Q, 3.0, np.ascontiguousarray(np.hypot(i, j).ravel().astype(float)), False)
W /= W.sum()
for lam in (6, 8, 10, 16, 32):
    print(f"wavelength {lam} dx: curvature kept per pass {np.sum(W * np.cos(2 * np.pi / lam * i.ravel())):.3f}")
