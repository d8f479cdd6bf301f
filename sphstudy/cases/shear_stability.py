"""Linear, inviscid temporal stability of the hyperbolic-tangent shear layer U = U0 tanh(y / delta).

The reference of the `mixing_layer` case, computed rather than quoted, so that the Mach number
of a weakly-compressible gas is accounted for exactly. For a parallel flow of uniform density
and temperature (an isothermal gas, p = p_back + c^2 (rho - rho0), as the gas phase with
gamma = 1), a normal mode p' = P(y) exp(i alpha (x - C t)) obeys the compressible Rayleigh
equation (Lees & Lin 1946; e.g. Blumen, Drazin & Billings 1975, J. Fluid Mech. 71:305)

    P'' - 2 U' / (U - C) P' - alpha^2 (1 - M^2 (U - C)^2) P = 0,

in units of delta and U0, with M = U0 / c. For M -> 0 it is the incompressible Rayleigh equation,
whose most unstable tanh mode (alpha = 0.4446) grows at omega_i = alpha Im C = 0.1897 U0 / delta
(Michalke 1964, J. Fluid Mech. 19:543); the compressibility lowers the rate.

The eigenvalue is found by shooting: P decays as exp(+lambda_- y) below the layer and as
exp(-lambda_+ y) above it, lambda_+-^2 = alpha^2 (1 - M^2 (+-1 - C)^2); both are integrated to
y = 0, where P'/P must agree, and C is corrected by the secant method.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
from scipy.integrate import solve_ivp

#: Michalke 1964, Table 1: the most unstable wavenumber of the tanh layer and its growth rate.
MICHALKE_ALPHA = 0.4446
MICHALKE_GROWTH = 0.1897


def _decay_rate(alpha: float, mach: float, u_far: float, c: complex) -> complex:
    lam = alpha * cmath.sqrt(1.0 - mach**2 * (u_far - c) ** 2)
    return lam if lam.real > 0 else -lam


def _log_derivative_at_centre(alpha: float, mach: float, c: complex, y_far: float, side: int) -> complex:
    """P'/P at y = 0, integrating the Rayleigh equation in from y = side * y_far."""
    lam = _decay_rate(alpha, mach, float(side), c)

    def rhs(y, z):
        u = math.tanh(y)
        du = 1.0 - u * u
        p, dp = z
        return [dp, 2.0 * du / (u - c) * dp + alpha**2 * (1.0 - mach**2 * (u - c) ** 2) * p]

    y0 = side * y_far
    # P = exp(-side lambda y), normalised at the start.
    sol = solve_ivp(rhs, (y0, 0.0), [1.0 + 0j, -side * lam], rtol=1e-10, atol=1e-12, method="DOP853")
    p, dp = sol.y[:, -1]
    return dp / p


def mismatch(alpha: float, mach: float, c: complex, y_far: float = 12.0) -> complex:
    return (_log_derivative_at_centre(alpha, mach, c, y_far, -1)
            - _log_derivative_at_centre(alpha, mach, c, y_far, +1))


def tanh_layer_growth_rate(alpha: float = MICHALKE_ALPHA, mach: float = 0.0, guess: complex | None = None,
                           tol: float = 1e-11, max_iter: int = 60) -> complex:
    """The unstable eigenvalue C (in units of U0) of the tanh layer at wavenumber alpha delta and
    Mach number U0 / c; the temporal growth rate is alpha Im C in units of U0 / delta."""
    if not 0 < alpha < 1:
        raise ValueError(f"alpha = {alpha!r} is out of range: the tanh layer is unstable for 0 < alpha < 1")
    if not 0 <= mach < 1:
        raise ValueError(f"mach = {mach!r} is out of range: allowed [0, 1) (subsonic)")
    c0 = guess if guess is not None else 1j * MICHALKE_GROWTH / MICHALKE_ALPHA
    c1 = c0 * (1 + 1e-3)
    f0, f1 = mismatch(alpha, mach, c0), mismatch(alpha, mach, c1)
    for _ in range(max_iter):
        c2 = c1 - f1 * (c1 - c0) / (f1 - f0)
        if abs(c2 - c1) < tol:
            return c2
        c0, f0, c1, f1 = c1, f1, c2, mismatch(alpha, mach, c2)
    raise RuntimeError(f"the tanh layer's eigenvalue did not converge (alpha = {alpha}, M = {mach})")


def growth_rate(alpha: float = MICHALKE_ALPHA, mach: float = 0.0) -> float:
    """omega_i delta / U0 of the tanh layer's mode alpha delta at Mach number U0 / c."""
    return float(alpha * tanh_layer_growth_rate(alpha, mach).imag)



def eigenmode(alpha: float, mach: float, y: np.ndarray, y_far: float = 12.0):
    """The unstable mode's (u, v, p)(y) in units of U0 and rho0 U0^2 (y in delta), complex,
    scaled to max |v| = 1 over the given y: the perturbation is Re[(u, v, p) exp(i alpha x)].
    From the linearised Euler equations, i alpha (U - C) v = -P' and
    i alpha (U - C) u + U' v = -i alpha P; beyond |y| = y_far, the asymptotic exponentials."""
    c = tanh_layer_growth_rate(alpha, mach)
    y = np.asarray(y, dtype=float)
    p = np.empty(y.shape, dtype=complex)
    dp = np.empty(y.shape, dtype=complex)

    def rhs(yy, z):
        u = math.tanh(yy)
        return [z[1], 2 * (1 - u * u) / (u - c) * z[1] + alpha**2 * (1 - mach**2 * (u - c) ** 2) * z[0]]

    for side in (-1, 1):
        lam = _decay_rate(alpha, mach, float(side), c)
        y0 = side * y_far
        sol = solve_ivp(rhs, (y0, 0.0), [1.0 + 0j, -side * lam], rtol=1e-10, atol=1e-12, dense_output=True,
                        method="DOP853")
        p_centre = sol.y[0, -1]
        sel = (y < 0) if side < 0 else (y >= 0)
        inner = sel & (np.abs(y) <= y_far)
        outer = sel & (np.abs(y) > y_far)
        z = sol.sol(y[inner])
        p[inner], dp[inner] = z[0] / p_centre, z[1] / p_centre
        decay = np.exp(-side * lam * (y[outer] - y0)) / p_centre
        p[outer], dp[outer] = decay, -side * lam * decay
    u_base = np.tanh(y)
    v = 1j * dp / (alpha * (u_base - c))
    u = (-1j * alpha * p - (1 - u_base**2) * v) / (1j * alpha * (u_base - c))
    scale = 1.0 / np.max(np.abs(v))
    return u * scale, v * scale, p * scale
