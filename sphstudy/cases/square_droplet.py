"""`square_droplet`: a square of liquid (the area of a circle of radius R) in gas, periodic box
of 4 R, relaxes to a circle under surface tension. Reported: the circularity of the final shape
and its Laplace pressure against sigma / R_eq, R_eq = sqrt(area / pi) of the liquid.

Liquid: L1 with its viscosity lowered tenfold, mu_l = 0.02 Pa s (density and sigma of L1).
Why: with L1's 0.2 Pa s the droplet is strongly overdamped (Oh = mu / sqrt(rho sigma R) = 5 at
R = 20 um) and creeps to the circle on the visco-capillary time mu R / sigma = 62 us = 42 000
steps at R = 10 dx (the gas's c = 340 m/s sets dt = 1.5 ns). At 0.02 Pa s, Oh = 0.5: near
critical damping of the square's leading deviation (the n = 4 mode), which is the quickest way
to the circle; t_r = mu R / sigma = 6.2 us, and the run is RELAXATION_TIMES = 3 of it. Measured:
the circularity's distance to its final value falls e-fold in about 0.4 t_r, and it changes by
less than 1e-3 after 2 t_r (4e-4 over the last t_r at R = 10 dx, 6e-4 at 20 dx).

Circularity: the outer boundary radius of the liquid in N_BINS angular bins about its centre of
mass, r_k = (largest distance of a liquid particle in bin k) + dx / 2, and
circularity = 1 - std(r_k) / mean(r_k). It is 1 for a circle and 1 - 0.105 for a square
(r = a / cos(theta)); on the lattice at R = 10 dx the initial square gives 0.877 and a lattice
circle 0.988 (0.875 and 0.997 at 20 dx). (The ratio of the principal second moments, used by
`droplet.circularity`, is 1 for both a square and a circle and cannot tell them apart.)
min(r_k) / max(r_k) is reported beside it (0.73 for the square, 0.97 for the lattice circle).

`error`: |dp - sigma / R_eq| / (sigma / R_eq), dp averaged over the samples of the last
relaxation time (the acoustic ringing of the liquid, period 2 R / c_l = 0.8 us, moves a single
sample by about 2 %); dp as in `laplace` (liquid inside R_eq - support minus gas beyond
R_eq + support).

Measured (defaults): R = 10 dx: error 0.92 %, circularity 0.877 -> 0.992 (min/max 0.73 -> 0.978);
R = 20 dx: error 0.07 %, circularity 0.875 -> 0.996 (0.74 -> 0.990).
"""

from __future__ import annotations

import time

import numpy as np

from ..config import Numerics, Scene
from ..simulation import Simulation
from . import droplet, fluids
from .validation_result import ValidationResult

REFERENCE = ("a square droplet must relax to a circle; 2D Laplace law dp = sigma / R_eq, R_eq = sqrt(area / pi) "
             "(surface tension after Adami, Hu & Adams 2010, J. Comput. Phys. 229:5011)")
LIQUID = {**fluids.L1, "mu": 0.02}  # L1 with a tenth of its viscosity: Oh = 0.5 at R = 20 um (see above)
RADIUS = droplet.RADIUS  # radius of the circle of the same area [m]
# Periodic box side / R, as in `laplace`. At 3 R the gas beyond R + support lies within a support
# of the neighbouring image's interface and the measured jump drops by 4.5 % (R = 10 dx).
BOX_OVER_RADIUS = 4.0
RELAXATION_TIMES = 3.0  # run length in units of t_r = mu_l R / sigma (converged by about 2 t_r)
SAMPLES_PER_RELAXATION_TIME = 10
N_BINS = 24  # angular bins of the boundary radius (resolves the square's n = 4 shape 6 times over)


def build_scene(n: int = 10, numerics: Numerics | None = None, radius: float = RADIUS,
                liquid: dict = LIQUID) -> Scene:
    """The square of side sqrt(pi) R on the lattice, at rest, the liquid at the gas pressure."""
    return droplet.droplet_scene("square_droplet", n, shape="square", box_over_radius=BOX_OVER_RADIUS,
                                 numerics=numerics, radius=radius, liquid=liquid)


def boundary_radii(positions: np.ndarray, centre: np.ndarray, dx: float, bins: int = N_BINS) -> np.ndarray:
    """Outer radius of a particle set in `bins` equal angular bins about `centre` [m]: the largest
    distance of a particle in each bin plus dx / 2 (a particle stands for a cell of side dx).
    An empty bin (only for sets far coarser than the bins) gives NaN."""
    rel = np.asarray(positions) - np.asarray(centre)
    theta = np.arctan2(rel[:, 1], rel[:, 0])
    r = np.hypot(rel[:, 0], rel[:, 1])
    k = np.minimum(((theta + np.pi) / (2.0 * np.pi) * bins).astype(int), bins - 1)
    out = np.full(bins, -np.inf)
    np.maximum.at(out, k, r)
    out[~np.isfinite(out)] = np.nan
    return out + 0.5 * dx


def circularity_of(positions: np.ndarray, centre: np.ndarray, dx: float, bins: int = N_BINS) -> tuple[float, float]:
    """(1 - std(r) / mean(r), min(r) / max(r)) of the boundary radii r of :func:`boundary_radii`."""
    r = boundary_radii(positions, centre, dx, bins)
    return float(1.0 - np.nanstd(r) / np.nanmean(r)), float(np.nanmin(r) / np.nanmax(r))


def circularity(sim, phase: int = 0, bins: int = N_BINS) -> tuple[float, float]:
    """Circularity of a phase of a running simulation (see :func:`circularity_of`)."""
    m = sim.phase == phase
    return circularity_of(sim.positions[m], droplet.centre_of(sim, phase), sim.scene.dx, bins)


def run(n: int = 10, threads: int | None = None, numerics: Numerics | None = None,
        radius: float = RADIUS, relaxation_times: float = RELAXATION_TIMES) -> ValidationResult:
    if n < 6:
        raise ValueError(f"n = {n} is out of range for square_droplet: allowed >= 6")
    t0 = time.perf_counter()
    scene = build_scene(n, numerics=numerics, radius=radius)
    liquid = scene.phases[0]
    liquid_mask = scene.phase == 0
    area = float(np.count_nonzero(liquid_mask)) * scene.dx**2  # the square's area on the lattice
    r_eq = float(np.sqrt(area / np.pi))
    laplace = liquid.sigma / r_eq
    t_r = liquid.mu * radius / liquid.sigma
    t_end = relaxation_times * t_r
    sim = Simulation(scene, threads=threads)
    support = sim._solver.support
    c0 = circularity_of(scene.positions[liquid_mask], scene.positions[liquid_mask].mean(axis=0), scene.dx)
    samples = max(2, int(round(relaxation_times * SAMPLES_PER_RELAXATION_TIME)))
    history = {"t_over_tr": [], "circularity": [], "min_over_max": [], "dp_over_laplace": [],
               "max_speed_m_s": []}
    for t in np.linspace(0.0, t_end, samples + 1)[1:]:
        sim.advance_to(float(t))
        circ, mm = circularity(sim)
        dp, _, _ = droplet.pressure_jump(sim, r_eq, support)
        history["t_over_tr"].append(float(t / t_r))
        history["circularity"].append(circ)
        history["min_over_max"].append(mm)
        history["dp_over_laplace"].append(float(dp / laplace))
        history["max_speed_m_s"].append(float(sim.max_speed()))
    wall = time.perf_counter() - t0
    t_hist = np.array(history["t_over_tr"])
    last = t_hist >= t_hist[-1] - 1.0 + 1e-9  # the samples of the last relaxation time
    dp_mean = float(np.mean(history["dp_over_laplace"]) if not last.any()
                    else np.mean(np.array(history["dp_over_laplace"])[last]))
    circ_hist = np.array(history["circularity"])
    one_tr_before = t_hist <= t_hist[-1] - 1.0 + 1e-9
    circ_change = float(abs(circ_hist[-1] - circ_hist[one_tr_before][-1])) if one_tr_before.any() else float("nan")
    # The liquid's area at the end, from its masses and densities (compressibility: ~1e-3).
    m = sim.phase == 0
    area_end = float(np.sum(sim.mass[m] / sim.density[m]))
    speed = np.hypot(sim.velocities[:, 0], sim.velocities[:, 1])
    return ValidationResult(
        name="square_droplet", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"|dp - sigma/R_eq| / (sigma/R_eq) of the relaxed droplet, dp averaged over the last of "
               f"{relaxation_times:g} relaxation times mu_l R / sigma; circularity = 1 - std/mean of the "
               f"outer boundary radius in {N_BINS} angular bins",
        error=abs(dp_mean - 1.0), reference=REFERENCE, threads=sim.threads,
        extra={"radius_m": radius, "r_eq_m": r_eq, "dx_m": scene.dx, "mu_l_pa_s": liquid.mu,
               "ohnesorge": liquid.mu / float(np.sqrt(liquid.rho0 * liquid.sigma * radius)),
               "relaxation_time_s": t_r, "t_end_s": t_end, "relaxation_times": relaxation_times,
               "circularity_initial": c0[0], "circularity_final": circ_hist[-1].item(),
               "min_over_max_initial": c0[1], "min_over_max_final": history["min_over_max"][-1],
               "circularity_change_last_relaxation_time": circ_change,
               "dp_over_laplace_mean_last": dp_mean, "dp_over_laplace_final": history["dp_over_laplace"][-1],
               "laplace_pa": laplace, "area_change": area_end / area - 1.0,
               "max_speed_over_sigma_mu": float(speed.max() * liquid.mu / liquid.sigma),
               "history": history})
