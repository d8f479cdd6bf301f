"""`rayleigh_plateau`: the test of the paper's central modelling assumption. A liquid column
|y| < a (1 + eps cos kx) in gas, periodic over one wavelength, on the axis of a 2D slice. With
the hoop curvature term the slice stands for a round jet, which is unstable for ka < 1 (Rayleigh
1879); without it the slice is a planar sheet, whose varicose capillary waves are stable.

The growth rate is fitted to the amplitude of the mode, eps(t) = |sum_liquid V e^{i k x}| / (a
lambda) (for a column of half-width a (1 + eps cos kx) this is eps), and compared with
* Rayleigh's inviscid rate with the outer gas, omega^2 = (sigma / a^3) x (1 - x^2) /
  (rho_l I0(x)/I1(x) + rho_g K0(x)/K1(x)), x = ka;
* Weber's viscous long-wave rate (1931), omega = -3 nu k^2 / 2 + sqrt(9 nu^2 k^4 / 4 +
  sigma x^2 (1 - x^2) / (2 rho_l a^3)).

What limits the slice: its density is not corrected for the axisymmetric volume (the paper's
own choice: the slice's liquid has the inertia of a sheet, not of a cylinder), eps_y switches
the hoop term off near the axis, and the planar curvature of the slice is that of a sheet.
"""

from __future__ import annotations

import time

import numpy as np
from scipy import special

from ..config import KIND_CODES, Numerics, Scene, SliceTerms
from ..eos import tait_density
from ..geometry import lattice, particle_block, stack_blocks
from ..simulation import Simulation
from . import fluids
from .validation_result import ValidationResult

REFERENCE = ("Rayleigh 1879 inviscid dispersion relation with outer gas; Weber 1931 viscous long-wave "
             "extension")
RADIUS = 5e-6  # column radius a [m]: small so that the step count per e-folding stays low
OHNESORGE = 0.05  # mu_l / sqrt(rho_l sigma a): nearly inviscid, so both theories apply
EPS = 0.15  # initial amplitude / a (more than a particle spacing at n >= 7)
KA_VALUES = (0.45, 0.7, 0.9, 1.2)
EFOLDINGS = 2.5  # run length in e-foldings of the inviscid rate at ka = 0.7
MAX_AMPLITUDE = 0.4  # stop fitting once eps(t) exceeds this (nonlinear)


def liquid() -> dict:
    l1 = fluids.L1
    return {**l1, "mu": OHNESORGE * np.sqrt(l1["rho"] * l1["sigma"] * RADIUS)}


def rayleigh_rate(ka: float, a: float, sigma: float, rho_l: float, rho_g: float) -> float:
    if not 0 < ka < 1:
        return 0.0
    den = rho_l * special.i0(ka) / special.i1(ka) + rho_g * special.k0(ka) / special.k1(ka)
    return float(np.sqrt(sigma / a**3 * ka * (1 - ka**2) / den))


def weber_rate(ka: float, a: float, sigma: float, rho_l: float, mu_l: float) -> float:
    if not 0 < ka < 1:
        return 0.0
    nu, k = mu_l / rho_l, ka / a
    return float(-1.5 * nu * k**2 + np.sqrt(2.25 * nu**2 * k**4 + sigma * ka**2 * (1 - ka**2) / (2 * rho_l * a**3)))


def build_scene(n: int, ka: float, hoop: str = "paper", numerics: Numerics | None = None) -> tuple[Scene, float]:
    """n particles across the radius; returns the scene and the wavenumber actually used
    (the wavelength rounded to whole particle spacings)."""
    dx = RADIUS / n
    nx = int(round(2 * np.pi * RADIUS / ka / dx))
    wavelength = nx * dx
    k = 2 * np.pi / wavelength
    height = 4 * n * dx
    xy = lattice(0.0, wavelength, 0.0, height, dx)
    axis = 0.5 * height
    inside = np.abs(xy[:, 1] - axis) < RADIUS * (1 + EPS * np.cos(k * xy[:, 0]))
    liq, gas = fluids.liquid_phase(liquid()), fluids.gas_phase()
    p_back = liq.sigma / RADIUS
    rho_l = tait_density(p_back + (liq.sigma / RADIUS if hoop != "off" else 0.0), liq.rho0, liq.c, liq.gamma,
                         p_back)
    parts = stack_blocks([particle_block(xy[inside], KIND_CODES["fluid"], rho_l, phase=0),
                          particle_block(xy[~inside], KIND_CODES["fluid"], gas.rho0, phase=1)])
    scene = Scene(name="rayleigh_plateau", dx=dx, domain_lo=(0.0, 0.0), domain_hi=(wavelength, height),
                  periodic=(True, True), phases=(liq, gas), positions=parts["positions"],
                  velocities=parts["velocities"], phase=parts["phase"], kind=parts["kind"],
                  density=parts["density"], p_back=p_back, numerics=numerics or Numerics(),
                  slice_terms=SliceTerms(hoop=hoop, axis_y=axis))
    return scene, k


def amplitude(sim, k: float, wavelength: float) -> float:
    m = sim.phase == 0
    phase = np.exp(1j * k * sim.positions[m, 0])
    return float(np.abs(np.sum(sim.volume[m] * phase)) / (RADIUS * wavelength))


def growth(n: int, ka: float, hoop: str, threads=None, numerics=None, samples: int = 40,
           t_end: float | None = None) -> dict:
    """The mode's amplitude over ``samples`` times up to ``t_end`` [s] (None: EFOLDINGS of the
    inviscid rate at ka = 0.7), stopping early past MAX_AMPLITUDE, and its fitted growth rate."""
    if t_end is not None and not t_end > 0:
        raise ValueError(f"rayleigh_plateau: t_end = {t_end!r} s is out of range: allowed > 0")
    scene, k = build_scene(n, ka, hoop, numerics)
    liq, gas = scene.phases
    ka_used = k * RADIUS
    w_ref = rayleigh_rate(0.7, RADIUS, liq.sigma, liq.rho0, gas.rho0)
    t_end = EFOLDINGS / w_ref if t_end is None else t_end
    sim = Simulation(scene, threads=threads)
    wavelength = scene.domain_hi[0]
    ts, amps = [0.0], [amplitude(sim, k, wavelength)]
    for t in np.linspace(t_end / samples, t_end, samples):
        sim.advance_to(float(t))
        ts.append(sim.time)
        amps.append(amplitude(sim, k, wavelength))
        if amps[-1] > MAX_AMPLITUDE:
            break
    ts, amps = np.array(ts), np.array(amps)
    # Fit over the second half of the linear stage: the start-up transient (the column settling
    # to its Laplace pressure, the lattice shape relaxing) is over, nonlinearity not yet begun.
    fit = ts >= 0.3 * ts[-1]
    rate = float(np.polyfit(ts[fit], np.log(amps[fit]), 1)[0])
    return {"ka": ka_used, "hoop": hoop, "rate_1_s": rate,
            "rayleigh_1_s": rayleigh_rate(ka_used, RADIUS, liq.sigma, liq.rho0, gas.rho0),
            "weber_1_s": weber_rate(ka_used, RADIUS, liq.sigma, liq.rho0, liq.mu),
            "amplitude_start": float(amps[0]), "amplitude_end": float(amps[-1]),
            "amplitude_max_over_start": float(amps.max() / amps[0]), "t_end_s": float(ts[-1]),
            "steps": sim.steps, "particles": sim.n_particles}


def run(n: int = 8, threads: int | None = None, numerics: Numerics | None = None,
        ka_values=KA_VALUES) -> ValidationResult:
    t0 = time.perf_counter()
    rows = [growth(n, ka, "paper", threads, numerics) for ka in ka_values]
    sheet = growth(n, 0.7, "off", threads, numerics)
    unstable = [r for r in rows if r["ka"] < 1]
    ratios = [r["rate_1_s"] / r["rayleigh_1_s"] for r in unstable]
    for r in rows:
        r["ratio_rayleigh"] = r["rate_1_s"] / r["rayleigh_1_s"] if r["rayleigh_1_s"] else None
        r["ratio_weber"] = r["rate_1_s"] / r["weber_1_s"] if r["weber_1_s"] else None
    return ValidationResult(
        name="rayleigh_plateau", n=n, particles=rows[0]["particles"], steps=sum(r["steps"] for r in rows),
        wall_s=time.perf_counter() - t0,
        # The stable wavenumber (ka > 1) must not grow: its fitted rate is reported in `runs`.
        metric="max over ka < 1 of |omega_SPH / omega_Rayleigh - 1| (paper's hoop term, eps_y h = 3 dx)",
        error=float(max(abs(q - 1) for q in ratios)), reference=REFERENCE, threads=0,
        extra={"runs": rows, "ratios_to_rayleigh": ratios, "sheet_without_hoop": sheet,
               "sheet_grows": sheet["amplitude_max_over_start"] > 1.1, "ohnesorge": OHNESORGE, "radius_m": RADIUS})
