"""`hagen_poiseuille`: body-force-driven flow in the centre slice of a pipe of radius R (walls at
y = +-R). With the cylindrical viscous correction (Eqs. 11-12) the steady profile must be the
pipe's u = G (R^2 - y^2) / (4 mu); without it the planar channel's G (R^2 - y^2) / (2 mu).
Both are run; `error` is the corrected one. Near the axis eps_y = 1 - exp(-y^2/h^2) switches the
correction off, so the error there is reported against y / h.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..config import SliceTerms
from ..simulation import Simulation
from . import channel
from .validation_result import ValidationResult

REFERENCE = "Hagen-Poiseuille pipe flow u = G (R^2 - r^2) / (4 mu); planar channel G (R^2 - y^2) / (2 mu)"
R = 0.5 * channel.L
T_END = 1.5  # [s]: 6 R^2 / nu, the slowest start-up mode (lambda_1 = 2.405) has decayed to e^-35


def build_scene(n: int = 40, numerics=None, corrected: bool = True, damping: float = 3.0):
    """n particle rows across the diameter (n / 2 across the radius); `damping` is h/dx of eps_y."""
    scene = channel.channel_scene("hagen_poiseuille", n, channel.F_BODY, 0.0, numerics)
    return dataclasses.replace(scene, slice_terms=SliceTerms(cylindrical_viscosity=corrected, axis_y=R,
                                                             axis_damping_over_dx=damping))


def pipe_profile(r):
    return channel.F_BODY * (R**2 - r**2) / (4 * channel.NU)


def planar_profile(r):
    return channel.F_BODY * (R**2 - r**2) / (2 * channel.NU)


def steady_error(n, numerics, corrected, threads, damping=3.0):
    sim = Simulation(build_scene(n, numerics, corrected, damping), threads=threads)
    sim.advance_to(T_END)
    f = sim.fluid
    r = sim.positions[f, 1] - R
    u = sim.velocities[f, 0]
    exact = pipe_profile(r) if corrected else planar_profile(r)
    scale = float(exact.max())
    err = np.abs(u - exact) / scale
    h = sim._solver.support
    bands = {}
    for lo, hi in ((0, 0.5), (0.5, 1), (1, 2), (2, np.inf)):
        m = (np.abs(r) / h >= lo) & (np.abs(r) / h < hi)
        if m.any():
            bands[f"{lo:g}-{hi:g}"] = float(err[m].max())
    return sim, float(err.max()), bands


# h of eps_y in dx for this case. The paper's h = 3 dx switches the correction off over a band
# where (1/y) du/dy is as large as the Laplacian itself: 26 % / 9.6 % error at 10 / 20 particles
# across the radius. At h = dx: 5.5 % / 1.8 %; at h = 0.5 dx: 1.9 % / 0.66 %.
DAMPING_OVER_DX = 0.5


def run(n: int = 40, threads: int | None = None, numerics=None) -> ValidationResult:
    t0 = time.perf_counter()
    sim, err_pipe, bands = steady_error(n, numerics, True, threads, DAMPING_OVER_DX)
    _, err_paper_damping, _ = steady_error(n, numerics, True, threads, 3.0)
    _, err_planar, _ = steady_error(n, numerics, False, threads)
    wall = time.perf_counter() - t0
    return ValidationResult(
        name="hagen_poiseuille", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"max |u - u_pipe| / u_pipe_max at t = {T_END} s with the cylindrical correction "
               f"(eps_y with h = {DAMPING_OVER_DX:g} dx)",
        error=err_pipe, reference=REFERENCE, threads=sim.threads,
        extra={"particles_across_radius": n // 2, "error_planar_without_correction": err_planar,
               "error_with_paper_damping_h_3dx": err_paper_damping, "axis_damping_over_dx": DAMPING_OVER_DX,
               "error_by_abs_y_over_h": bands,
               "u_max_pipe_m_s": float(pipe_profile(0.0)), "u_max_planar_m_s": float(planar_profile(0.0))})
