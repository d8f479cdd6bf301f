"""`cylinder`: the confined cylinder of Schaefer & Turek 1996, case 2D-1 (steady, Re = 20).

A channel of height H = 0.41 m with no-slip walls; a cylinder of diameter D = 0.1 m centred at
(0.2, 0.2) m, 0.01 m below the channel's middle; the parabolic inflow
u = 4 U_m y (H - y) / H^2, U_m = 0.3 m/s; rho = 1 kg/m^3, nu = 1e-3 m^2/s, so that
Re = U_mean D / nu = 20 with U_mean = 2 U_m / 3. The benchmark's answers (DFG benchmark, the
ranges its best solutions give): drag coefficient C_D = 2 F_x / (rho U_mean^2 D) in
[5.57, 5.59], lift coefficient C_L in [0.0104, 0.0110], recirculation length
L_a = x_r - 0.25 m in [0.0842, 0.0852], x_r the point behind the cylinder on y = 0.2 m where
the axial velocity turns positive again.

What differs from the benchmark, and why:
* The channel ends at x = 1.0 m (the benchmark's 2.2 m) at the non-reflecting outlet: the
  pressure disturbance of the cylinder decays along a channel as exp(-pi x / H), to 3e-3 of
  itself 0.75 m downstream, so the shorter channel changes the drag by less than that, at
  45 % of the particles.
* The fluid is weakly compressible, c = 10 U_m (Mach 0.1 on U_m): density varies by about
  Ma^2 / 2, 0.5 %, and the drag by the same order.
* The fluid starts at rest and the inflow ramps up over RAMP_TIME along half a cosine (the
  atomizer's `ramp_factor`): started with the profile everywhere, the fluid behind the
  cylinder moves off the wall at 0.3 m/s and the run blew up at n = 20 within 0.11 s. The
  coefficients and the wake are means over 6-36 s (``T_END``, ``SETTLE_TIME``), with standard
  errors from five batches of 6 s: the drag settles within 3 s, but the bubble's end wanders
  on a time of seconds, so only a long window knows it to a per cent or two.

The force on the cylinder is the momentum the scheme exchanges with its wall particles
(`Simulation.force_on_walls`), the pressure and transport-velocity parts reported apart. n counts
particles across D.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from ..atomizer.schemes import ramp_factor
from ..config import KIND_CODES, Numerics, Phase, Scene
from ..geometry import lattice, particle_block, wall_layers
from ..simulation import Simulation
from .open_channel import channel_with_open_ends
from .validation_result import ValidationResult

REFERENCE = ("Schaefer & Turek 1996 (DFG benchmark 2D-1, Re = 20): C_D 5.57-5.59, C_L 0.0104-0.0110, "
             "recirculation length 0.0842-0.0852 m")
CD_REFERENCE, CL_REFERENCE, LA_REFERENCE = 5.58, 0.0107, 0.0847
H, D = 0.41, 0.1
CENTRE = (0.2, 0.2)
LENGTH = 1.0  # channel length [m] (the benchmark's 2.2 m; see the docstring)
U_MAX = 0.3
U_MEAN = 2.0 * U_MAX / 3.0
RHO0, NU = 1.0, 1e-3
MU = RHO0 * NU
C = 10.0 * U_MAX
#: No background pressure in the momentum, as in Adami, Hu & Adams 2013: the transport velocity
#: holds the lattice with its own p_b = rho0 c^2, and the background pressure's term of Eq. 9
#: times the lattice's residue acts on the flow as a drag that shortens the wake. With the
#: transport velocity at N = 10, 15, 20, 30 the recirculation length is 0.073, 0.080, 0.077,
#: 0.079 m at p_back = 0 against 0.060, 0.074, 0.072, 0.076 m at a quarter of rho U_m^2 (the
#: default before) and 0.062 m at N = 15 with rho U_m^2; C_D 5.63-5.67 at both
#: (results/open_flow/cylinder_momentum_balance/runs.jsonl). Shifting (SHIFTING_NUMERICS) ran at a
#: quarter of rho U_m^2 and above only.
P_BACK = 0.0
#: The background pressure the records before stop 30 ran at (a quarter of rho U_m^2).
P_BACK_BEFORE = 0.25 * RHO0 * U_MAX**2
RAMP_TIME = 1.0  # [s]: three acoustic crossings of the channel's length, L / c = 0.33 s
#: [s]: 72 convective times D / U_mean. The drag settles within 3 s, the bubble does not settle
#: at all: the particles' noise in the slow flow near its end is slow (the one-second means of u
#: at the crossing wander by about 0.005 m/s, correlated over 1-3 s and over 0.04 m of the axis),
#: so the 3 s window of a 6 s run (the default before stop 38) moved the bubble by 7-10 % from one
#: window to the next. Over 6-36 s its standard error is 1.2-1.9 % (results/open_flow/cylinder_wake).
T_END = 36.0
#: [s]: the averages start here, or at half the run if that is earlier (a short test run).
SETTLE_TIME = 6.0
#: Batches of the averaging window for the standard errors; the bubble's is given only where a
#: batch (6 s at T_END) is longer than the noise's correlation time, measured 1-3 s.
BATCHES = 5
NOISE_CORRELATION_TIME = 3.0  # [s]
#: Morris' viscous operator: on the Taylor-Green vortex the paper's Eq. 7 decays 16-17 % too fast
#: on a deformed lattice (README, Validation), and at Re = 20 the drag is mostly viscous. The
#: transport velocity (F = 1) regularises the particles: with it C_D is 1.0-1.9 % high at
#: N = 8-30 by the wall force and agrees with a momentum balance to 0.4-0.8 %, and N = 30 runs
#: (results/open_flow/cylinder_momentum_balance/runs.jsonl). Shifting A = 2, the default before,
#: gave 2.4-3.1 % and blew up at N = 30 at a quarter of rho U_m^2.
DEFAULT_NUMERICS = Numerics(viscosity="morris1997", transport_velocity=1.0)
#: The former default, kept for the records that name it.
SHIFTING_NUMERICS = Numerics(viscosity="morris1997", shifting=2.0)
#: Force samples over the run, one every 0.06 s at T_END (about 80 steps at n = 10).
SAMPLES = 600


def inflow_profile(y: np.ndarray) -> np.ndarray:
    """Schaefer & Turek's parabolic inflow u(y) [m/s]."""
    return 4.0 * U_MAX * y * (H - y) / H**2


def build_scene(n: int = 10, numerics: Numerics | None = None, c: float = C, p_back: float = P_BACK) -> Scene:
    """The scene at n particles across D, with the fluid's sound speed c [m/s] and background
    pressure p_back [Pa]."""
    numerics = numerics or DEFAULT_NUMERICS
    dx = D / n
    layers = wall_layers(numerics.support_over_dx)
    R = 0.5 * D
    pts = lattice(0.0, LENGTH, 0.0, H, dx)
    r = np.hypot(pts[:, 0] - CENTRE[0], pts[:, 1] - CENTRE[1])
    fluid = particle_block(pts[r >= R], KIND_CODES["fluid"], RHO0)
    # The cylinder: rings dx apart inside its surface, each with its own spacing close to dx, so
    # that the wall's surface is a circle rather than the lattice's staircase.
    rings = []
    for k in range(layers):
        rk = R - (k + 0.5) * dx
        m = max(int(round(2.0 * math.pi * rk / dx)), 3)
        phi = (np.arange(m) + 0.5 * (k % 2)) * 2.0 * math.pi / m
        rings.append(np.column_stack([CENTRE[0] + rk * np.cos(phi), CENTRE[1] + rk * np.sin(phi)]))
    cylinder = particle_block(np.concatenate(rings), KIND_CODES["wall"], RHO0)
    # The inflow buffer starts at rest: `run` ramps it up.
    return channel_with_open_ends("cylinder", dx, LENGTH, H, [fluid, cylinder],
                                  Phase("fluid", rho0=RHO0, c=c, mu=MU, gamma=7.0), p_back, numerics)


def cylinder_particles(sim: Simulation) -> np.ndarray:
    """The cylinder's wall particles (flags in the current particle order)."""
    r = np.hypot(sim.positions[:, 0] - CENTRE[0], sim.positions[:, 1] - CENTRE[1])
    return (sim.kind == KIND_CODES["wall"]) & (r < 0.5 * D)


def axis_points(dx: float) -> np.ndarray:
    """Points on the line y = 0.2 m from just behind the cylinder to 3 D beyond, a tenth of dx apart."""
    x_rear = CENTRE[0] + 0.5 * D
    xs = np.arange(x_rear + 0.25 * dx, x_rear + 3.0 * D, 0.1 * dx)
    return np.column_stack([xs, np.full_like(xs, CENTRE[1])])


def recirculation_length(xs: np.ndarray, u: np.ndarray) -> float:
    """x_r - 0.25 m: where u(x) on the line behind the cylinder turns positive [m] (linear
    interpolation between samples; 0 if u is never negative there)."""
    turn = np.nonzero((u[:-1] < 0.0) & (u[1:] >= 0.0))[0]
    if turn.size == 0:
        return 0.0
    k = turn[0]
    x_r = xs[k] - u[k] * (xs[k + 1] - xs[k]) / (u[k + 1] - u[k])
    return float(x_r - (CENTRE[0] + 0.5 * D))


def bubble_crossing(xs: np.ndarray, batch_means: np.ndarray, dx: float) -> tuple[float, float, np.ndarray]:
    """The bubble of the batches' pooled mean profile (``batch_means``: one axis profile u(xs) per
    batch of equal length), the pooled profile's slope at its end [1/s] (a least-squares line
    over +-2 dx) and each batch's u there [m/s]; slope and u are NaN where there is no bubble."""
    mean = batch_means.mean(axis=0)
    la = recirculation_length(xs, mean)
    if la == 0.0:
        return la, float("nan"), np.full(len(batch_means), np.nan)
    x_r = la + CENTRE[0] + 0.5 * D
    near = np.abs(xs - x_r) <= 2.0 * dx
    slope = float(np.polyfit(xs[near], mean[near], 1)[0])
    return la, slope, np.array([np.interp(x_r, xs, b) for b in batch_means])


def recirculation_length_with_error(xs: np.ndarray, batch_means: np.ndarray, dx: float) -> tuple[float, float]:
    """The bubble of the batches' pooled mean profile and its standard error [m] by the batch
    means: the spread of the batches' u at the crossing, over sqrt(batches), divided by the
    pooled profile's slope there (`bubble_crossing`). NaN where there is no bubble or the slope
    is not positive."""
    la, slope, at_crossing = bubble_crossing(xs, batch_means, dx)
    if not slope > 0:
        return la, float("nan")
    return la, float(at_crossing.std(ddof=1) / math.sqrt(len(batch_means)) / slope)


def apply_inflow_ramp(sim: Simulation, t_next: float) -> bool:
    """Give the inflow buffer the ramped profile for the sample from ``sim.time`` to ``t_next``
    (the ramp's mean over it); True once the sample starts at the ramp's end, when the profile
    set is the full one and later samples need no call."""
    buffer = sim.kind == KIND_CODES["inflow"]
    speed = ramp_factor(0.5 * (min(sim.time, RAMP_TIME) + min(t_next, RAMP_TIME)), RAMP_TIME)
    sim.wall_velocity[buffer, 0] = speed * inflow_profile(sim.positions[buffer, 1])
    return sim.time >= RAMP_TIME


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None,
        t_end: float = T_END, c: float = C, p_back: float = P_BACK,
        observe: Callable[[Simulation], None] | None = None) -> ValidationResult:
    """The 2D-1 run at n particles across D; ``observe(sim)``, if given, is called after each of
    the SAMPLES force samples (a diagnostic's hook: results/open_flow/cylinder_momentum_balance)."""
    t0 = time.perf_counter()
    scene = build_scene(n, numerics, c, p_back)
    sim = Simulation(scene, threads=threads)
    scale = 0.5 * RHO0 * U_MEAN**2 * D
    times, cd, cl, cd_p, cd_t = [], [], [], [], []
    line = axis_points(scene.dx)
    t_from = min(SETTLE_TIME, 0.5 * t_end)
    u_line = []
    ramped = False
    for k in range(1, SAMPLES + 1):
        # The buffer takes the ramped profile at each sample's start (every t_end / SAMPLES: 0.06 s at T_END).
        t_next = k * t_end / SAMPLES
        if not ramped:
            ramped = apply_inflow_ramp(sim, t_next)
        sim.advance_to(t_next)
        f = sim.force_on_walls(cylinder_particles(sim))
        times.append(sim.time)
        cd.append(float(f["total"][0] / scale))
        cl.append(float(f["total"][1] / scale))
        cd_p.append(float(f["pressure"][0] / scale))
        cd_t.append(float(f["transport"][0] / scale))
        if sim.time > t_from:  # the wake's velocity over the averaging window
            u_line.append(sim.sample(line)[:, 2])
        if observe is not None:
            observe(sim)
    # The force of one instant carries the particles' acoustic noise (about 10 % of C_D at
    # n = 10, measured): the coefficients and the wake's velocity (for the recirculation
    # length) are means over the window after t_from; each uncertainty is the standard error of
    # BATCHES batch means, the coefficients' settling the change from the first batch to the last.
    window = np.asarray(times) > t_from
    blocks = {name: np.array([b.mean() for b in np.array_split(np.asarray(v)[window], BATCHES)])
              for name, v in (("cd", cd), ("cl", cl), ("cd_p", cd_p), ("cd_t", cd_t))}
    cd_mean, cl_mean = float(blocks["cd"].mean()), float(blocks["cl"].mean())
    wake_batches = np.array([b.mean(axis=0) for b in np.array_split(np.asarray(u_line), BATCHES)])
    la, la_error = recirculation_length_with_error(line[:, 0], wake_batches, scene.dx)
    if (t_end - t_from) / BATCHES < NOISE_CORRELATION_TIME or not math.isfinite(la_error):
        la_error = None  # batches shorter than the noise's correlation time (or no bubble): no error bar
    return ValidationResult(
        name="cylinder", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=time.perf_counter() - t0,
        metric="|C_D / 5.58 - 1|, C_D the mean after min(6 s, half the run)",
        error=abs(cd_mean / CD_REFERENCE - 1.0), reference=REFERENCE, threads=sim.threads,
        extra={"drag_coefficient": cd_mean, "drag_coefficient_spread": float(blocks["cd"].std(ddof=1) / math.sqrt(BATCHES)),
               "drag_change_over_window": float(blocks["cd"][-1] - blocks["cd"][0]) / abs(cd_mean),
               "drag_coefficient_pressure_part": float(blocks["cd_p"].mean()),
               "drag_coefficient_transport_part": float(blocks["cd_t"].mean()),
               "drag_noise_rms": float(np.std(np.asarray(cd)[window])),
               "lift_coefficient": cl_mean, "lift_coefficient_spread": float(blocks["cl"].std(ddof=1) / math.sqrt(BATCHES)),
               "recirculation_length_m": la, "recirculation_length_error": abs(la / LA_REFERENCE - 1.0),
               "recirculation_length_standard_error_m": la_error, "averaged_from_s": t_from,
               "drag_history": {"t_s": times, "c_d": cd, "c_l": cl}, "fluid_particles_end": int(sim.fluid.sum()),
               "t_end_s": t_end, "p_back_pa": p_back, "mach": U_MAX / c, "reynolds": U_MEAN * D / NU})
