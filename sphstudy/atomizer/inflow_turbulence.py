"""Synthetic fluctuations of the gas inflow: a sum of random travelling Fourier modes.

u' / U_c = I sqrt(2 / M) sum_m sin(2 pi f_m t + k_m n + phi_m), and likewise across the duct,
so each component has RMS I. The modes are fixed by the duct's group (seeded), so the signal is
a pure function of time and position: a resumed run sees exactly the same inflow. Frequencies
span 0.02-0.2 U / H (the large eddies of the slot), wavenumbers 1-4 pi / H across it.
"""

from __future__ import annotations

import numpy as np

MODES = 8
F_RANGE = (0.02, 0.2)  # x U / H
K_RANGE = (1.0, 4.0)  # x pi / H


class InflowTurbulence:
    def __init__(self, group: int, intensity: float, width: float, velocity: float):
        rng = np.random.default_rng(1000 + int(group))
        self.intensity = float(intensity)
        self.f = rng.uniform(*F_RANGE, MODES) * velocity / width
        self.k = rng.uniform(*K_RANGE, MODES) * np.pi / width
        self.phase = rng.uniform(0.0, 2.0 * np.pi, (2, MODES))
        self.amplitude = np.sqrt(2.0 / MODES)

    @property
    def f_max(self) -> float:
        return float(self.f.max())

    def factors(self, t: float, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(along, across) fluctuation / centre velocity at time t [s] and local n [m]."""
        arg = 2.0 * np.pi * self.f[None, :] * t + self.k[None, :] * np.asarray(n)[:, None]
        along = self.amplitude * np.sin(arg + self.phase[0]).sum(axis=1)
        across = self.amplitude * np.sin(arg + self.phase[1]).sum(axis=1)
        return self.intensity * along, self.intensity * across
