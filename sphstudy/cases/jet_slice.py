"""`jet_laplace` and `axis_droplet`: static liquid shapes on the axis of a 2D slice, where the
hoop curvature term (Eq. 10) must supply the second principal curvature.

* A liquid column |y| < R, periodic in x, is the slice of a cylinder: dp = sigma / R with the
  hoop term, about 0 without (the slice's own interfaces are flat).
* A droplet centred on the axis is the slice of a sphere: dp = 2 sigma / R. The paper's form
  sigma / |y| and the consistent form with the curvature n_y / y are both reported.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..config import KIND_CODES, SliceTerms
from ..eos import tait_density
from ..geometry import lattice, particle_block, stack_blocks
from ..simulation import Simulation
from . import droplet, fluids
from .validation_result import ValidationResult

REFERENCE_JET = "cylinder Laplace law dp = sigma / R (hoop curvature only)"
REFERENCE_DROP = "sphere Laplace law dp = 2 sigma / R"
RADIUS = droplet.RADIUS
VISCOUS_TIMES = 1.0


STARTS = ("answer", "gas")


def _check_start(start: str) -> None:
    if start not in STARTS:
        raise ValueError(f"start = {start!r} is unknown: allowed {', '.join(STARTS)} (the liquid at the answer's "
                         "pressure, or at the gas pressure)")


def column_scene(n: int, hoop: str, radius: float = RADIUS, numerics=None, start: str = "answer"):
    """The column; ``start`` "answer": the liquid at sigma / R above the gas (through its masses),
    "gas": at the gas pressure, so that the hoop term must produce the jump."""
    _check_start(start)
    dx = radius / n
    box = 4 * n * dx
    xy = lattice(0.0, box, 0.0, box, dx)
    axis = 0.5 * box
    inside = np.abs(xy[:, 1] - axis) < radius
    liq, gas = fluids.liquid_phase(), fluids.gas_phase()
    p_back = liq.sigma / radius
    dp = liq.sigma / radius if hoop != "off" and start == "answer" else 0.0
    rho_l = tait_density(p_back + dp, liq.rho0, liq.c, liq.gamma, p_back)
    parts = stack_blocks([particle_block(xy[inside], KIND_CODES["fluid"], rho_l, phase=0),
                          particle_block(xy[~inside], KIND_CODES["fluid"], gas.rho0, phase=1)])
    from ..config import Numerics, Scene

    return Scene(name="jet_laplace", dx=dx, domain_lo=(0.0, 0.0), domain_hi=(box, box), periodic=(True, True),
                 phases=(liq, gas), positions=parts["positions"], velocities=parts["velocities"],
                 phase=parts["phase"], kind=parts["kind"], density=parts["density"], p_back=p_back,
                 numerics=numerics or Numerics(), slice_terms=SliceTerms(hoop=hoop, axis_y=axis))


def column_jump(sim, axis: float, radius: float) -> float:
    r = np.abs(sim.positions[:, 1] - axis)
    s = sim._solver.support
    inner = (sim.phase == 0) & (r < radius - s)
    outer = (sim.phase == 1) & (r > radius + s)
    return float(sim.pressure[inner].mean() - sim.pressure[outer].mean())


#: Viscous times a column started at the gas pressure runs: its width oscillates about 20 % of
#: the jump at first (dp/(sigma/R) 0.34, 0.89, 1.20, 1.21, 1.07, ... every 0.1 of a viscous
#: time at n = 10) and is steady to 1e-3 after two.
VISCOUS_TIMES_FROM_GAS = 3.0


def settle(scene, radius, threads, viscous_times: float = VISCOUS_TIMES):
    liq = scene.phases[0]
    sim = Simulation(scene, threads=threads)
    sim.advance_to(viscous_times * radius**2 * liq.rho0 / liq.mu)
    return sim


def column_radius(sim, box_length: float) -> float:
    """The column's half-width now: the liquid's area (its particles' volumes) over 2 L_x."""
    return float(np.sum(sim.volume[sim.phase == 0])) / (2 * box_length)


def delta_moments(sim, axis: float, radius: float) -> dict:
    """The surface delta |grad C| of the column's interfaces, summed across them per unit length:
    its integral (1 for an exact delta), and the integral of delta R / |y| eps_y, which the paper's
    hoop term multiplies sigma / R by -- the pressure jump it holds, over sigma / R."""
    delta = np.asarray(sim._solver.interface_normals).reshape(-1, 3)[:, 2]  # per particle, 0 off the interface
    y = sim.positions[:, 1] - axis
    h = sim.scene.slice_terms.axis_damping_over_dx * sim.scene.dx
    eps = 1.0 - np.exp(-(y / h) ** 2)
    length = 2 * (sim.scene.domain_hi[0] - sim.scene.domain_lo[0])  # two interfaces
    w = delta * sim.volume / length
    return {"delta_integral": float(w.sum()),
            "delta_integral_R_over_y": float(np.sum(w * eps * radius / np.maximum(np.abs(y), 1e-300))),
            "delta_centroid_depth_over_dx": float(np.sum(w * (radius - np.abs(y))) / w.sum() / sim.scene.dx)}


def run_jet(n: int = 10, threads: int | None = None, numerics=None, start: str = "answer") -> ValidationResult:
    """The column with the paper's, the consistent and no hoop term; ``start`` "gas" starts the
    liquid at the gas pressure (the jump must be produced), "answer" at sigma / R above it.

    Its convergence (issue 14): the pressure jump the hoop term holds is sigma / R times the
    integral of delta R / |y| across the interface (``delta_moments``). The delta of the
    density-weighted colour gradient (Adami 2010) integrates to 1.0007 across a flat interface
    and its centroid lies 0.57 dx inside R, where 1 / |y| = 1 / (R - 0.57 dx): dp / (sigma / R)
    1.061, 1.029, 1.014 at n = 10, 20, 40 (measured 1.063, 1.030, 1.015), an error of first order.
    Until the second liquid row kept its share of the delta (InterfaceField::valid) the integral
    was 0.926 and the error grew with n, to its 7.4 % deficit.
    """
    _check_start(start)
    t0 = time.perf_counter()
    out = {}
    times = VISCOUS_TIMES if start == "answer" else VISCOUS_TIMES_FROM_GAS
    for hoop in ("paper", "consistent", "off"):
        scene = column_scene(n, hoop, numerics=numerics, start=start)
        sim = settle(scene, RADIUS, threads, times)
        out[hoop] = column_jump(sim, scene.slice_terms.axis_y, RADIUS)
        if hoop == "paper":
            moments = delta_moments(sim, scene.slice_terms.axis_y, RADIUS)
            moments["radius_end_over_R"] = column_radius(sim, scene.domain_hi[0]) / RADIUS
    exact = scene.phases[0].sigma / RADIUS
    return ValidationResult(
        name="jet_laplace", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=time.perf_counter() - t0,
        metric="|dp - sigma/R| / (sigma/R) of a liquid column with the paper's hoop term, after one viscous time",
        error=abs(out["paper"] - exact) / exact, reference=REFERENCE_JET, threads=sim.threads,
        extra={"start": start, "viscous_times": times, "laplace_pa": exact, "dp_paper_pa": out["paper"], "dp_consistent_pa": out["consistent"],
               "dp_without_hoop_pa": out["off"], "error_consistent": abs(out["consistent"] - exact) / exact,
               "dp_without_hoop_over_laplace": out["off"] / exact, "dp_paper_over_laplace": out["paper"] / exact,
               "dp_paper_over_laplace_of_end_radius": out["paper"] / exact * moments["radius_end_over_R"],
               **moments})


def droplet_jump(n: int, hoop: str, damping: float, threads=None, numerics=None) -> tuple[float, float]:
    """(dp, 2 sigma / R) of a droplet on the axis with the given hoop form and eps_y's h / dx."""
    base = droplet.droplet_scene("axis_droplet", n, numerics=numerics)
    liq = base.phases[0]
    # Start at the sphere's Laplace pressure: the liquid's target density from 2 sigma / R.
    rho = base.density.copy()
    rho[base.phase == 0] = tait_density(base.p_back + 2 * liq.sigma / RADIUS, liq.rho0, liq.c, liq.gamma,
                                        base.p_back)
    terms = SliceTerms(hoop=hoop, axis_y=0.5 * base.domain_hi[1], axis_damping_over_dx=damping)
    sim = settle(dataclasses.replace(base, density=rho, slice_terms=terms), RADIUS, threads)
    return droplet.pressure_jump(sim, RADIUS, sim._solver.support)[0], 2 * liq.sigma / RADIUS, sim


def run_droplet(n: int = 10, threads: int | None = None, numerics=None) -> ValidationResult:
    """The consistent form with eps_y's h = dx is the headline; the paper's form and damping beside it.

    n_y / y stays finite on the axis for a symmetric interface, so the consistent form needs only
    a thin damping band; the paper's sigma / |y| grows towards the axis, and a thinner band lets
    it grow further (measured at R = 10 dx: +18 % with h = 3 dx, +58 % with h = dx).
    """
    t0 = time.perf_counter()
    figures = {}
    for hoop, damping in (("consistent", 1.0), ("consistent", 3.0), ("paper", 3.0), ("paper", 1.0)):
        dp, exact, sim = droplet_jump(n, hoop, damping, threads, numerics)
        figures[f"{hoop}_h{damping:g}dx"] = (dp - exact) / exact
    return ValidationResult(
        name="axis_droplet", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=time.perf_counter() - t0,
        metric="|dp - 2 sigma/R| / (2 sigma/R) of a droplet on the axis, consistent hoop term n_y / y, "
               "eps_y with h = dx, after one viscous time",
        error=abs(figures["consistent_h1dx"]), reference=REFERENCE_DROP, threads=sim.threads,
        extra={"laplace_sphere_pa": exact, "signed_error_by_form": figures,
               "error_paper": abs(figures["paper_h3dx"])})
