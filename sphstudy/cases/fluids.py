"""Fluid properties of the paper's Table 1, and the equation-of-state choices of its
"Governing Equations" section (liquid c = 50 m/s, gamma = 7; gas at its real c = 340 m/s,
gamma = 1), as phases ready for a scene."""

from __future__ import annotations

from ..config import Phase

# Table 1: density [kg/m^3], dynamic viscosity [Pa s], surface tension [N/m].
L1 = {"rho": 1233.0, "mu": 0.2, "sigma": 0.0646}
L2 = {"rho": 1236.0, "mu": 0.3, "sigma": 0.0643}
GAS = {"rho": 1.2, "mu": 1.73e-5}
C_LIQUID, GAMMA_LIQUID = 50.0, 7.0
C_GAS, GAMMA_GAS = 340.0, 1.0


def liquid_phase(fluid: dict = L1, name: str = "L1", c: float = C_LIQUID, gamma: float = GAMMA_LIQUID,
                 sigma: float | None = None) -> Phase:
    return Phase(name, rho0=fluid["rho"], c=c, mu=fluid["mu"], gamma=gamma,
                 sigma=fluid["sigma"] if sigma is None else sigma)


def gas_phase(c: float = C_GAS, gamma: float = GAMMA_GAS, rho: float = GAS["rho"], mu: float = GAS["mu"]) -> Phase:
    return Phase("gas", rho0=rho, c=c, mu=mu, gamma=gamma)
