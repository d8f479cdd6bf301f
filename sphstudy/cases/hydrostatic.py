"""`hydrostatic`: a water column at rest under gravity in a closed tank of no-slip walls.

The tank is filled completely (sphstudy's summation density is meant for two-phase flows with
no free surface). The column starts at the compressible hydrostatic state of the Tait
equation, dp/dy = -rho(p) g with p = p_top at the lid, through per-particle masses; the test
is whether the walls (Adami 2012, with the g . r term in the wall pressure) hold that state:
the pressure profile must stay hydrostatic and no particle may cross a wall.
"""

from __future__ import annotations

import time

import numpy as np

from ..config import KIND_CODES, Numerics, Phase, Scene
from ..eos import tait_density
from ..geometry import hex_lattice, hex_spacing, particle_block, stack_blocks
from ..simulation import Simulation
from .validation_result import ValidationResult

REFERENCE = "hydrostatic balance dp/dy = -rho(p) g with the Tait equation (Eq. 8), integrated numerically"
H = 1.0  # column height [m]
W = 1.0  # tank width [m]
G = 9.81  # [m/s^2]
RHO0 = 1000.0
C = 10.0 * np.sqrt(2.0 * G * H)  # 10x the free-fall speed over H
GAMMA = 7.0
NU = 1.0e-2  # [m^2/s]: damps the acoustic start-up within the run
P_TOP = 0.05 * RHO0 * G * H  # lid pressure, which is also p_back [Pa]
T_END = 2.0  # [s], about 6 sqrt(H / g)


def exact_pressure(y: np.ndarray, samples: int = 4001) -> np.ndarray:
    """p(y) [Pa] of the compressible column, integrated from the lid down (trapezoid, fixed point)."""
    ys = np.linspace(H, 0.0, samples)
    p = P_TOP + RHO0 * G * (H - ys)
    for _ in range(6):  # the density correction is O(gH/c^2) = 0.5 %: a few sweeps converge
        rho = tait_density(p, RHO0, C, GAMMA, P_TOP)
        dp = 0.5 * (rho[1:] + rho[:-1]) * G * (ys[:-1] - ys[1:])
        p = P_TOP + np.concatenate([[0.0], np.cumsum(dp)])
    return np.interp(y, ys[::-1], p[::-1])


def tank_width(n: int) -> float:
    """Inner width [m]: W rounded to whole lattice spacings."""
    a = hex_spacing(H / n)
    return int(round(W / a)) * a


def build_scene(n: int = 20, numerics: Numerics | None = None) -> Scene:
    numerics = numerics or Numerics()
    s = H / n
    a = hex_spacing(s)
    dx = float(np.sqrt(a * s))
    layers = int(np.ceil(numerics.support_over_dx * dx / s))
    width = tank_width(n)
    side_cols = int(np.ceil(numerics.support_over_dx * dx / a))
    fluid_xy = hex_lattice(0.0, width, 0.0, H, s)
    rho = tait_density(exact_pressure(fluid_xy[:, 1]), RHO0, C, GAMMA, P_TOP)
    blocks = [particle_block(fluid_xy, KIND_CODES["fluid"], rho)]
    wall = KIND_CODES["wall"]
    x0, x1 = -side_cols * a, width + side_cols * a
    blocks.append(particle_block(hex_lattice(x0, x1, -layers * s, 0.0, s), wall, RHO0))
    blocks.append(particle_block(hex_lattice(x0, x1, H, H + layers * s, s), wall, RHO0))
    blocks.append(particle_block(hex_lattice(x0, 0.0, 0.0, H, s), wall, RHO0))
    blocks.append(particle_block(hex_lattice(width, x1, 0.0, H, s), wall, RHO0))
    parts = stack_blocks(blocks)
    m = 2 * dx
    return Scene(
        name="hydrostatic", dx=dx, domain_lo=(x0 - m, -layers * s - m), domain_hi=(x1 + m, H + layers * s + m),
        phases=(Phase("water", rho0=RHO0, c=C, mu=RHO0 * NU, gamma=GAMMA),),
        positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"], kind=parts["kind"],
        density=parts["density"], p_back=P_TOP, body_force=(0.0, -G), numerics=numerics, lattice="hex")


def run(n: int = 20, threads: int | None = None, numerics: Numerics | None = None) -> ValidationResult:
    scene = build_scene(n, numerics)
    width = tank_width(n)
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)
    sim.advance_to(T_END)
    wall_s = time.perf_counter() - t0
    f = sim.fluid
    y = sim.positions[f, 1]
    x = sim.positions[f, 0]
    p = sim.pressure[f]
    p_ref = exact_pressure(y)
    scale = RHO0 * G * H
    l2 = float(np.sqrt(np.mean((p - p_ref) ** 2)) / scale)
    crossed = int(np.sum((y < 0) | (y > H) | (x < 0) | (x > width)))
    return ValidationResult(
        name="hydrostatic", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall_s,
        metric=f"RMS |p - p_hydrostatic| / (rho0 g H) over fluid particles at t = {T_END} s",
        error=l2, reference=REFERENCE, threads=sim.threads,
        extra={"max_pressure_error": float(np.max(np.abs(p - p_ref)) / scale), "particles_outside_tank": crossed,
               "max_speed_m_s": sim.max_speed(), "max_speed_over_sqrt_gH": float(sim.max_speed() / np.sqrt(G * H))})
