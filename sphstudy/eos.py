"""Tait equation of state (paper Eq. 8) in NumPy, for building scenes in equilibrium."""

import numpy as np


def tait_pressure(rho, rho0: float, c: float, gamma: float, p_back: float = 0.0):
    """p = rho0 c^2 / gamma [(rho / rho0)^gamma - 1] + p_back  [Pa]."""
    return rho0 * c**2 / gamma * ((np.asarray(rho) / rho0) ** gamma - 1.0) + p_back


def tait_density(p, rho0: float, c: float, gamma: float, p_back: float = 0.0):
    """Inverse of :func:`tait_pressure`: the density [kg/m^3] at pressure p [Pa]."""
    base = 1.0 + gamma * (np.asarray(p) - p_back) / (rho0 * c**2)
    if np.any(base <= 0):
        raise ValueError("pressure below the cavitation limit of the Tait equation: raise p_back")
    return rho0 * base ** (1.0 / gamma)
