"""`open_channel`: gas driven through a plane channel from a velocity inlet to the open outlet.

Gas (c = 340 m/s, gamma = 1) starts at rest between no-slip walls y = 0 and y = H; from t = 0 an
inflow buffer pushes it in at the bulk speed U_b = 0.15 c (Mach 0.15) and the characteristic
outlet lets it out at x = L. Three answers are known:

* the start: a piston started impulsively at U into gas at rest sends a simple wave whose
  plateau, for gamma = 1 (constant sound speed), has u = c ln(rho / rho0), so
  p' = rho0 c^2 (exp(U / c) - 1), 1.08 rho0 c U at Mach 0.15 (rho c U in linear acoustics; the
  rho c U / 2 of an atomizer's start is a velocity jump U shared by two waves);
* the developed profile u = 1.5 U (1 - (2 y / H - 1)^2) with the local bulk speed U;
* the pressure gradient dp/dx = -12 mu U / H^2. The gas is compressible: the mass flux
  rho0 U_b H is the same at every section, so the local bulk speed is U = rho0 U_b / rho(x).

Re = U_b H / nu = 40 (nu chosen so that the flow settles within the run: the slowest viscous
mode decays as exp(-pi^2 nu t / H^2), to 6e-4 by t_end) and L = 6 H keep the pressure drop to
4 % of rho0 c^2. n counts particles across H. The run reports the profile error against the
local exact profile in 4 H <= x <= 5 H, the pressure gradient over 2 H <= x <= 5 H against
12 mu U / H^2 with U from the mean density there, the first pulse against the piston value, and
the change of the particle count over the second half of the run (the gradient and the count
over the second half's 10 samples).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..config import KIND_CODES, InflowSpec, Numerics, OpenBoundaries, OutletSpec, Phase, Scene
from ..geometry import lattice, particle_block, stack_blocks, wall_layers
from ..simulation import Simulation
from .validation_result import ValidationResult

#: Particle shifting as in the atomizer's quiet scheme (zeroed beside walls and buffers): without
#: it the gas rows disorder and the profile is noisy (n = 10: 15 % against 7 %, measured).
DEFAULT_NUMERICS = Numerics(shifting=2.0)
REFERENCE = ("plane Poiseuille flow u = 1.5 U (1 - (2y/H - 1)^2), dp/dx = -12 mu U / H^2, with the local bulk "
             "speed of a compressible channel; the isothermal piston wave p' = rho0 c^2 (exp(U/c) - 1)")
RHO0, C = 1.204, 340.0
H = 2e-3  # channel height [m]
LENGTH = 6.0  # L / H
MACH, REYNOLDS = 0.15, 40.0
U_B = MACH * C
MU = RHO0 * U_B * H / REYNOLDS
# A quarter of the dynamic pressure: the background pressure times the zeroth-order residue of
# rows sliding past each other is a drag (Wang & Hu 2025; the poiseuille case). Single snapshots
# at n = 20 gave the pressure gradient 11 % too steep with p_back = rho U_b^2, 1.0 % with a
# quarter of it and 3.4 % with none; averaged over the second half it was 9 % with a quarter.
# The cause was shifting beside the outlet: left alone within three supports of it
# (Solver::apply_shifting), the gradient is 0.3 % (n = 10) and 1.1 % (n = 20) too steep.
P_BACK = 0.25 * RHO0 * U_B**2
T_END = 0.75 * H**2 / (MU / RHO0)  # 1.18 ms: the slowest viscous mode has decayed to exp(-0.75 pi^2)
PULSE_X = 2.0  # x / H of the pulse probe


def piston_pressure(U: float = U_B) -> float:
    """Plateau of the simple wave of an impulsive piston at U into gas at rest, gamma = 1 [Pa]."""
    return RHO0 * C**2 * math.expm1(U / C)


def channel_with_open_ends(name: str, dx: float, length: float, height: float, interior: list[dict],
                           phase: Phase, p_back: float, numerics: Numerics, inflow_speed=0.0) -> Scene:
    """A plane channel 0 <= y <= height between no-slip walls, holding the particle blocks
    ``interior`` (its fluid, and any body in it) over 0 <= x <= length, with an inflow buffer
    upstream of x = 0 moving at ``inflow_speed`` [m/s] (a number, or a function of y) and the
    characteristic outlet at x = length."""
    layers = wall_layers(numerics.support_over_dx)
    buffer_len = (layers + 1) * dx
    inflow_xy = lattice(-buffer_len, 0.0, 0.0, height, dx)
    u_in = inflow_speed(inflow_xy[:, 1]) if callable(inflow_speed) else np.full(len(inflow_xy), float(inflow_speed))
    inflow = particle_block(inflow_xy, KIND_CODES["inflow"], phase.rho0)
    inflow["velocities"][:, 0] = inflow["wall_velocity"][:, 0] = u_in
    outflow = particle_block(lattice(length, length + buffer_len, 0.0, height, dx), KIND_CODES["outflow"], phase.rho0)
    x0, x1 = -buffer_len - layers * dx, length + buffer_len + layers * dx
    walls = [particle_block(lattice(x0, x1, -layers * dx, 0.0, dx), KIND_CODES["wall"], phase.rho0),
             particle_block(lattice(x0, x1, height, height + layers * dx, dx), KIND_CODES["wall"], phase.rho0)]
    parts = stack_blocks([*interior, inflow, outflow, *walls])
    margin = 2 * numerics.support_over_dx * dx
    boundaries = OpenBoundaries(
        inflows=(InflowSpec(0, (0.0, 0.0), (1.0, 0.0), buffer_len),),
        outlet=OutletSpec((length, 0.0), (1.0, 0.0), buffer_len, characteristic=True,
                          relax_time=2 * length / phase.c))
    return Scene(
        name=name, dx=dx, domain_lo=(x0 - margin, -layers * dx - margin),
        domain_hi=(x1 + margin, height + layers * dx + margin), phases=(phase,),
        positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"],
        kind=parts["kind"], density=parts["density"], wall_velocity=parts["wall_velocity"],
        p_back=p_back, numerics=numerics, open_boundaries=boundaries)


def build_scene(n: int = 20, numerics: Numerics | None = None) -> Scene:
    numerics = numerics or DEFAULT_NUMERICS
    dx = H / n
    L = LENGTH * H
    fluid = particle_block(lattice(0.0, L, 0.0, H, dx), KIND_CODES["fluid"], RHO0)
    return channel_with_open_ends("open_channel", dx, L, H, [fluid], Phase("gas", rho0=RHO0, c=C, mu=MU, gamma=1.0),
                                  P_BACK, numerics, inflow_speed=U_B)


def section(sim: Simulation, x_lo: float, x_hi: float) -> np.ndarray:
    """Fluid particles with x_lo <= x / H < x_hi."""
    x = sim.positions[:, 0] / H
    return sim.fluid & (x >= x_lo) & (x < x_hi)


def run(n: int = 20, threads: int | None = None, numerics: Numerics | None = None) -> ValidationResult:
    t0 = time.perf_counter()
    scene = build_scene(n, numerics)
    sim = Simulation(scene, threads=threads)
    dx = scene.dx
    # The first pulse: the section mean of p - p_back at x = 2 H until the front has run 2 H past.
    pulse = 0.0
    t_pulse = (PULSE_X + 2.0) * H / C
    samples = 40
    for k in range(1, samples + 1):
        sim.advance_to(k * t_pulse / samples)
        near = section(sim, PULSE_X - 0.5 * dx / H, PULSE_X + 0.5 * dx / H)
        pulse = max(pulse, float(sim.pressure[near].mean() - P_BACK))
    counts, slopes = [], []
    for k in range(1, 21):
        sim.advance_to(t_pulse + k * (T_END - t_pulse) / 20)
        counts.append(int(sim.fluid.sum()))
        if k > 10:  # the pressure gradient, averaged over the second half: the particles' pressure
            # noise moves a single snapshot's fit by several per cent
            sel = section(sim, 2.0, 5.0)
            slopes.append(float(np.polyfit(sim.positions[sel, 0], sim.pressure[sel], 1)[0]))
    second_half = np.array(counts[10:])
    count_change = float(second_half.max() - second_half.min()) / float(second_half.mean())
    # Developed profile against the local exact one, in rows of one dx across the channel (the
    # mean of a row over the section: particle noise is not the profile), and particle by particle.
    sel = section(sim, 4.0, 5.0)
    y = sim.positions[sel, 1]
    rho_mid = float(sim.density[sel].mean())
    U_local = RHO0 * U_B / rho_mid
    u_exact = 1.5 * U_local * (1.0 - (2.0 * y / H - 1.0) ** 2)
    du = sim.velocities[sel, 0] - u_exact
    rows = np.minimum((y / dx).astype(int), n - 1)
    row_error = np.array([du[rows == k].mean() for k in range(n) if np.any(rows == k)])
    profile_error = float(np.max(np.abs(row_error)) / (1.5 * U_local))
    particle_error = float(np.max(np.abs(du)) / (1.5 * U_local))
    # Pressure gradient: least-squares line through the particles' p(x) over 2 H <= x <= 5 H.
    sel = section(sim, 2.0, 5.0)
    slope = float(np.mean(slopes))
    U_grad = RHO0 * U_B / float(sim.density[sel].mean())
    grad_exact = -12.0 * MU * U_grad / H**2
    return ValidationResult(
        name="open_channel", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=time.perf_counter() - t0,
        metric="max over rows of one dx of |mean u - u_exact| / u_max in 4 H <= x <= 5 H at t_end (developed "
               "profile, local bulk speed)",
        error=profile_error, reference=REFERENCE, threads=sim.threads,
        extra={"profile_error_max_particle": particle_error, "pressure_gradient_pa_per_m": slope,
               "pressure_gradient_spread": float(np.std(slopes) / abs(np.mean(slopes))), "pressure_gradient_exact_pa_per_m": grad_exact,
               "pressure_gradient_error": abs(slope / grad_exact - 1.0),
               "first_pulse_pa": pulse, "piston_pulse_pa": piston_pressure(),
               "first_pulse_error": abs(pulse / piston_pressure() - 1.0),
               "fluid_count_change_second_half": count_change, "t_end_s": T_END,
               "mach": MACH, "reynolds": REYNOLDS})
