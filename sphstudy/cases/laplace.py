"""`laplace`: a static circular droplet of liquid L1 in gas (Table 1: density ratio 1030,
viscosity ratio 1.2e4), periodic box of 4 R. The pressure jump must follow the 2D Laplace
law dp = sigma / R; the spurious velocity is reported in units of sigma / mu_l.

Two droplets are run at the same spacing dx = R / n: radius R (n particles across) and R / 2
(n / 2 across); `error` is the larger of their two errors.
"""

from __future__ import annotations

import time

import numpy as np

from ..config import Numerics
from ..simulation import Simulation
from . import droplet
from .validation_result import ValidationResult

REFERENCE = "2D Laplace law dp = sigma / R; Adami, Hu & Adams 2010, J. Comput. Phys. 229:5011"
# Viscous times R^2 / nu_l to run: the droplet is overdamped (Oh = mu / sqrt(rho sigma R) = 5).
VISCOUS_TIMES = 1.0


STARTS = ("answer", "gas")


def run_one(n: int, radius: float, threads=None, numerics: Numerics | None = None, start: str = "answer") -> dict:
    scene = droplet.droplet_scene("laplace", n, numerics=numerics, radius=radius, at_laplace=start == "answer")
    liquid = scene.phases[0]
    t_end = VISCOUS_TIMES * radius**2 * liquid.rho0 / liquid.mu
    sim = Simulation(scene, threads=threads)
    sim.advance_to(t_end)
    dp, _, _ = droplet.pressure_jump(sim, radius, sim._solver.support)
    exact = liquid.sigma / radius
    u_cap = liquid.sigma / liquid.mu
    speed = np.hypot(sim.velocities[:, 0], sim.velocities[:, 1])
    return {"n": n, "radius_m": radius, "particles": sim.n_particles, "steps": sim.steps, "t_end_s": t_end,
            "pressure_jump_pa": dp, "laplace_pa": exact, "error": abs(dp - exact) / exact,
            "spurious_max_over_sigma_mu": float(speed.max() / u_cap),
            "spurious_rms_over_sigma_mu": float(np.sqrt(np.mean(speed**2)) / u_cap),
            "spurious_max_liquid_over_sigma_mu": float(speed[sim.phase == 0].max() / u_cap),
            "threads": sim.threads, "density_ratio": liquid.rho0 / scene.phases[1].rho0,
            "viscosity_ratio": liquid.mu / scene.phases[1].mu}


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None,
        radius: float = droplet.RADIUS, start: str = "answer") -> ValidationResult:
    """``start`` "answer": the liquid at sigma / R above the gas; "gas": at the gas pressure, so
    that surface tension must produce the jump."""
    if start not in STARTS:
        raise ValueError(f"start = {start!r} is unknown: allowed {', '.join(STARTS)}")
    if n < 8:
        raise ValueError(f"n = {n} is out of range for laplace: allowed >= 8 (the half-radius droplet gets n / 2)")
    t0 = time.perf_counter()
    big = run_one(n, radius, threads, numerics, start)
    small = run_one(n // 2, radius * (n // 2) / n, threads, numerics, start)
    wall = time.perf_counter() - t0
    return ValidationResult(
        name="laplace", n=n, particles=big["particles"] + small["particles"], steps=big["steps"] + small["steps"],
        wall_s=wall,
        metric=f"max over radii R and R/2 of |dp - sigma/R| / (sigma/R) after {VISCOUS_TIMES:g} viscous time "
               "R^2/nu_l; dp = mean p of the liquid inside R - support minus that of the gas beyond R + support",
        error=max(big["error"], small["error"]), reference=REFERENCE, threads=big["threads"],
        extra={"start": start, "radius_m": radius, "error_R": big["error"], "error_R_half": small["error"],
               "spurious_velocity_over_sigma_mu": big["spurious_max_over_sigma_mu"],
               "spurious_rms_over_sigma_mu": big["spurious_rms_over_sigma_mu"],
               "spurious_velocity_liquid_over_sigma_mu": big["spurious_max_liquid_over_sigma_mu"],
               "runs": [big, small]})
