"""`cylinder_shedding`: the confined cylinder of Schaefer & Turek 1996, case 2D-2 (Re = 100).

The channel, cylinder and fluid of `cylinder` (case 2D-1), with the parabolic inflow at
U_m = 1.5 m/s, so that Re = U_mean D / nu = 100 with U_mean = 2 U_m / 3 = 1 m/s. The wake sheds
vortices; the benchmark's answers (the ranges its best solutions give) are the Strouhal number
St = D f / U_mean in [0.2950, 0.3050], f the frequency of the lift, the largest drag coefficient
over a period in [3.22, 3.24] and the largest lift coefficient in [0.99, 1.01].

What differs from the benchmark, and why: as in `cylinder`, the channel ends at x = 1.0 m at
the characteristic outlet (8 D behind the cylinder; the benchmark's 2.2 m), the fluid is weakly
compressible at c = 10 U_m and starts at rest with the inflow ramped along half a cosine
(RAMP_TIME, 7 acoustic crossings of the channel). The particles are kept regular by the
transport velocity (Adami et al. 2013, F = 1: the regularising push enters the advection, not
the momentum) in place of 2D-1's shifting, at a background pressure of rho U_m^2 / 4. With it the
wake sheds from N = 15 on, at St 2.5 % (N = 15) and 1.6 % (N = 20) below the benchmark; with
2D-1's scheme (shifting A = 2, p_back = rho U_m^2; a quarter of that blew up) only from N = 20
on, 3.8 % below it (README "Confined cylinder, 2D-2").

The frequency is read off the lift after the shedding has grown to its full amplitude: the
lift, low-pass filtered at LOWPASS_HZ (three times the benchmark's frequency: the particles'
acoustic noise lies far above it, at c / dx), its mean removed, crosses zero upwards once a
period; f is one over the mean spacing of those crossings in the second half of the run (less
one cut-off period at the end, where the filter's padding pins the lift to its noisy samples). The
largest coefficients are the filtered signals' maxima per period, averaged over the periods.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy import signal

from ..atomizer.schemes import ramp_factor
from ..config import KIND_CODES, Numerics
from ..simulation import Simulation
from . import cylinder
from .validation_result import ValidationResult

REFERENCE = ("Schaefer & Turek 1996 (DFG benchmark 2D-2, Re = 100): St 0.2950-0.3050, C_D max 3.22-3.24, "
             "C_L max 0.99-1.01")
ST_REFERENCE, CD_MAX_REFERENCE, CL_MAX_REFERENCE = 0.30, 3.23, 1.00
U_MAX = 1.5
U_MEAN = 2.0 * U_MAX / 3.0
C = 10.0 * U_MAX
P_BACK = cylinder.RHO0 * U_MAX**2 / 4
RAMP_TIME = 0.5  # [s]: 7 acoustic crossings of the channel (L / c = 0.067 s), 5 convective times D / U_mean
T_END = 8.0  # [s]: 80 convective times, about 24 shedding periods
SAMPLE_DT = 0.005  # [s]: 67 force samples a shedding period (T = D / (St U_mean) = 0.33 s)
LOWPASS_HZ = 9.0  # three times the benchmark's shedding frequency, 3 Hz
DEFAULT_NUMERICS = Numerics(viscosity="morris1997", transport_velocity=1.0, shifting=0.0)
#: Fewest lift periods in the analysed half of the run for a frequency to be reported.
MIN_PERIODS = 5
#: Largest scatter of the periods (standard deviation / mean) of a lift that sheds.
MAX_PERIOD_SPREAD = 0.2


def inflow_profile(y: np.ndarray) -> np.ndarray:
    """Schaefer & Turek's parabolic inflow of case 2D-2, u(y) [m/s]."""
    return 4.0 * U_MAX * y * (cylinder.H - y) / cylinder.H**2


def lowpass(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``x`` sampled at times ``t`` [s], low-passed at LOWPASS_HZ (4th-order Butterworth, run
    forwards and backwards: no phase shift, so the crossings keep their times)."""
    fs = 1.0 / float(np.median(np.diff(t)))
    b, a = signal.butter(4, LOWPASS_HZ / (0.5 * fs))
    return signal.filtfilt(b, a, x)


def shedding_frequency(t: np.ndarray, lift: np.ndarray, t_from: float) -> dict:
    """The lift's period from its upward zero crossings after ``t_from`` [s] (filtered as the
    module's docstring says): frequency [Hz] and its standard error, the number of periods, the
    crossings and the filtered lift. The frequency is None where the lift does not oscillate:
    fewer than MIN_PERIODS crossings, or periods that scatter by more than MAX_PERIOD_SPREAD of
    their mean (low-passed noise also crosses its mean, at irregular intervals)."""
    smooth = lowpass(t, lift)
    # filtfilt's padding pins the filtered ends to the raw end samples, noise and all (C_L RMS
    # about 1): within 5 samples of an end the filtered lift is off by up to the raw noise, and an
    # outlier there adds a crossing. One period of the cut-off (22 samples) is left out at each end.
    edge = 1.0 / LOWPASS_HZ
    keep = (t >= max(t_from, t[0] + edge)) & (t <= t[-1] - edge)
    ts, ls = t[keep], smooth[keep] - smooth[keep].mean()
    k = np.nonzero((ls[:-1] < 0.0) & (ls[1:] >= 0.0))[0]
    crossings = ts[k] - ls[k] * (ts[k + 1] - ts[k]) / (ls[k + 1] - ls[k])
    periods = np.diff(crossings)
    result = {"frequency_hz": None, "frequency_error_hz": None, "periods": int(periods.size),
              "period_spread": float(periods.std() / periods.mean()) if periods.size > 1 else None,
              "crossings_s": crossings.tolist(), "smooth": smooth}
    if periods.size < MIN_PERIODS or result["period_spread"] > MAX_PERIOD_SPREAD:
        return result
    # Crossing k at t_0 + k T: the least-squares T, whose error falls as N^-3/2 with the jitter
    # of each crossing (the differences of successive crossings would share their errors).
    index = np.arange(crossings.size)
    (period, _), cov = np.polyfit(index, crossings, 1, cov=True)
    result["frequency_hz"] = float(1.0 / period)
    result["frequency_error_hz"] = float(math.sqrt(cov[0, 0]) / period**2)
    return result


def period_maxima(t: np.ndarray, x: np.ndarray, crossings: list[float]) -> float:
    """Mean over the periods between successive ``crossings`` of the largest value of ``x``."""
    peaks = [x[(t >= a) & (t < b)].max() for a, b in zip(crossings[:-1], crossings[1:])]
    return float(np.mean(peaks))


def plot_wake(sim: Simulation, t: np.ndarray, cl: np.ndarray, smooth: np.ndarray, path) -> None:
    """PNG: the fluid's cross-stream velocity v at the end (a vortex street shows as a chain of
    alternating signs behind the cylinder; a steady wake as two mirrored lobes) above the lift
    history, raw and filtered."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fluid = sim.fluid
    x, y = sim.positions[fluid, 0], sim.positions[fluid, 1]
    v = sim.velocities[fluid, 1]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(10, 6.4), gridspec_kw={"height_ratios": [1.1, 1]})
    lim = 0.6 * U_MAX
    # Marker area of one particle's spacing: the axes span about 500 points per metre.
    art = ax.scatter(x, y, c=v, s=(500 * sim.scene.dx) ** 2, marker="s", cmap="RdBu_r", vmin=-lim, vmax=lim,
                     linewidths=0)
    ax.add_patch(matplotlib.patches.Circle(cylinder.CENTRE, 0.5 * cylinder.D, color="0.3"))
    ax.set_aspect("equal")
    ax.set(xlim=(0, 1.0), ylim=(0, cylinder.H), xlabel="x [m]", ylabel="y [m]",
           title=f"v at t = {sim.time:.2f} s, N = {round(cylinder.D / sim.scene.dx)} across D")
    fig.colorbar(art, ax=ax, label="v [m/s]", shrink=0.8)
    bx.plot(t, cl, lw=0.3, color="0.7", label="C_L, each sample")
    bx.plot(t, smooth, lw=1.2, label=f"low-passed at {LOWPASS_HZ:g} Hz")
    bx.axhline(CL_MAX_REFERENCE, ls="--", color="k", lw=0.8, label="benchmark C_L max")
    bx.axhline(-CL_MAX_REFERENCE, ls="--", color="k", lw=0.8)
    bx.set(xlabel="t [s]", ylabel="C_L", xlim=(0, t[-1]), ylim=(-2.5, 2.5))
    bx.legend(loc="lower left", fontsize=8, ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def analyse_forces(t: np.ndarray, cd: np.ndarray, cl: np.ndarray, t_end: float) -> tuple[float, dict]:
    """The record's error (|St / 0.30 - 1|; inf where the lift does not shed) and its fields,
    from the force history: drag and lift coefficients sampled at times ``t`` [s] over a run of
    ``t_end`` [s], analysed over its second half. `run` calls it; so can anyone holding a stored
    history (results/open_flow/cylinder_shedding/reanalyse.py)."""
    shed = shedding_frequency(t, cl, 0.5 * t_end)
    late = t >= 0.5 * t_end
    extra = {"periods": shed["periods"], "period_spread": shed["period_spread"],
             "shedding": shed["frequency_hz"] is not None,
             "drag_coefficient_mean": float(cd[late].mean()),
             "lift_rms_lowpassed": float(np.std(shed["smooth"][late]))}
    if shed["frequency_hz"] is None:
        return math.inf, extra
    st = shed["frequency_hz"] * cylinder.D / U_MEAN
    cd_smooth = lowpass(t, cd)
    cross = shed["crossings_s"]
    extra.update(strouhal=st, strouhal_error=shed["frequency_error_hz"] * cylinder.D / U_MEAN,
                 shedding_frequency_hz=shed["frequency_hz"],
                 drag_coefficient_max=period_maxima(t, cd_smooth, cross),
                 lift_coefficient_max=period_maxima(t, shed["smooth"], cross),
                 drag_noise_rms=float(np.std((cd - cd_smooth)[late])))
    return abs(st / ST_REFERENCE - 1.0), extra


def run(n: int = 15, threads: int | None = None, numerics: Numerics | None = None,
        t_end: float = T_END, p_back: float = P_BACK, plot=None) -> ValidationResult:
    """The run at ``n`` particles across D (15, the coarsest that sheds with the default scheme:
    about 35 min on one thread); ``plot``: a PNG path for `plot_wake` at the end (None: no
    picture)."""
    if not 2.0 <= t_end <= 100.0:
        raise ValueError(f"cylinder_shedding: t_end = {t_end!r} s is out of range: allowed [2, 100] "
                         f"(the shedding needs the second half of the run to hold {MIN_PERIODS} periods)")
    t0 = time.perf_counter()
    scene = cylinder.build_scene(n, numerics or DEFAULT_NUMERICS, C, p_back)
    sim = Simulation(scene, threads=threads)
    scale = 0.5 * cylinder.RHO0 * U_MEAN**2 * cylinder.D
    samples = int(round(t_end / SAMPLE_DT))
    times, cd, cl, cd_t = [], [], [], []
    for k in range(1, samples + 1):
        t_next = k * t_end / samples
        if sim.time < RAMP_TIME:
            buffer = sim.kind == KIND_CODES["inflow"]
            speed = ramp_factor(0.5 * (sim.time + t_next), RAMP_TIME) if t_next < RAMP_TIME else 1.0
            sim.wall_velocity[buffer, 0] = speed * inflow_profile(sim.positions[buffer, 1])
        sim.advance_to(t_next)
        f = sim.force_on_walls(cylinder.cylinder_particles(sim))
        times.append(sim.time)
        cd.append(float(f["total"][0] / scale))
        cl.append(float(f["total"][1] / scale))
        cd_t.append(float(f["transport"][0] / scale))
    t, cd_a, cl_a = np.asarray(times), np.asarray(cd), np.asarray(cl)
    error, extra = analyse_forces(t, cd_a, cl_a, t_end)
    if plot is not None:
        plot_wake(sim, t, cl_a, lowpass(t, cl_a), plot)
    extra = {"t_end_s": t_end, "p_back_pa": p_back, "mach": U_MAX / C, "reynolds": U_MEAN * cylinder.D / cylinder.NU,
             **extra, "fluid_particles_end": int(sim.fluid.sum()),
             # c_d_transport: the transport velocity's stress on the wall pairs, part of c_d
             "force_history": {"t_s": times, "c_d": cd, "c_l": cl, "c_d_transport": cd_t}}
    return ValidationResult(
        name="cylinder_shedding", n=n, particles=sim.n_particles, steps=sim.steps,
        wall_s=time.perf_counter() - t0,
        metric="|St / 0.30 - 1|, St from the lift's zero crossings over the second half of the run",
        error=error, reference=REFERENCE, threads=sim.threads, extra=extra)
