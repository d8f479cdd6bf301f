"""`outlet_reflection`: a plane sound pulse in gas runs into the outlet; how much comes back?

A right-running Gaussian pulse p' = A exp(-((x - x0) / s)^2), u' = p' / (rho0 c) (a simple
wave of linear acoustics) starts in a gas slab, periodic across, with a no-slip wall at its
left end and the outlet at its right end. A probe line between the pulse and the outlet sees
the incident pulse pass, then whatever the outlet sends back. The reflection coefficient is
the reflected extreme over the incident peak, signed: a constant-pressure outlet (p = p_back,
the paper's) reflects a pressure pulse inverted, R = -1 in theory; a non-reflecting outlet
gives R = 0. The headline error is |R| for the characteristic outlet; both are reported.

Set-up (lengths in units of the pulse width s, n = s / dx): slab [0, 20 s], pulse at x0 = 8 s,
probe at 14 s, outlet at 20 s. The incident pulse passes the probe at t = 6 s / c, meets the
outlet at 12 s / c, and a reflection is back at the probe at 18 s / c; the run ends at 24 s / c.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..config import KIND_CODES, Numerics, OpenBoundaries, OutletSpec, Phase, Scene
from ..geometry import lattice, particle_block, stack_blocks, wall_layers
from ..simulation import Simulation
from .validation_result import ValidationResult

REFERENCE = ("linear acoustics: a plane wave meeting p = p_back reflects with R = -1; the outgoing "
             "characteristic J = rho0 c u' + p' leaves without reflection (Lastiwka, Basa & Quinlan 2009; "
             "Negi, Ramachandran & Haftu 2020)")
RHO0, C, MU = 1.204, 340.0, 1.72e-5  # air [kg/m^3, m/s, Pa s]
PULSE_WIDTH = 1e-3  # s [m]
AMPLITUDE = 0.005 * RHO0 * C**2  # A [Pa]: a 0.5 % density change, linear
P_BACK = 0.05 * RHO0 * C**2  # [Pa]
SLAB, X0, PROBE = 20.0, 8.0, 14.0  # in units of s
ROWS = 8  # periodic rows across the slab (>= 3 supports of 3 dx with a margin)
OUTLETS = ("characteristic", "pressure")


def build_scene(n: int = 10, outlet: str = "characteristic", numerics: Numerics | None = None) -> Scene:
    if outlet not in OUTLETS:
        raise ValueError(f"outlet = {outlet!r} is unknown: allowed {', '.join(OUTLETS)}")
    numerics = numerics or Numerics()
    dx = PULSE_WIDTH / n
    length = SLAB * PULSE_WIDTH
    height = max(ROWS, int(math.ceil(3 * numerics.support_over_dx)) + 1) * dx
    layers = wall_layers(numerics.support_over_dx)
    buffer_len = (layers + 1) * dx
    gas = lattice(0.0, length, 0.0, height, dx)
    p1 = AMPLITUDE * np.exp(-(((gas[:, 0] - X0 * PULSE_WIDTH) / PULSE_WIDTH) ** 2))
    fluid = particle_block(gas, KIND_CODES["fluid"], RHO0 + p1 / C**2)
    fluid["velocities"][:, 0] = p1 / (RHO0 * C)
    wall = particle_block(lattice(-layers * dx, 0.0, 0.0, height, dx), KIND_CODES["wall"], RHO0)
    buffer = particle_block(lattice(length, length + buffer_len, 0.0, height, dx), KIND_CODES["outflow"], RHO0)
    parts = stack_blocks([fluid, wall, buffer])
    if outlet == "characteristic":
        spec = OutletSpec((length, 0.0), (1.0, 0.0), buffer_len, characteristic=True, relax_time=2 * length / C)
    else:
        spec = OutletSpec((length, 0.0), (1.0, 0.0), buffer_len)
    margin = 2 * numerics.support_over_dx * dx
    return Scene(
        name="outlet_reflection", dx=dx, domain_lo=(-layers * dx - margin, 0.0),
        domain_hi=(length + buffer_len + 2 * margin, height), periodic=(False, True),
        phases=(Phase("air", rho0=RHO0, c=C, mu=MU, gamma=1.0),),
        positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"],
        kind=parts["kind"], density=parts["density"], wall_velocity=parts["wall_velocity"],
        p_back=P_BACK, numerics=numerics, open_boundaries=OpenBoundaries(outlet=spec))


def probe_history(sim: Simulation, samples: int = 240) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and the mean p - p_back [Pa] of the fluid within dx of the probe line."""
    t_end = 2 * (SLAB - X0) * PULSE_WIDTH / C
    times, dp = [], []
    for k in range(samples + 1):
        sim.advance_to(k * t_end / samples)
        fluid = sim.fluid
        near = fluid & (np.abs(sim.positions[:, 0] - PROBE * PULSE_WIDTH) < sim.scene.dx)
        times.append(sim.time)
        dp.append(float(sim.pressure[near].mean() - P_BACK))
    return np.array(times), np.array(dp)


def reflection(times: np.ndarray, dp: np.ndarray) -> tuple[float, float]:
    """(incident peak [Pa], signed reflected extreme / incident peak)."""
    t_outlet = (SLAB - X0) * PULSE_WIDTH / C  # the pulse centre meets the outlet
    incident = dp[times < t_outlet]
    back = dp[times > t_outlet + 2 * PULSE_WIDTH / C]  # the incident tail has passed the probe
    peak = float(incident.max())
    k = int(np.argmax(np.abs(back)))
    return peak, float(back[k]) / peak


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None) -> ValidationResult:
    t0 = time.perf_counter()
    results, particles, steps = {}, 0, 0
    for outlet in OUTLETS:
        sim = Simulation(build_scene(n, outlet, numerics), threads=threads)
        times, dp = probe_history(sim)
        results[outlet] = reflection(times, dp)
        particles, steps = max(particles, sim.n_particles), steps + sim.steps
    peak, r = results["characteristic"]
    return ValidationResult(
        name="outlet_reflection", n=n, particles=particles, steps=steps, wall_s=time.perf_counter() - t0,
        metric="|reflected extreme / incident peak| of a plane pressure pulse at the characteristic outlet",
        error=abs(r), reference=REFERENCE, threads=threads or 0,
        extra={"reflection_characteristic": r, "reflection_pressure_outlet": results["pressure"][1],
               "incident_peak_pa": peak, "incident_amplitude_pa": AMPLITUDE,
               "incident_peak_pressure_outlet_pa": results["pressure"][0]})
