"""Jet mode: pulsating, flapping, or both ("Puls./Flap.", as the paper's Table 3).

Criterion, from probe data only: at the top/bottom pair nearest
``downstream_diameters * liquid_diameter_m`` downstream (default 2 x 2 mm), split
the liquid signals into a symmetric part ``s = (top + bottom) / 2`` and an
antisymmetric part ``a = (top - bottom) / 2``.  An axial pulsation of the liquid
length wets and dries both probes together and shows up in ``s``; a radial
deflection (flapping) of the jet wets one probe while drying the other and shows
up in ``a``.  Their fluctuation energies (variances) give the shares

    symmetric_share = var(s) / (var(s) + var(a)),  antisymmetric_share = 1 - symmetric_share

A mode is *present* when its share is at least ``min_share`` (default 0.25);
both present -> ``"Puls./Flap."``.  Noise uncorrelated between the two probes
adds equally to both parts, pulling the shares towards 0.5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .pairing import POSITION_TOL_M, nearest_pair
from .symmetry import DOWNSTREAM_DIAMETERS, LIQUID_DIAMETER_M

MIN_SHARE = 0.25


@dataclass(frozen=True)
class JetMode:
    """Verdict on the jet mode and the numbers that decided it."""

    mode: str  #: "pulsating", "flapping" or "Puls./Flap."
    symmetric_share: float  #: fraction of fluctuation energy in (top + bottom) / 2
    antisymmetric_share: float  #: fraction in (top - bottom) / 2
    symmetric_energy: float  #: var((top + bottom) / 2), liquid presence^2
    antisymmetric_energy: float  #: var((top - bottom) / 2), liquid presence^2
    probe_top: int
    probe_bottom: int
    probe_x_m: float  #: downstream position of the pair, metres
    min_share: float


def jet_mode(
    dataset: xr.Dataset,
    pair: tuple[int, int] | None = None,
    *,
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
    downstream_diameters: float = DOWNSTREAM_DIAMETERS,
    min_share: float = MIN_SHARE,
    x_tol_m: float = POSITION_TOL_M,
) -> JetMode:
    """Pulsating / flapping verdict for a (validated) probe Dataset, see module docstring."""
    if not 0 < min_share <= 0.5:
        raise ValueError(f"min_share must lie in (0, 0.5], got {min_share!r}")
    top, bottom = pair if pair is not None else nearest_pair(dataset, downstream_diameters * liquid_diameter_m, x_tol_m)
    liquid = dataset["liquid"].values
    symmetric = 0.5 * (liquid[:, top] + liquid[:, bottom])
    antisymmetric = 0.5 * (liquid[:, top] - liquid[:, bottom])
    symmetric_energy = float(np.var(symmetric))
    antisymmetric_energy = float(np.var(antisymmetric))
    total = symmetric_energy + antisymmetric_energy
    if total == 0:
        raise ValueError(f"probes {top} and {bottom} do not fluctuate: no jet mode to classify")
    symmetric_share = symmetric_energy / total
    antisymmetric_share = antisymmetric_energy / total
    pulsating, flapping = symmetric_share >= min_share, antisymmetric_share >= min_share
    mode = "Puls./Flap." if pulsating and flapping else "pulsating" if pulsating else "flapping"
    return JetMode(
        mode=mode,
        symmetric_share=symmetric_share,
        antisymmetric_share=antisymmetric_share,
        symmetric_energy=symmetric_energy,
        antisymmetric_energy=antisymmetric_energy,
        probe_top=int(top),
        probe_bottom=int(bottom),
        probe_x_m=float(dataset["probe_x"].values[top]),
        min_share=min_share,
    )
