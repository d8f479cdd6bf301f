"""`poiseuille`: body-force-driven channel flow between no-slip walls (Morris et al. 1997)."""

from __future__ import annotations

import time

import numpy as np

from ..simulation import Simulation
from . import channel
from .validation_result import ValidationResult

REFERENCE = "Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214, Eq. 21 (transient series)"
# Comparison times [s]: the start-up at 2 %, 10 % and 50 % of the viscous time L^2 / nu and
# the steady state (the slowest series term has decayed to e^-20).
TIMES = (0.02, 0.1, 0.5, 2.0)


def build_scene(n: int = 20, numerics=None, p_back: float = 0.0):
    return channel.channel_scene("poiseuille", n, channel.F_BODY, 0.0, numerics, p_back)


def profile_errors(sim: Simulation, exact, times, u_scale: float) -> dict:
    """Advances through `times`, returning max |u - u_exact| / u_scale over fluid particles at each."""
    errors = {}
    for t in times:
        sim.advance_to(t)
        fluid = sim.fluid
        y = sim.positions[fluid, 1]
        u = sim.velocities[fluid, 0]
        errors[t] = float(np.max(np.abs(u - exact(y, t))) / u_scale)
    return errors


def run_channel(scene, n: int, exact, u_scale: float, scale_name: str, reference: str,
                threads=None) -> ValidationResult:
    """Runs a channel scene through TIMES and compares its profile with `exact`."""
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)
    errors = profile_errors(sim, exact, TIMES, u_scale)
    wall = time.perf_counter() - t0
    return ValidationResult(
        name=scene.name, n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"max |u - u_exact| / {scale_name} over fluid particles at steady state (t = 2 s = 2 L^2/nu)",
        error=errors[TIMES[-1]], reference=reference, threads=sim.threads,
        extra={"viscosity": scene.numerics.viscosity, "kernel": scene.numerics.kernel, "p_back_pa": scene.p_back,
               "transient_errors": {f"{t:g}": e for t, e in errors.items()}, f"{scale_name}_m_s": u_scale,
               "max_transient_error": max(errors.values())})


def run(n: int = 20, threads: int | None = None, numerics=None, p_back: float = 0.0) -> ValidationResult:
    u_max = channel.F_BODY * channel.L**2 / (8 * channel.NU)
    return run_channel(build_scene(n, numerics, p_back), n, channel.poiseuille_exact, u_max, "u_max", REFERENCE,
                       threads)
