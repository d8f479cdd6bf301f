"""The transport-velocity formulation (Adami, Hu & Adams 2013), `Numerics.transport_velocity`.

The core's push and drift are compared with the formulas evaluated here, in NumPy over a SciPy
k-d tree, on a disordered periodic box; then what the push is for (it evens out the particles)
and what it must not do (create momentum, break a resumed run, cost a run that leaves it off).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sphstudy.cases import taylor_green
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

N = 24  # particles across the unit box


def disordered_box(factor: float, seed: int = 1, velocity: float = 0.0) -> Simulation:
    """A periodic box of one fluid, its lattice jittered by 0.1 dx, uniform masses."""
    scene = taylor_green.build_scene(N, Numerics(transport_velocity=factor), p_back=0.0)
    rng = np.random.default_rng(seed)
    pos = (scene.positions + rng.normal(0.0, 0.1 / N, scene.positions.shape)) % 1.0
    vel = velocity * rng.normal(size=pos.shape)
    scene = dataclasses.replace(scene, positions=pos, velocities=vel, density=np.full(len(pos), taylor_green.RHO0))
    sim = Simulation(scene, threads=1)
    sim.mass[:] = taylor_green.RHO0 / N**2  # uniform: the masses the start chose undo the jitter
    sim.step()
    return sim


def quintic_gradient_pairs(xy: np.ndarray, h: float):
    """Pairs (i, j) within the support and grad_i W_ij, periodic unit box."""
    tree = cKDTree(xy, boxsize=1.0)
    pairs = tree.query_pairs(3.0 * h, output_type="ndarray")
    i, j = pairs.T
    d = xy[i] - xy[j]
    d -= np.round(d)
    r = np.hypot(d[:, 0], d[:, 1])
    q = r / h
    bracket = sum(c * np.maximum(a - q, 0.0) ** 4 for a, c in ((3, 1), (2, -6), (1, 15)))
    dW_dr = -5.0 * 7.0 / (478.0 * np.pi * h**3) * bracket
    return i, j, d * (dW_dr / r)[:, None]


def test_push_is_the_background_pressure_sum():
    sim = disordered_box(1.0)
    i, j, grad = quintic_gradient_pairs(sim.positions % 1.0, 1.0 / N)
    V = sim.volume
    w = (V[i] ** 2 + V[j] ** 2)[:, None] * grad
    s = np.zeros((sim.n_particles, 2))
    np.add.at(s, i, w)
    np.add.at(s, j, -w)
    p_b = 1.0 * taylor_green.RHO0 * taylor_green.C0**2
    expected = -p_b / sim.mass[:, None] * s
    got = np.asarray(sim._solver.transport_acc)
    # Round-off of sums of ~50 terms of either sign (measured 2.4e-15 of the largest).
    assert np.max(np.abs(got - expected)) < 1e-12 * np.max(np.abs(expected))


def test_drift_moves_particles_at_the_transport_velocity():
    sim = disordered_box(1.0, velocity=0.3)
    x0, v0, a0 = sim.positions.copy(), sim.velocities.copy(), sim.accelerations.copy()
    push, dt = np.asarray(sim._solver.transport_acc).copy(), sim.dt
    sim.step()
    moved = sim.positions - x0
    moved -= np.round(moved)
    expected = dt * (v0 + 0.5 * dt * a0 + 0.5 * dt * push)
    assert np.max(np.abs(moved - expected)) < 1e-12 * np.max(np.abs(expected))
    # Without the push the drift would differ by (dt^2 / 2) a_b, far above that round-off.
    assert np.max(np.abs(0.5 * dt * dt * push)) > 1e3 * 1e-12 * np.max(np.abs(expected))


def test_stress_term_conserves_momentum():
    sim = disordered_box(1.0, velocity=0.3)
    p0 = np.sum(sim.mass[:, None] * sim.velocities, axis=0)
    for _ in range(50):
        sim.step()
    p1 = np.sum(sim.mass[:, None] * sim.velocities, axis=0)
    scale = np.sum(sim.mass * np.hypot(*sim.velocities.T))
    # Every pair term is antisymmetric: what is left is round-off.
    assert np.max(np.abs(p1 - p0)) < 1e-12 * scale


def test_push_evens_out_a_jittered_box():
    """Density spread after 200 steps of a jittered box at rest: the push moves particles from
    where they crowd. Measured 4.6e-3 without it, 3.4e-3 with F = 1 and 2.1e-3 with F = 5 (0.46
    of it); the bound leaves room for a build's round-off to move the jittered start's path."""
    spread = {}
    for factor in (0.0, 5.0):
        sim = disordered_box(factor)
        for _ in range(200):
            sim.step()
        spread[factor] = np.std(sim.density) / np.mean(sim.density)
    assert spread[5.0] < 0.7 * spread[0.0]


def test_off_means_no_push():
    sim = disordered_box(0.0, velocity=0.3)
    for _ in range(5):
        sim.step()
    assert not np.any(np.asarray(sim._solver.transport_acc))


def test_resumed_run_repeats_the_uninterrupted_one(assert_resume_repeats):
    # The push a_b of the last evaluation is state: the next drift uses it.
    assert_resume_repeats(disordered_box(1.0, velocity=0.3))


def test_factor_out_of_range_is_refused():
    with pytest.raises(ValueError, match="transport_velocity"):
        Numerics(transport_velocity=-1.0)
