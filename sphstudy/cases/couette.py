"""`couette`: start-up of plane Couette flow, top wall moving (Morris et al. 1997)."""

from __future__ import annotations

import time

from ..simulation import Simulation
from . import channel
from .poiseuille import TIMES, profile_errors
from .validation_result import ValidationResult

REFERENCE = "Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214, Eq. 22 (transient series)"


def build_scene(n: int = 20, numerics=None, p_back: float = 0.0):
    return channel.channel_scene("couette", n, 0.0, channel.U_WALL, numerics, p_back)


def run(n: int = 20, threads: int | None = None, numerics=None, p_back: float = 0.0) -> ValidationResult:
    scene = build_scene(n, numerics, p_back)
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)
    errors = profile_errors(sim, channel.couette_exact, TIMES, channel.U_WALL)
    wall = time.perf_counter() - t0
    return ValidationResult(
        name="couette", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric="max |u - u_exact| / U_wall over fluid particles at steady state (t = 2 s = 2 L^2/nu)",
        error=errors[TIMES[-1]], reference=REFERENCE,
        threads=sim.threads,
        extra={"viscosity": scene.numerics.viscosity, "kernel": scene.numerics.kernel, "p_back_pa": p_back,
               "transient_errors": {f"{t:g}": e for t, e in errors.items()},
               "max_transient_error": max(errors.values())})
