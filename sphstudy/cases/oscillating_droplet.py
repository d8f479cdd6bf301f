"""`oscillating_droplet`: a liquid droplet in gas, periodic box of 3 R, released at rest from the
mode n = 2 shape r(theta) = R (1 + eps cos 2 theta), oscillates under surface tension. The period
is compared with the 2D (liquid cylinder) theory of small inviscid oscillations (Rayleigh 1879,
jets of non-circular section), with the outer fluid's inertia:

    omega^2 = n (n^2 - 1) sigma / ((rho_l + rho_g) R^3),   n = 2: omega^2 = 6 sigma / ((rho_l + rho_g) R^3)

R: the radius of the circle of the liquid's area (the particle count times dx^2). `error` =
|T_measured - T_theory| / T_theory.

Measurement: the shape signal s(t) = var(x) - var(y) of the liquid (mass-weighted second moments
about its centre of mass; s = eps R^2 cos(omega t) e^(-gamma t) in the linear limit), sampled
SAMPLES_PER_PERIOD times per theoretical period over PERIODS periods, fitted with
A exp(-gamma t) cos(omega t + phi) + C (least squares); T = 2 pi / omega. The period from the
zero crossings of s - C is reported beside it as a check.

Fluids: L1's density and sigma and the gas of Table 1, but the liquid's viscosity lowered so that
it oscillates: mu_l = OHNESORGE * sqrt(rho_l sigma R) (Oh = 0.03: 6.0e-4 Pa s at R = 5 um; L1's
own 0.2 Pa s is Oh = 10 at that radius: overdamped, no oscillation). The measured damping rate
gamma is reported beside the estimate 2 n (n - 1) nu_l / R^2 (n = 2: 4 nu_l / R^2), the
dissipation 2 mu e:e of the inviscid potential flow in the liquid over twice its mean kinetic
energy (Lamb's method, in 2D): approximate, as it neglects the gas (mu_g / mu_l = 0.03 here) and
the vortical layer at the interface. The SPH viscous term is a Laplacian of the velocity, which
vanishes on a potential flow: the damping it gives comes from the interface band (and the
particle noise). The
measured rate is 1.21 (R = 10 dx) and 1.25 (R = 20 dx) of the estimate
(results/accuracy/validate_oscillating_droplet.jsonl), above it as the neglected gas and
interface layer make it. (While the surface delta lacked 7.4 % of its integral and the normals
were smoothed once, issue 14, it was 0.49 and 0.045, the amplitude did not decay monotonically
and the half periods scattered by 5 %.) The half periods now lie within 1 % of the theory at
R = 20 dx and 4 % at 10 dx (reported as `half_periods_over_theory`); the fit over the whole run
is the measurement.

Radius: R = 5 um, smaller than `droplet.RADIUS`, because the gas's real speed of sound sets the
step (dt = 0.25 dx / 340 m/s) while the period grows as R^(3/2): the steps per period are about
4.8e5 n sqrt(R / m), 10 800 at R = 5 um and n = 10 (21 600 at 20 um). At R = 10 dx the period
error measured 9.8 % at R = 2 um, 5.0 % at 5 um, 4.5 % at 10 um (these three over 2.5 periods)
and 4.6 % at 20 um (2 periods): a size effect below 5 um, cause not established; 5 um is where
it has levelled off. It is not the liquid's compressibility in the theory ((omega R / c_l)^2 / 24
= 0.1 % at 5 um), nor the time step (halving cfl_acoustic at 5 um left the signal unchanged to
3 digits); a stiffer liquid (c_l = 150 m/s at 5 um) made the signal far noisier, not cleaner.
Measured with the defaults (2 periods): 1.8 % at R = 10 dx, 0.43 % at R = 20 dx (4.5 % and 2.7 %
before the delta's fix; the size-effect figures above were measured before it).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import curve_fit

from ..config import KIND_CODES, Numerics, Scene
from ..eos import tait_density
from ..geometry import lattice, particle_block, stack_blocks
from ..simulation import Simulation
from . import droplet, fluids
from .validation_result import ValidationResult

REFERENCE = ("2D capillary oscillation of a liquid cylinder, omega^2 = n (n^2 - 1) sigma / ((rho_l + rho_g) R^3) "
             "(Rayleigh 1879, Proc. R. Soc. Lond. 29:71); cf. Hu & Adams 2006, J. Comput. Phys. 213:844")
MODE = 2
RADIUS = 5e-6  # [m] (see the module docstring)
EPS = 0.1  # initial amplitude of the mode, relative to R (one dx at R = 10 dx)
OHNESORGE = 0.03  # mu_l / sqrt(rho_l sigma R): the damping estimate takes 26 % of the amplitude per period
BOX_OVER_RADIUS = 3.0  # the interfaces of the droplet and its images stay >= 0.8 R = 2.7 supports apart
PERIODS = 2.0  # run length in theoretical periods
SAMPLES_PER_PERIOD = 50


def liquid_for(radius: float = RADIUS, ohnesorge: float = OHNESORGE) -> dict:
    """L1 with its viscosity set by the Ohnesorge number at this radius."""
    mu = ohnesorge * float(np.sqrt(fluids.L1["rho"] * fluids.L1["sigma"] * radius))
    return {**fluids.L1, "mu": mu}


def theory(radius: float, sigma: float, rho_l: float, rho_g: float, nu_l: float, mode: int = MODE) -> dict:
    """Inviscid angular frequency [rad/s], period [s] and the approximate damping rate [1/s]."""
    omega = float(np.sqrt(mode * (mode**2 - 1) * sigma / ((rho_l + rho_g) * radius**3)))
    gamma = 2.0 * mode * (mode - 1) * nu_l / radius**2
    # The damped oscillator's period, from sqrt(omega^2 - gamma^2), for comparison only (inf when
    # overdamped).
    damped = omega**2 - gamma**2
    return {"omega": omega, "period": 2.0 * np.pi / omega, "gamma": gamma,
            "period_damped": 2.0 * np.pi / float(np.sqrt(damped)) if damped > 0 else float("inf")}


def build_scene(n: int = 10, numerics: Numerics | None = None, radius: float = RADIUS, eps: float = EPS,
                ohnesorge: float = OHNESORGE, mode: int = MODE, box_over_radius: float = BOX_OVER_RADIUS) -> Scene:
    """The liquid inside r < R (1 + eps cos(mode theta)) on the lattice, all at rest; the liquid at
    the Laplace pressure sigma / R_eq above the gas (R_eq of its area on the lattice)."""
    numerics = numerics or Numerics()
    dx = radius / n
    box = round(box_over_radius * n) * dx
    xy = lattice(0.0, box, 0.0, box, dx)
    rel = xy - 0.5 * box
    r = np.hypot(rel[:, 0], rel[:, 1])
    theta = np.arctan2(rel[:, 1], rel[:, 0])
    inside = r < radius * (1.0 + eps * np.cos(mode * theta))
    liq = fluids.liquid_phase(liquid_for(radius, ohnesorge), name="L1 (low mu)")
    gas = fluids.gas_phase()
    r_eq = float(np.sqrt(np.count_nonzero(inside) * dx**2 / np.pi))
    p_back = liq.sigma / r_eq
    rho_l = tait_density(p_back + liq.sigma / r_eq, liq.rho0, liq.c, liq.gamma, p_back)
    parts = stack_blocks([
        particle_block(xy[inside], KIND_CODES["fluid"], rho_l, phase=0),
        particle_block(xy[~inside], KIND_CODES["fluid"], gas.rho0, phase=1),
    ])
    return Scene(
        name="oscillating_droplet", dx=dx, domain_lo=(0.0, 0.0), domain_hi=(box, box), periodic=(True, True),
        phases=(liq, gas), positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"],
        kind=parts["kind"], density=parts["density"], p_back=p_back, numerics=numerics)


def shape_signal(sim, phase: int = 0) -> float:
    """var(x) - var(y) of a phase about its centre of mass, mass-weighted [m^2]."""
    m = sim.phase == phase
    w = sim.mass[m]
    rel = sim.positions[m] - droplet.centre_of(sim, phase)
    return float(np.sum(w * (rel[:, 0] ** 2 - rel[:, 1] ** 2)) / np.sum(w))


def _damped_cosine(t, a, gamma, omega, phi, c):
    return a * np.exp(-gamma * t) * np.cos(omega * t + phi) + c


def fit_damped_cosine(t: np.ndarray, s: np.ndarray, omega0: float, gamma0: float) -> dict:
    """Least-squares fit of A exp(-gamma t) cos(omega t + phi) + C; guesses omega0, gamma0.
    All NaN when the fit does not converge (a signal that does not oscillate)."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    scale = float(np.max(np.abs(s))) or 1.0
    p0 = (s[0] / scale, gamma0, omega0, 0.0, 0.0)
    try:
        popt, _ = curve_fit(_damped_cosine, t, s / scale, p0=p0, maxfev=20000)
    except RuntimeError:
        nan = float("nan")
        return {"amplitude": nan, "gamma": nan, "omega": nan, "phase": nan, "offset": nan,
                "rms_residual_over_amplitude": nan}
    a, gamma, omega, phi, c = popt
    if a < 0:  # the same curve with A > 0
        a, phi = -a, phi + np.pi
    resid = s / scale - _damped_cosine(t, *popt)
    return {"amplitude": float(a * scale), "gamma": float(gamma), "omega": float(abs(omega)),
            "phase": float(phi), "offset": float(c * scale),
            "rms_residual_over_amplitude": float(np.sqrt(np.mean(resid**2)) / max(abs(a), 1e-300))}


def zero_crossings(t: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Times [s] where s changes sign, linearly interpolated between samples."""
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    k = np.nonzero(np.signbit(s[:-1]) != np.signbit(s[1:]))[0]
    return t[k] - s[k] * (t[k + 1] - t[k]) / (s[k + 1] - s[k])


def zero_crossing_period(t: np.ndarray, s: np.ndarray) -> tuple[float, int]:
    """(period [s], crossings) from the sign changes of s: twice the mean spacing of successive
    crossings; NaN with fewer than two."""
    tz = zero_crossings(t, s)
    if len(tz) < 2:
        return float("nan"), len(tz)
    return float(2.0 * (tz[-1] - tz[0]) / (len(tz) - 1)), len(tz)


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None, radius: float = RADIUS,
        eps: float = EPS, ohnesorge: float = OHNESORGE, periods: float = PERIODS) -> ValidationResult:
    if n < 6:
        raise ValueError(f"n = {n} is out of range for oscillating_droplet: allowed >= 6")
    t0 = time.perf_counter()
    scene = build_scene(n, numerics=numerics, radius=radius, eps=eps, ohnesorge=ohnesorge)
    liq, gas = scene.phases
    r_eq = float(np.sqrt(np.count_nonzero(scene.phase == 0) * scene.dx**2 / np.pi))
    th = theory(r_eq, liq.sigma, liq.rho0, gas.rho0, liq.mu / liq.rho0)
    sim = Simulation(scene, threads=threads)
    samples = int(round(periods * SAMPLES_PER_PERIOD))
    times = np.linspace(0.0, periods * th["period"], samples + 1)
    signal = [shape_signal(sim)]
    for t in times[1:]:
        sim.advance_to(float(t))
        signal.append(shape_signal(sim))
    wall = time.perf_counter() - t0
    s = np.array(signal)
    fit = fit_damped_cosine(times, s, th["omega"], th["gamma"])
    period = 2.0 * np.pi / fit["omega"]
    offset = fit["offset"] if np.isfinite(fit["offset"]) else float(np.mean(s))
    period_zc, crossings = zero_crossing_period(times, s - offset)
    speed = np.hypot(sim.velocities[:, 0], sim.velocities[:, 1])
    return ValidationResult(
        name="oscillating_droplet", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"|T - T_theory| / T_theory of the mode-{MODE} oscillation, T from a damped-cosine fit to "
               f"var(x) - var(y) of the liquid over {periods:g} periods; T_theory from omega^2 = "
               "n (n^2 - 1) sigma / ((rho_l + rho_g) R^3)",
        error=abs(period - th["period"]) / th["period"], reference=REFERENCE, threads=sim.threads,
        extra={"radius_m": radius, "r_eq_m": r_eq, "dx_m": scene.dx, "eps": eps, "mode": MODE,
               "mu_l_pa_s": liq.mu, "ohnesorge": ohnesorge, "periods": periods,
               "period_s": period, "period_theory_s": th["period"],
               "period_theory_damped_s": th["period_damped"],
               "period_zero_crossings_s": period_zc, "zero_crossings": crossings,
               "error_zero_crossings": abs(period_zc - th["period"]) / th["period"],
               "half_periods_over_theory": (2.0 * np.diff(zero_crossings(times, s - offset)) / th["period"]).tolist(),
               "damping_rate_1_s": fit["gamma"], "damping_rate_estimate_1_s": th["gamma"],
               "damping_over_estimate": fit["gamma"] / th["gamma"],
               "amplitude_over_eps_r2": fit["amplitude"] / (eps * r_eq**2),
               "offset_over_amplitude": fit["offset"] / fit["amplitude"],
               "fit_rms_residual_over_amplitude": fit["rms_residual_over_amplitude"],
               "max_speed_over_capillary": float(speed.max() / np.sqrt(liq.sigma / (liq.rho0 * r_eq))),
               "t_s": times.tolist(), "signal_m2": s.tolist()})
