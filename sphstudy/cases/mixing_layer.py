"""`mixing_layer`: the temporal mixing layer U = U0 tanh(y / delta) in air, its Kelvin-Helmholtz
mode's growth rate against linear stability theory.

Set-up: air (rho0 = 1.204 kg/m^3, c = 340 m/s, the gas phase's gamma = 1), U0 = 50 m/s (M = 0.147,
the atomizer's gas speeds), delta = 1 mm. The box is periodic in x over one wavelength of the
most unstable mode, alpha = k delta = 0.4446, and periodic in y over 20 delta, so it holds two
layers of opposite sign 10 delta apart, U = U0 [tanh((y - y1) / delta) - tanh((y - y2) / delta) - 1]
(their eigenfunctions decay as exp(-alpha |y|): each sees the other at 1 %).
Each layer is seeded with the unstable eigenmode itself (u', v', p' from shear_stability.py, max
|v'| = EPS U0), so that the mode grows exponentially from the start rather than after a
transient of the other modes; its amplitude is the modulus of the k-th Fourier coefficient of
v over the layer's half of the box.

Reference: the growth rate of the compressible Rayleigh equation at M = U0 / c (computed by
shear_stability.py; at M = 0 it reproduces Michalke's 0.1897 U0 / delta, at M = 0.147 it is
0.1852, 2.4 % lower). The physical viscosity of air (Re = U0 delta / nu = 3,500) lowers the rate
by about alpha^2 / Re = 6e-5 U0 / delta and thickens the layer by 1 % over the fit: neglected.
The headline error is |growth - theory| / theory.

A second, unseeded run measures the scheme's own noise: the largest RMS of v over the box in
10 delta / U0 (issue 12 asks for below 1 % of U0). On the lattice nothing seeds the mode
there, so what it sees is the particles' sliding past each other.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..config import KIND_CODES, Numerics, Phase, Scene
from ..eos import tait_density
from ..geometry import lattice, particle_block
from ..simulation import Simulation
from .shear_stability import MICHALKE_ALPHA, MICHALKE_GROWTH, eigenmode, growth_rate
from .validation_result import ValidationResult

REFERENCE = ("inviscid compressible Rayleigh equation for U0 tanh(y / delta) at M = U0 / c (Michalke 1964, "
             "J. Fluid Mech. 19:543: 0.1897 U0 / delta at M = 0, alpha = 0.4446)")
RHO0, C, MU = 1.204, 340.0, 1.72e-5  # air [kg/m^3, m/s, Pa s]
U0 = 50.0  # [m/s]
DELTA = 1e-3  # [m]
ALPHA = MICHALKE_ALPHA
BOX_Y = 20.0  # in delta
EPS = 2e-3  # seeded amplitude of v / U0
# Background pressure: the layer's dynamic pressure rho U0^2, enough to keep every particle's
# pressure positive through the mode's pressure dips (about rho v'^2 at the amplitudes fitted).
P_BACK = RHO0 * U0**2
# Fit window, in delta / U0: after the seed's settling onto the eigenmode, and ending before the
# mode reaches FIT_AMPLITUDE, where it saturates (measured: the logarithm bends above about 5 %).
FIT_START = 2.0
FIT_AMPLITUDE = 0.03
T_END = 40.0
NOISE_TIME = 10.0  # unseeded run length, delta / U0


def base_velocity(y: np.ndarray, y1: float, y2: float) -> np.ndarray:
    return U0 * (np.tanh((y - y1) / DELTA) - np.tanh((y - y2) / DELTA) - 1.0)


def build_scene(n: int = 10, seed: float = EPS, numerics: Numerics | None = None, p_back: float = P_BACK) -> Scene:
    """n: particles per delta."""
    numerics = numerics or Numerics()
    lx = 2 * math.pi / ALPHA * DELTA
    nx = int(round(lx / DELTA * n))
    dx = lx / nx  # whole spacings along the wavelength
    ny = int(round(BOX_Y * DELTA / dx))
    ly = ny * dx
    xy = lattice(0.0, lx, 0.0, ly, dx)
    x, y = xy[:, 0], xy[:, 1]
    y1, y2 = 0.25 * ly, 0.75 * ly
    k = ALPHA / DELTA
    u = base_velocity(y, y1, y2)
    v = np.zeros_like(u)
    dp = np.zeros_like(u)
    if seed > 0:
        # The lower layer is the standard one, U0 tanh((y - y1) / delta); the upper one its mirror
        # image, U0 tanh((y2 - y) / delta), whose mode is the standard one at y' = y2 - y with v
        # reversed. Each layer's mode is taken within its own half of the box.
        lower = y < 0.5 * ly
        eta = np.where(lower, (y - y1), (y2 - y)) / DELTA
        mu_, mv, mp = eigenmode(ALPHA, U0 / C, eta)
        wave = np.exp(1j * k * x)
        sign_v = np.where(lower, 1.0, -1.0)
        u += seed * U0 * np.real(mu_ * wave)
        v += seed * U0 * sign_v * np.real(mv * wave)
        dp += seed * RHO0 * U0**2 * np.real(mp * wave)
    rho = tait_density(dp + p_back, RHO0, C, 1.0, p_back)
    block = particle_block(xy, KIND_CODES["fluid"], rho)
    block = particle_block(xy, KIND_CODES["fluid"], RHO0)
    return Scene(
        name="mixing_layer", dx=dx, domain_lo=(0.0, 0.0), domain_hi=(lx, ly), periodic=(True, True),
        phases=(Phase("air", rho0=RHO0, c=C, mu=MU, gamma=1.0),),
        positions=xy, velocities=np.column_stack([u, v]), phase=block["phase"], kind=block["kind"],
        density=block["density"], p_back=p_back, numerics=numerics)


def mode_amplitudes(sim: Simulation) -> tuple[float, float]:
    """|v_k| / U0 of the lower and the upper layer: 2 / N sum v exp(-i k x) over its half box."""
    x, y = sim.positions[:, 0], sim.positions[:, 1]
    v = sim.velocities[:, 1]
    ly = sim.scene.domain_hi[1]
    phase = np.exp(-1j * ALPHA / DELTA * x)
    out = []
    for sel in (y < 0.5 * ly, y >= 0.5 * ly):
        out.append(float(2 * abs(np.sum(v[sel] * phase[sel])) / sel.sum() / U0))
    return out[0], out[1]


def fit_growth(times: np.ndarray, amp: np.ndarray) -> tuple[float, float, float]:
    """Growth rate [U0 / delta] of log amp over [FIT_START, the first time amp > FIT_AMPLITUDE],
    and that window's ends [delta / U0]."""
    tau = times * U0 / DELTA
    over = np.nonzero(amp > FIT_AMPLITUDE)[0]
    t_stop = tau[over[0]] if len(over) else tau[-1]
    sel = (tau >= FIT_START) & (tau <= t_stop)
    if sel.sum() < 4:
        raise RuntimeError(f"mixing_layer: only {sel.sum()} samples in the fit window "
                           f"[{FIT_START}, {t_stop:.1f}] delta / U0: the mode grew too early")
    rate = float(np.polyfit(tau[sel], np.log(amp[sel]), 1)[0])
    return rate, float(FIT_START), float(t_stop)


def evolve(n: int, threads: int | None, numerics: Numerics | None, seed: float, p_back: float,
           samples_per_time: int = 2):
    """Runs the layer; returns the simulation, the sample times [s], both layers' mode amplitudes
    and the box's RMS of v, all / U0. A seeded run stops once both modes have saturated."""
    sim = Simulation(build_scene(n, seed, numerics, p_back), threads=threads)
    t_end = (NOISE_TIME if seed == 0 else T_END) * DELTA / U0
    count = int(round(samples_per_time * t_end * U0 / DELTA))
    times, lower, upper, v_rms = [], [], [], []
    for t in np.linspace(0.0, t_end, count + 1):
        sim.advance_to(float(t))
        a, b = mode_amplitudes(sim)
        times.append(sim.time)
        lower.append(a)
        upper.append(b)
        v_rms.append(float(np.sqrt(np.mean(sim.velocities[:, 1] ** 2)) / U0))
        if seed > 0 and min(a, b) > 2 * FIT_AMPLITUDE:
            break
    return sim, *map(np.asarray, (times, lower, upper, v_rms))


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None, seed: float = EPS,
        p_back: float = P_BACK, noise: bool = True) -> ValidationResult:
    """The seeded growth rate; with `noise`, also the unseeded layer's RMS of v over NOISE_TIME."""
    if not 0 < seed <= 0.05:
        raise ValueError(f"mixing_layer: seed = {seed!r} is out of range: allowed (0, 0.05] (linear)")
    t0 = time.perf_counter()
    sim, times, lower, upper, v_rms = evolve(n, threads, numerics, seed, p_back)
    mach = U0 / C
    theory = growth_rate(ALPHA, mach)
    rates = [fit_growth(times, amp) for amp in (lower, upper)]
    growth = float(np.mean([r[0] for r in rates]))
    extra = {"growth_rate": growth, "growth_rate_layers": [r[0] for r in rates],
             "fit_window_delta_over_u0": [[r[1], r[2]] for r in rates], "growth_rate_theory": theory,
             "growth_rate_incompressible": MICHALKE_GROWTH, "mach": mach, "alpha": ALPHA,
             "error_vs_michalke": abs(growth - MICHALKE_GROWTH) / MICHALKE_GROWTH, "p_back_pa": p_back,
             "seed_amplitude": seed,
             "history_tau_lower_upper": [[float(t * U0 / DELTA), float(a), float(b)]
                                         for t, a, b in zip(times, lower, upper)]}
    steps = sim.steps
    if noise:
        quiet, _, _, _, rms = evolve(n, threads, numerics, 0.0, p_back)
        steps += quiet.steps
        extra["unseeded_v_rms_max_over_u0"] = float(rms.max())
        extra["unseeded_time_delta_over_u0"] = NOISE_TIME
    return ValidationResult(
        name="mixing_layer", n=n, particles=sim.n_particles, steps=steps, wall_s=time.perf_counter() - t0,
        metric="|omega_i - theory| / theory, the seeded Kelvin-Helmholtz mode's growth rate (mean of the two "
               "layers) against the compressible Rayleigh equation's at M = U0 / c",
        error=abs(growth - theory) / theory, reference=REFERENCE, threads=sim.threads, extra=extra)
