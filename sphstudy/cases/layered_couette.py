"""`layered_couette`: liquid L1 under gas between walls, the top wall moving (Table 1 viscosity
ratio 1.2e4, density ratio 1030). The steady profile is piecewise linear, with the shear
stress continuous at the interface: mu_l u_i / h_l = mu_g (U - u_i) / h_g.
"""

from __future__ import annotations

import time

import numpy as np

from ..config import KIND_CODES, Numerics, Scene
from ..geometry import hex_channel, hex_lattice, particle_block, stack_blocks
from ..simulation import Simulation
from . import fluids
from .validation_result import ValidationResult

REFERENCE = "steady two-layer Couette flow: piecewise-linear profile with continuous shear stress"
H = 20e-6  # channel height [m]: small, so that the gas's viscous time is few steps of the gas CFL
U_WALL = 1.0  # top-wall speed [m/s]
STEADY_TIMES = 4.0  # run time in gas viscous times h_g^2 / nu_g (slowest layer)


def interface_velocity(h_l: float, h_g: float, mu_l: float, mu_g: float, u_wall: float = U_WALL) -> float:
    return u_wall * mu_g * h_l / (mu_l * h_g + mu_g * h_l)


def exact_profile(y: np.ndarray, h_l: float, mu_l: float, mu_g: float) -> np.ndarray:
    h_g = H - h_l
    ui = interface_velocity(h_l, h_g, mu_l, mu_g)
    return np.where(y < h_l, ui * y / h_l, ui + (U_WALL - ui) * (y - h_l) / h_g)


def build_scene(n: int = 20, numerics: Numerics | None = None, p_back: float = 0.0) -> Scene:
    """n hexagonal rows across the channel, the lower half liquid."""
    numerics = numerics or Numerics()
    g = hex_channel(H, n, numerics.support_over_dx)
    s, dx, layers, lx = g["s"], g["dx"], g["wall_rows"], g["length"]
    h_l = (n // 2) * s
    liq, gas = fluids.liquid_phase(), fluids.gas_phase()
    blocks = [
        particle_block(hex_lattice(0, lx, 0, h_l, s), KIND_CODES["fluid"], liq.rho0, phase=0),
        particle_block(hex_lattice(0, lx, h_l, H, s), KIND_CODES["fluid"], gas.rho0, phase=1),
        particle_block(hex_lattice(0, lx, -layers * s, 0, s), KIND_CODES["wall"], liq.rho0, phase=0),
        particle_block(hex_lattice(0, lx, H, H + layers * s, s), KIND_CODES["wall"], gas.rho0, phase=1,
                       wall_velocity=(U_WALL, 0.0)),
    ]
    parts = stack_blocks(blocks)
    margin = (layers + 1) * s
    # p_back = 0: a flat interface has no pressure jump to hold, and with rows sliding past each
    # other any background pressure acts as a drag (as in poiseuille), here against a gas shear
    # stress of only mu_g U / h_g = 1.7 Pa.
    return Scene(
        name="layered_couette", dx=dx, domain_lo=(0.0, -margin), domain_hi=(lx, H + margin),
        periodic=(True, False), phases=(liq, gas), positions=parts["positions"], velocities=parts["velocities"],
        phase=parts["phase"], kind=parts["kind"], density=parts["density"], wall_velocity=parts["wall_velocity"],
        p_back=p_back, numerics=numerics, lattice="hex")


# The paper's density-weighted inter-particle viscosity gives the first gas rows 12 mu_g and
# drags them with the liquid: 7.1 % error at N = 20 (Eq. 7 operator), against 2.0 % with the
# harmonic mean; with the harmonic mean and Morris's operator 0.46 %.
DEFAULT_NUMERICS = Numerics(viscosity="morris1997", viscosity_mean="harmonic")


def run(n: int = 20, threads: int | None = None, numerics: Numerics | None = None) -> ValidationResult:
    numerics = numerics or DEFAULT_NUMERICS
    scene = build_scene(n, numerics)
    liq, gas = scene.phases
    fluid = scene.kind == KIND_CODES["fluid"]
    h_l = float(scene.positions[fluid & (scene.phase == 0), 1].max() + 0.5 * H / n)
    t_end = STEADY_TIMES * (H - h_l) ** 2 * gas.rho0 / gas.mu
    t0 = time.perf_counter()
    sim = Simulation(scene, threads=threads)
    sim.advance_to(t_end)
    wall = time.perf_counter() - t0
    f = sim.fluid
    y, u = sim.positions[f, 1], sim.velocities[f, 0]
    exact = exact_profile(y, h_l, liq.mu, gas.mu)
    ui = interface_velocity(h_l, H - h_l, liq.mu, gas.mu)
    liquid = sim.phase[f] == 0
    return ValidationResult(
        name="layered_couette", n=n, particles=sim.n_particles, steps=sim.steps, wall_s=wall,
        metric=f"max |u - u_exact| / U_wall over fluid particles after {STEADY_TIMES:g} gas viscous times",
        error=float(np.max(np.abs(u - exact)) / U_WALL), reference=REFERENCE, threads=sim.threads,
        extra={"interface_velocity_m_s": ui,
               "liquid_error_over_interface_velocity": float(np.max(np.abs(u[liquid] - exact[liquid])) / ui),
               "max_v_over_U": float(np.max(np.abs(sim.velocities[f, 1])) / U_WALL),
               "viscosity_ratio": liq.mu / gas.mu, "density_ratio": liq.rho0 / gas.rho0, "t_end_s": t_end,
               "viscosity": numerics.viscosity, "viscosity_mean": numerics.viscosity_mean})
