"""`sound_wave`: how much a scheme damps a standing sound wave as long as the atomizer's cavity.

Air in a box periodic in x and y, of length one wavelength lambda = 40 mm (the cavity's length)
and a few supports high, starts with u = U0 sin(k x), v = 0, at uniform density. Linear
acoustics makes it a standing wave, u = U0 sin(k x) cos(omega t), omega = c k, whose
amplitude the momentum equation of the scheme (mu times the Laplacian of u, no bulk viscosity)
damps at the rate gamma = nu k^2 / 2: 0.19 1/s for air, nothing over a few periods. What the
run measures beyond that is the scheme's own dissipation: the artificial viscosity's, the
Riemann pair pressure's (Numerics.riemann_dissipation), the particle approximation's.

The amplitude is read by projecting the particles' u on sin(k x), fitted with
A exp(-gamma t) cos(omega t) over the run. At 5 m/s the wave is not quite linear: it steepens
towards a shock in 1 / (k U0) = 1.3 ms, 11 periods, and the energy it passes to its harmonics
reads as damping of the fundamental (measured without any dissipation at n = 80: 0.16 % per
period at 5 m/s, 0.013 % at 1 m/s), whatever the resolution. U0 = 5 m/s is the size of the particle-scale noise
of the atomizer's gas at the demo spacing (its co-flow RMS, 6 % of U_g): the question the case
answers is whether a dissipation that removes that noise also damps the cavity's acoustics.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import curve_fit

from ..config import KIND_CODES, Numerics, Phase, Scene
from ..geometry import lattice, particle_block
from ..simulation import Simulation
from .validation_result import ValidationResult

REFERENCE = ("linear acoustics of a viscous gas without bulk viscosity: u = U0 sin(kx) cos(ckt) "
             "exp(-nu k^2 t / 2)")
RHO0, C, MU = 1.204, 340.0, 1.72e-5  # air [kg/m^3, m/s, Pa s]
WAVELENGTH = 40e-3  # [m], the atomizer cavity's length
U0 = 5.0  # [m/s]
P_BACK = 40e3  # [Pa]: the quiet scheme's 5 rho_g U_g^2 for PG6
ROWS = 10  # periodic rows across (>= 3 supports of 3 dx)
PERIODS = 6.0


def build_scene(n: int = 40, numerics: Numerics | None = None) -> Scene:
    """n particles per wavelength."""
    numerics = numerics or Numerics()
    dx = WAVELENGTH / n
    height = ROWS * dx
    xy = lattice(0.0, WAVELENGTH, 0.0, height, dx)
    block = particle_block(xy, KIND_CODES["fluid"], RHO0)
    k = 2 * math.pi / WAVELENGTH
    velocities = np.column_stack([U0 * np.sin(k * xy[:, 0]), np.zeros(len(xy))])
    return Scene(
        name="sound_wave", dx=dx, domain_lo=(0.0, 0.0), domain_hi=(WAVELENGTH, height), periodic=(True, True),
        phases=(Phase("air", rho0=RHO0, c=C, mu=MU, gamma=1.0),),
        positions=block["positions"], velocities=velocities, phase=block["phase"],
        kind=block["kind"], density=block["density"], p_back=P_BACK, numerics=numerics)


def _standing_wave(t, amplitude, gamma, omega):
    return amplitude * np.exp(-gamma * t) * np.cos(omega * t)


def run(n: int = 40, threads: int | None = None, numerics: Numerics | None = None,
        samples_per_period: int = 24) -> ValidationResult:
    numerics = numerics or Numerics()
    scene = build_scene(n, numerics)
    k = 2 * math.pi / WAVELENGTH
    omega = C * k
    period = 2 * math.pi / omega
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)

    def amplitude() -> float:
        # Projection on sin(kx) over the particles (a uniform lattice: 2 <u sin kx>).
        return float(2.0 * np.mean(sim.velocities[:, 0] * np.sin(k * sim.positions[:, 0])))

    times, amps = [0.0], [amplitude()]
    for t in np.linspace(period / samples_per_period, PERIODS * period, int(PERIODS * samples_per_period)):
        sim.advance_to(float(t))
        times.append(sim.time)
        amps.append(amplitude())
    wall = time.perf_counter() - t0
    times, amps = np.asarray(times), np.asarray(amps)
    (a_fit, gamma, omega_fit), _ = curve_fit(_standing_wave, times, amps, p0=(U0, 0.0, omega))
    nu = MU / RHO0
    gamma_exact = nu * k**2 / 2
    c_measured = abs(omega_fit) / k
    return ValidationResult(
        name="sound_wave", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"|c_measured - c| / c of a standing wave of wavelength {WAVELENGTH * 1e3:g} mm, "
               f"amplitude {U0:g} m/s, over {PERIODS:g} periods",
        error=float(abs(c_measured - C) / C), reference=REFERENCE, threads=sim.threads,
        extra={"decay_rate_per_s": float(gamma), "decay_rate_exact_per_s": gamma_exact,
               "damping_per_period": float(1.0 - math.exp(-gamma * period)),
               "amplitude_fit_m_s": float(a_fit), "sound_speed_m_s": float(c_measured),
               "riemann_dissipation": numerics.riemann_dissipation, "p_back_pa": P_BACK,
               "amplitude_history": {f"{t * 1e6:.2f}us": float(a) for t, a in zip(times[::6], amps[::6])}})
