"""`laplace`: a static circular droplet of liquid L1 in gas (Table 1: density ratio 1030,
viscosity ratio 1.2e4), periodic box of 4 R. The pressure jump must follow the 2D Laplace
law dp = sigma / R; the spurious velocity is reported in units of sigma / mu_l.

Status: surface tension (Adami 2010 with the corrections in surface_tension_adami2010.hpp)
gives dp within 6-10 % at R = 10-20 dx; spurious currents start near 0.06 sigma / mu_l and grow
in the gas bulk over a few viscous times, which is not yet understood (see the issue note).
"""

from __future__ import annotations

import time

from ..config import Numerics
from ..simulation import Simulation
from . import droplet
from .validation_result import ValidationResult

REFERENCE = "2D Laplace law dp = sigma / R; Adami, Hu & Adams 2010, J. Comput. Phys. 229:5011"
# Viscous times R^2 / nu_l to run: the droplet is overdamped (Oh = mu / sqrt(rho sigma R) = 5).
VISCOUS_TIMES = 1.0


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None,
        radius: float = droplet.RADIUS) -> ValidationResult:
    scene = droplet.droplet_scene("laplace", n, numerics=numerics, radius=radius)
    liquid = scene.phases[0]
    t_end = VISCOUS_TIMES * radius**2 * liquid.rho0 / liquid.mu
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)
    sim.advance_to(t_end)
    wall = time.perf_counter() - t0
    dp, p_in, p_out = droplet.pressure_jump(sim, radius, sim._solver.support)
    exact = liquid.sigma / radius
    capillary_velocity = liquid.sigma / liquid.mu
    return ValidationResult(
        name="laplace", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"|dp - sigma/R| / (sigma/R) after {VISCOUS_TIMES:g} viscous time R^2/nu_l, dp = mean p of the "
               "liquid inside R - support minus mean p of the gas beyond R + support",
        error=abs(dp - exact) / exact, reference=REFERENCE, threads=sim.threads,
        extra={"radius_m": radius, "pressure_jump_pa": dp, "laplace_pa": exact, "t_end_s": t_end,
               "spurious_velocity_over_sigma_mu": sim.max_speed() / capillary_velocity,
               "spurious_velocity_liquid_over_sigma_mu":
                   float(abs(sim.velocities[sim.phase == 0]).max()) / capillary_velocity,
               "density_ratio": liquid.rho0 / scene.phases[1].rho0,
               "viscosity_ratio": liquid.mu / scene.phases[1].mu})
