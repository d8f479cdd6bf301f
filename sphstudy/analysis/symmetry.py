"""Symmetry of a top/bottom probe pair: varicose or sinusoidal.

The phase of the cross-spectrum of the top and bottom liquid signals at its
peak decides: a varicose (pulsating) jet wets both probes at once (phase near
0); a sinusoidal (flapping) jet wets one while leaving the other (phase near pi).

Criterion (defaults in brackets):

* ``|phase| <= max_phase_deviation_rad`` [pi/4]         -> ``"varicose"``
* ``pi - |phase| <= max_phase_deviation_rad``           -> ``"sinusoidal"``
* otherwise, or coherence at the peak below ``min_coherence`` [0.5]
  (the phase is then mostly noise)                       -> ``"undetermined"``
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import xarray as xr

from .pairing import POSITION_TOL_M, nearest_pair
from .spectra import cross_spectrum

#: Liquid-jet diameter of the paper's atomizer, metres.
LIQUID_DIAMETER_M = 2e-3
#: The paper looks at the jet about 2 liquid diameters downstream.
DOWNSTREAM_DIAMETERS = 2.0
MAX_PHASE_DEVIATION_RAD = math.pi / 4
MIN_COHERENCE = 0.5


@dataclass(frozen=True)
class PairSymmetry:
    """Verdict on a top/bottom pair and the numbers that decided it."""

    symmetry: str  #: "varicose", "sinusoidal" or "undetermined"
    phase_rad: float  #: cross-spectral phase top -> bottom at the peak, (-pi, pi]
    phase_uncertainty_rad: float  #: standard error of the phase (NaN: one segment)
    coherence: float  #: magnitude-squared coherence at the peak (NaN: one segment)
    f_peak_hz: float  #: peak frequency of the pair's cross-spectrum, Hz
    f_resolution_hz: float  #: its resolution (the peak's uncertainty), Hz
    probe_top: int
    probe_bottom: int
    probe_x_m: float  #: downstream position of the pair, metres
    max_phase_deviation_rad: float
    min_coherence: float


def pair_symmetry(
    dataset: xr.Dataset,
    pair: tuple[int, int] | None = None,
    *,
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
    downstream_diameters: float = DOWNSTREAM_DIAMETERS,
    max_phase_deviation_rad: float = MAX_PHASE_DEVIATION_RAD,
    min_coherence: float = MIN_COHERENCE,
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
    x_tol_m: float = POSITION_TOL_M,
) -> PairSymmetry:
    """Classify the symmetry of a (validated) probe Dataset's top/bottom pair.

    ``pair`` is (top, bottom) probe indices; by default the pair nearest
    ``downstream_diameters * liquid_diameter_m`` downstream.
    """
    if not 0 < max_phase_deviation_rad < math.pi / 2:
        raise ValueError("max_phase_deviation_rad must lie in (0, pi/2)")
    top, bottom = pair if pair is not None else nearest_pair(dataset, downstream_diameters * liquid_diameter_m, x_tol_m)
    liquid = dataset["liquid"]
    spectrum = cross_spectrum(
        liquid.isel(probe=top), liquid.isel(probe=bottom), nperseg=nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz
    )
    phase = spectrum.attrs["phase_rad"]
    coherence = spectrum.attrs["coherence_at_peak"]
    if coherence < min_coherence:  # NaN (single segment) compares False: phase alone decides
        verdict = "undetermined"
    elif abs(phase) <= max_phase_deviation_rad:
        verdict = "varicose"
    elif math.pi - abs(phase) <= max_phase_deviation_rad:
        verdict = "sinusoidal"
    else:
        verdict = "undetermined"
    return PairSymmetry(
        symmetry=verdict,
        phase_rad=phase,
        phase_uncertainty_rad=spectrum.attrs["phase_uncertainty_rad"],
        coherence=coherence,
        f_peak_hz=spectrum.attrs["f_peak_hz"],
        f_resolution_hz=spectrum.attrs["f_resolution_hz"],
        probe_top=int(top),
        probe_bottom=int(bottom),
        probe_x_m=float(dataset["probe_x"].values[top]),
        max_phase_deviation_rad=max_phase_deviation_rad,
        min_coherence=min_coherence,
    )
