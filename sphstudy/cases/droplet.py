"""Liquid droplets in gas in a periodic box (Table 1 fluids): the scene behind `laplace`,
`square_droplet` and `oscillating_droplet`, and how to measure one."""

from __future__ import annotations

import numpy as np

from ..config import KIND_CODES, Numerics, Scene
from ..eos import tait_density
from ..geometry import lattice, particle_block, stack_blocks
from . import fluids

# Droplet radius [m]. Small, because the liquid's viscous time R^2 / nu sets how long the
# droplet takes to settle while the gas's real speed of sound sets the step: the steps per
# viscous time grow with R (about 170 R / dx^2 ... here 3400 at R = 20 um, dx = 1 um).
RADIUS = 20e-6


def droplet_scene(name: str, n: int, shape: str = "circle", box_over_radius: float = 4.0,
                  numerics: Numerics | None = None, p_back_over_laplace: float = 1.0,
                  radius: float = RADIUS, velocity=None, liquid=fluids.L1, at_laplace: bool | None = None) -> Scene:
    """n particles across the radius; `shape` is 'circle' or 'square' (of the same area).

    The liquid starts at the Laplace pressure sigma / R above the gas (through its masses) for a
    circle; a square starts at the gas pressure (``at_laplace`` given: True or False for either). `velocity`, if given, maps positions (m, 2)
    relative to the centre to velocities.
    """
    numerics = numerics or Numerics()
    dx = radius / n
    box = round(box_over_radius * n) * dx
    xy = lattice(0.0, box, 0.0, box, dx)
    centre = np.array([0.5 * box, 0.5 * box])
    rel = xy - centre
    if shape == "circle":
        inside = np.hypot(rel[:, 0], rel[:, 1]) < radius
    elif shape == "square":
        half = 0.5 * np.sqrt(np.pi) * radius
        inside = np.all(np.abs(rel) < half, axis=1)
    else:
        raise ValueError(f"shape = {shape!r} is unknown: allowed circle, square")
    liq = fluids.liquid_phase(liquid)
    gas = fluids.gas_phase()
    laplace = liq.sigma / radius
    p_back = p_back_over_laplace * laplace
    at_laplace = shape == "circle" if at_laplace is None else bool(at_laplace)
    p_liquid = p_back + (laplace if at_laplace else 0.0)
    rho_l = tait_density(p_liquid, liq.rho0, liq.c, liq.gamma, p_back)
    vel = np.zeros_like(xy) if velocity is None else velocity(rel)
    blocks = [
        particle_block(xy[inside], KIND_CODES["fluid"], rho_l, phase=0),
        particle_block(xy[~inside], KIND_CODES["fluid"], gas.rho0, phase=1),
    ]
    parts = stack_blocks(blocks)
    parts["velocities"] = np.concatenate([vel[inside], vel[~inside]])
    return Scene(
        name=name, dx=dx, domain_lo=(0.0, 0.0), domain_hi=(box, box), periodic=(True, True),
        phases=(liq, gas), positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"],
        kind=parts["kind"], density=parts["density"], p_back=p_back, numerics=numerics)


def centre_of(sim, phase: int = 0) -> np.ndarray:
    """Centre of mass of a phase [m] (the box is large enough that the droplet never wraps)."""
    m = sim.phase == phase
    w = sim.mass[m]
    return (sim.positions[m] * w[:, None]).sum(axis=0) / w.sum()


def pressure_jump(sim, radius: float, support: float) -> tuple[float, float, float]:
    """(p_inside - p_outside, p_inside, p_outside) [Pa], averaged away from the interface.

    Inside: liquid within R - support of the centre; outside: gas beyond R + support.
    """
    c = centre_of(sim)
    r = np.hypot(*(sim.positions - c).T)
    liquid = sim.phase == 0
    p = sim.pressure
    inner = liquid & (r < radius - support)
    outer = ~liquid & (r > radius + support)
    pin, pout = float(p[inner].mean()), float(p[outer].mean())
    return pin - pout, pin, pout


def circularity(sim) -> float:
    """sqrt(area) over (perimeter / 2 sqrt(pi)) of the liquid, from the second moments: the
    ratio of the smaller to the larger principal radius of gyration (1 for a circle)."""
    m = sim.phase == 0
    rel = sim.positions[m] - centre_of(sim)
    cov = np.cov(rel.T)
    ev = np.linalg.eigvalsh(cov)
    return float(np.sqrt(ev[0] / ev[1]))
