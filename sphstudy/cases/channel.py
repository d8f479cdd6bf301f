"""Planar channel flows between walls at y = 0 and y = L, periodic in x: Poiseuille and Couette.

Exact transient solutions are the Fourier series of Morris, Fox & Zhu 1997 (J. Comput. Phys.
136:214, Eqs. 21-22), for a fluid starting at rest.
"""

from __future__ import annotations

import numpy as np

from ..config import KIND_CODES, Numerics, Phase, Scene
from ..geometry import hex_channel, hex_lattice, particle_block, stack_blocks

# Morris 1997 set-up: L = 1 mm, nu = 1e-6 m^2/s, rho = 1000 kg/m^3.
L = 1.0e-3  # channel width [m]
RHO = 1000.0  # [kg/m^3]
NU = 1.0e-6  # [m^2/s]
F_BODY = 2.0e-4  # Poiseuille driving acceleration [m/s^2], so u_max = F L^2 / (8 nu) = 2.5e-5 m/s
U_WALL = 2.5e-5  # Couette top-wall speed [m/s]
N_SERIES = 200


def poiseuille_exact(y: np.ndarray, t: float) -> np.ndarray:
    """u(y, t) [m/s] of body-force-driven flow started from rest (Morris 1997 Eq. 21)."""
    y = np.asarray(y, dtype=float)
    u = F_BODY * y * (L - y) / (2 * NU)
    for n in range(N_SERIES):
        k = 2 * n + 1
        u -= (4 * F_BODY * L**2 / (NU * np.pi**3 * k**3) * np.sin(k * np.pi * y / L)
              * np.exp(-(k**2) * np.pi**2 * NU * t / L**2))
    return u


def couette_exact(y: np.ndarray, t: float) -> np.ndarray:
    """u(y, t) [m/s] with the top wall moving at U_WALL from t = 0 (Morris 1997 Eq. 22)."""
    y = np.asarray(y, dtype=float)
    u = U_WALL * y / L
    for n in range(1, N_SERIES + 1):
        u += (2 * U_WALL / (n * np.pi) * (-1) ** n * np.sin(n * np.pi * y / L)
              * np.exp(-NU * n**2 * np.pi**2 * t / L**2))
    return u


def channel_scene(name: str, n: int, body_force: float, top_wall_speed: float,
                  numerics: Numerics | None = None, p_back: float = 0.0) -> Scene:
    """n particle rows of a hexagonal lattice across the channel; walls continue the lattice.

    dx is the equivalent spacing sqrt(area per particle), so the kernel support is
    support_over_dx * dx as in any scene; the wall rows reach one support beyond the wall.
    p_back [Pa] defaults to 0: a channel has no free surface to hold together, and any
    background pressure turns the zeroth-order residue sum_b V_b grad W_ab of rows sliding
    past each other into a drag (Wang & Hu 2025); `--p-back` sweeps it.
    """
    numerics = numerics or Numerics()
    g = hex_channel(L, n, numerics.support_over_dx)
    s, dx, layers, lx = g["s"], g["dx"], g["wall_rows"], g["length"]
    # c chosen so that the acoustic and viscous time-step limits are alike (the flow is
    # viscous-dominated; Mach = u_max / c ~ 1e-3 keeps density variations negligible).
    u_ref = max(F_BODY * L**2 / (8 * NU), top_wall_speed, 1e-12)
    c = max(numerics.cfl_acoustic * NU / (numerics.cfl_viscous * dx), 10 * u_ref)
    fluid = particle_block(hex_lattice(0, lx, 0, L, s), KIND_CODES["fluid"], RHO)
    bottom = particle_block(hex_lattice(0, lx, -layers * s, 0, s), KIND_CODES["wall"], RHO)
    top = particle_block(hex_lattice(0, lx, L, L + layers * s, s), KIND_CODES["wall"], RHO,
                         wall_velocity=(top_wall_speed, 0.0))
    parts = stack_blocks([fluid, bottom, top])
    margin = (layers + 1) * s
    return Scene(
        name=name, dx=dx, domain_lo=(0.0, -margin), domain_hi=(lx, L + margin), periodic=(True, False),
        phases=(Phase("water", rho0=RHO, c=c, mu=RHO * NU, gamma=7.0),),
        positions=parts["positions"], velocities=parts["velocities"], phase=parts["phase"],
        kind=parts["kind"], density=parts["density"], wall_velocity=parts["wall_velocity"],
        p_back=p_back, body_force=(body_force, 0.0), numerics=numerics, lattice="hex")
