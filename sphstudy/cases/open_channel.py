"""`open_channel`: gas driven through a plane channel from a velocity inlet to the open outlet.

Gas (c = 340 m/s, gamma = 1) starts at rest between no-slip walls y = 0 and y = H; from t = 0 an
inflow buffer pushes it in at the bulk speed U_b = 0.15 c (Mach 0.15) and the characteristic
outlet lets it out at x = L. Three answers are known:

* the start. The inflow buffer is a lattice of spacing dx at rho0 crossing the inlet plane at
  U_b, so it imposes the mass flux rho0 U_b, not the velocity: the gas behind the first wave is
  compressed to rho1 = r rho0 and moves at u1 = U_b / r. For gamma = 1 (constant sound speed)
  the simple wave has u1 = c ln r, so r ln r = U_b / c and p' = rho0 c^2 (r - 1): 0.868 of the
  impulsive piston's rho0 c^2 (exp(U_b / c) - 1) at Mach 0.15 (both rho c U in linear
  acoustics; the rho c U / 2 of an atomizer's start is a velocity jump U shared by two waves).
  At Mach 0.3 the first is 24 % below the second, which tells which boundary condition the
  buffer is;
* the developed profile u = 1.5 U (1 - (2 y / H - 1)^2) with the local bulk speed U;
* the pressure gradient dp/dx = -12 mu U / H^2, the incompressible law, which a gas exceeds:
  the mass flux rho0 U_b H is the same at every section, so the local bulk speed is
  U = rho0 U_b / rho(x), and the gas accelerates as it expands, which takes a share
  1.2 U^2 / c^2 of the gradient (developed_pressure_gradient).

Re = U_b H / nu = 40 (nu chosen so that the flow settles within the run: the slowest viscous
mode decays as exp(-pi^2 nu t / H^2), to 6e-4 by t_end) and L = 6 H keep the pressure drop to
4 % of rho0 c^2. n counts particles across H. The run reports the profile error against the
local exact profile in 4 H <= x <= 5 H, the pressure gradient over 2 H <= x <= 5 H against
that law with U from the mean density there, the first pulse against the mass-flux inlet's
plateau, and the fluid particle count over the second half of the run: its drift (what a drain
would show) and its range, which cannot fall below about one column of n particles (particles
enter and leave in columns; dx / L of the count, 0.8 % at n = 20).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import brentq
from scipy.stats import linregress

from ..config import KIND_CODES, InflowSpec, Numerics, OpenBoundaries, OutletSpec, Phase, Scene
from ..geometry import lattice, particle_block, stack_blocks, wall_layers
from ..simulation import Simulation
from .validation_result import ValidationResult

#: Particle shifting as in the atomizer's quiet scheme (zeroed beside walls and buffers): without
#: it the gas rows disorder and the profile is noisy (n = 10: 15 % against 7 %, measured).
DEFAULT_NUMERICS = Numerics(shifting=2.0)
REFERENCE = ("plane Poiseuille flow u = 1.5 U (1 - (2y/H - 1)^2), dp/dx (1 - 1.2 U^2/c^2) = -12 mu U / H^2, "
             "with the local bulk speed of a compressible channel; the isothermal simple wave behind a mass-flux inlet "
             "p' = rho0 c^2 (r - 1), r ln r = U/c")
RHO0, C = 1.204, 340.0
H = 2e-3  # channel height [m]
LENGTH = 6.0  # L / H
MACH, REYNOLDS = 0.15, 40.0
U_B = MACH * C
MU = RHO0 * U_B * H / REYNOLDS
# A quarter of the dynamic pressure: the background pressure times the zeroth-order residue of
# rows sliding past each other is a drag (Wang & Hu 2025; the poiseuille case). The pressure
# gradient does not depend on it here (n = 10, 200 snapshots: p_back = 0, a quarter and one
# dynamic pressure within their standard errors; results/open_flow/open_channel_variants.jsonl).
# Estimates from 10 snapshots (0.3 % and 1.1 % at n = 10 and 20, once quoted) were aliased by
# the channel's acoustic oscillation: other realisations of the same run gave 10-20 %.
P_BACK = 0.25 * RHO0 * U_B**2
T_END = 0.75 * H**2 / (MU / RHO0)  # 1.18 ms: the slowest viscous mode has decayed to exp(-0.75 pi^2)
PULSE_X = 2.0  # x / H of the pulse probe
COUNT_SAMPLES = 200  # fluid counts over the second half: the drift's fit needs many (one column is 0.8 %)


def piston_pressure(U: float = U_B) -> float:
    """Plateau of the simple wave of an impulsive piston at U into gas at rest, gamma = 1 [Pa]."""
    return RHO0 * C**2 * math.expm1(U / C)


def inlet_compression(U: float = U_B) -> float:
    """rho1 / rho0 behind the first wave of an inlet that starts the mass flux rho0 U into gas at
    rest, gamma = 1: the root r > 1 of r ln r = U / c (rho1 u1 = rho0 U and u1 = c ln r)."""
    if not 0.0 < U < C:
        raise ValueError(f"inlet speed U = {U} m/s is out of range: allowed (0, c = {C}) m/s")
    return brentq(lambda r: r * math.log(r) - U / C, 1.0, 1.0 + 2.0 * U / C, xtol=1e-15)


def inlet_pressure(U: float = U_B) -> float:
    """Plateau p' of that wave [Pa]: rho0 c^2 (r - 1)."""
    return RHO0 * C**2 * (inlet_compression(U) - 1.0)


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


def build_scene(n: int = 20, numerics: Numerics | None = None, inlet_speed: float = U_B,
                p_back: float = P_BACK) -> Scene:
    numerics = numerics or DEFAULT_NUMERICS
    dx = H / n
    L = LENGTH * H
    fluid = particle_block(lattice(0.0, L, 0.0, H, dx), KIND_CODES["fluid"], RHO0)
    return channel_with_open_ends("open_channel", dx, L, H, [fluid], Phase("gas", rho0=RHO0, c=C, mu=MU, gamma=1.0),
                                  p_back, numerics, inflow_speed=inlet_speed)


def developed_pressure_gradient(U: float) -> float:
    """dp/dx [Pa/m] of developed channel flow of a gas at the local bulk speed U. The momentum of
    a section, int (p + rho u^2) dy, changes by the two walls' shear 12 mu U / H; with rho U
    fixed, rho u^2 grows as the gas expands along the channel, by beta U^2 dp/dx / c^2 for a
    parabolic profile (beta = int f^2 = 6/5, gamma = 1), so
        dp/dx (1 - beta U^2 / c^2) = -12 mu U / H^2,
    2.7 % steeper than the incompressible law at Mach 0.15."""
    return -12.0 * MU * U / H**2 / (1.0 - 1.2 * (U / C) ** 2)


def section(sim: Simulation, x_lo: float, x_hi: float) -> np.ndarray:
    """Fluid particles with x_lo <= x / H < x_hi."""
    x = sim.positions[:, 0] / H
    return sim.fluid & (x >= x_lo) & (x < x_hi)


def profile_deviation(sim: Simulation, n: int) -> tuple[np.ndarray, float]:
    """(mean u - u_exact) / u_max in each of the n rows of one dx across the channel over
    4 H <= x <= 5 H (NaN for an empty row), against the exact profile at the local bulk speed, and
    the largest |u - u_exact| / u_max of a single particle there."""
    dx = H / n
    sel = section(sim, 4.0, 5.0)
    y = sim.positions[sel, 1]
    U_local = RHO0 * U_B / float(sim.density[sel].mean())
    u_max = 1.5 * U_local
    du = (sim.velocities[sel, 0] - u_max * (1.0 - (2.0 * y / H - 1.0) ** 2)) / u_max
    rows = np.clip((y / dx).astype(int), 0, n - 1)
    total = np.bincount(rows, weights=du, minlength=n)
    count = np.bincount(rows, minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / count, np.nan), float(np.max(np.abs(du)))


def first_pulse(sim: Simulation, samples: int = 40) -> float:
    """The largest section mean of p - p_back at x = 2 H [Pa] until the front has run 2 H past."""
    dx = sim.scene.dx
    pulse = 0.0
    t_pulse = (PULSE_X + 2.0) * H / C
    for k in range(1, samples + 1):
        sim.advance_to(k * t_pulse / samples)
        near = section(sim, PULSE_X - 0.5 * dx / H, PULSE_X + 0.5 * dx / H)
        pulse = max(pulse, float(sim.pressure[near].mean() - sim.scene.p_back))
    return pulse


def count_drift(times: np.ndarray, counts: np.ndarray) -> tuple[float, float]:
    """The least-squares line's change of the count over the samples' span, relative to its mean,
    and that change's standard error (the residuals taken as independent)."""
    fit = linregress(times, counts)
    scale = float(times[-1] - times[0]) / float(counts.mean())
    return float(fit.slope) * scale, float(fit.stderr) * scale


def run(n: int = 20, threads: int | None = None, numerics: Numerics | None = None, p_back: float = P_BACK,
        count_samples: int = COUNT_SAMPLES) -> ValidationResult:
    """The case at n particles across H; ``count_samples`` snapshots over the second half (another
    number is another realisation: its stops split other steps)."""
    if count_samples < 10 or count_samples % 10:
        raise ValueError(f"count_samples = {count_samples} is out of range: allowed a multiple of 10, at least 10 "
                         "(the gradient's standard error takes 10 blocks)")
    t0 = time.perf_counter()
    scene = build_scene(n, numerics, p_back=p_back)
    sim = Simulation(scene, threads=threads)
    pulse = first_pulse(sim)
    t_pulse = sim.time
    t_half = 0.5 * (t_pulse + T_END)
    sim.advance_to(t_half)
    times, counts, slopes, densities, row_errors = [], [], [], [], []
    for k in range(1, count_samples + 1):
        sim.advance_to(t_half + k * (T_END - t_half) / count_samples)
        times.append(sim.time)
        counts.append(int(sim.fluid.sum()))
        # The pressure gradient of every snapshot: a single fit carries the particles' pressure
        # noise and the channel's acoustic oscillation (14-17 % spread at n = 10), and the mean of
        # 10 snapshots, 59 us apart, scattered over 0.3-20 % from one realisation to the next.
        sel = section(sim, 2.0, 5.0)
        slopes.append(float(np.polyfit(sim.positions[sel, 0], sim.pressure[sel], 1)[0]))
        densities.append(float(sim.density[sel].mean()))
        rows, last_particle_error = profile_deviation(sim, n)
        row_errors.append(rows)
    counts = np.array(counts, dtype=float)
    count_change = float(counts.max() - counts.min()) / float(counts.mean())
    drift, drift_se = count_drift(np.array(times), counts)
    # Developed profile: row means averaged over the second half's snapshots (one snapshot's
    # rows carry the particles' noise: its error scattered over 2.1-3.4 % at n = 20 from one
    # realisation to the next), and particle by particle in the last snapshot.
    mean_rows = np.nanmean(np.array(row_errors), axis=0)
    profile_error = float(np.nanmax(np.abs(mean_rows)))
    profile_error_last = float(np.nanmax(np.abs(row_errors[-1])))
    particle_error = last_particle_error
    # Pressure gradient: least-squares lines through the particles' p(x) over 2 H <= x <= 5 H,
    # averaged over the second half; its standard error from 10 block means of 20 snapshots each
    # (a block, 29 us, is several sound crossings of H, so the blocks are nearly independent).
    slope = float(np.mean(slopes))
    blocks = np.array(slopes).reshape(10, -1).mean(axis=1)
    slope_se = float(np.std(blocks, ddof=1) / math.sqrt(len(blocks)))
    U_grad = RHO0 * U_B / float(np.mean(densities))
    grad_exact = developed_pressure_gradient(U_grad)
    return ValidationResult(
        name="open_channel", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=time.perf_counter() - t0,
        metric="max over rows of one dx of |mean u - u_exact| / u_max in 4 H <= x <= 5 H, averaged over the "
               "second half (developed profile, local bulk speed)",
        error=profile_error, reference=REFERENCE, threads=sim.threads,
        extra={"profile_error_max_particle": particle_error, "profile_error_last_snapshot": profile_error_last, "pressure_gradient_pa_per_m": slope,
               "pressure_gradient_spread": float(np.std(slopes) / abs(np.mean(slopes))), "pressure_gradient_exact_pa_per_m": grad_exact,
               "pressure_gradient_error": abs(slope / grad_exact - 1.0),
               "pressure_gradient_standard_error": slope_se / abs(grad_exact),
               "first_pulse_pa": pulse, "inlet_pulse_pa": inlet_pressure(), "piston_pulse_pa": piston_pressure(),
               "first_pulse_error": abs(pulse / inlet_pressure() - 1.0),
               "first_pulse_over_piston": pulse / piston_pressure() - 1.0,
               "fluid_count_change_second_half": count_change,
               "fluid_count_drift_second_half": drift, "fluid_count_drift_standard_error": drift_se,
               "fluid_count_one_column": n / float(counts.mean()), "count_samples": count_samples,
               "t_end_s": T_END,
               "mach": MACH, "reynolds": REYNOLDS})
