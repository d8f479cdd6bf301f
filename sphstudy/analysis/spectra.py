"""Cross-spectra of probe signals: peak frequency, its resolution, phase, coherence.

Welch estimates (``scipy.signal.csd`` / ``scipy.signal.coherence``) with a Hann
window, 50 % overlap and the segment mean removed.  The peak is the frequency
bin of largest ``|CSD|`` (the paper's "frequency of largest intensity"); its
uncertainty is the frequency resolution ``fs / nperseg``.

Phase convention: ``phase = arg(conj(A) * B)`` where ``A`` and ``B`` are the
Fourier transforms of the first and second signal.  If ``b(t) = a(t - tau)``
(b lags a by tau seconds) then ``phase = -2 pi f tau``.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy import signal

from .schema import sampling_interval_s

#: Default Welch segment: a quarter of the record, which with 50 % overlap
#: averages 7 segments -- enough to give a meaningful coherence.
DEFAULT_SEGMENTS_PER_RECORD = 4


def segment_length(
    n_samples: int, fs_hz: float, nperseg: int | None = None, f_min_hz: float | None = None
) -> int:
    """Welch segment length in samples.

    Default: ``n_samples // 4``, lengthened if needed so that the resolution
    ``fs / nperseg`` is no coarser than ``f_min_hz`` (capped at the record).
    """
    if nperseg is None:
        nperseg = n_samples // DEFAULT_SEGMENTS_PER_RECORD
        if f_min_hz is not None:
            nperseg = max(nperseg, math.ceil(fs_hz / f_min_hz))
        nperseg = min(max(nperseg, 2), n_samples)
    nperseg = int(nperseg)
    if not 2 <= nperseg <= n_samples:
        raise ValueError(f"nperseg must lie in [2, {n_samples}] (the record length), got {nperseg}")
    return nperseg


def segment_for_share(n_samples: int, segments_per_record: int) -> int:
    """The segment that cuts a record of ``n_samples`` into ``segments_per_record`` pieces
    (at least 2 samples): the campaign's ``spectrum_segments``, for probes and frames alike."""
    return max(n_samples // segments_per_record, 2)


def welch_segment_count(n_samples: int, nperseg: int) -> int:
    """Number of 50 %-overlapping segments Welch averages."""
    step = nperseg - nperseg // 2
    return 1 + (n_samples - nperseg) // step


def phase_standard_error(coherence: float, n_segments: int, n_independent: float) -> float:
    """Standard error of a cross-spectral phase estimate, radians.

    Bendat & Piersol, *Random Data*, eq. 9.52:
    ``sqrt(1 - gamma^2) / (|gamma| sqrt(2 n_d))`` with ``gamma^2`` the
    coherence and ``n_d`` the number of independent averages.  ``n_d`` is taken
    as ``record / segment`` (the non-overlapping count), not the number of
    50 %-overlapped Welch segments: at high coherence the phase error is linear
    in the noise, and overlapping Hann segments share up to 1/3 of it, which
    leaves about that many independent averages (checked by Monte Carlo in the
    tests).  NaN when Welch averages a single segment, whose coherence is 1 by
    construction and says nothing.
    """
    if n_segments < 2 or not coherence > 0:
        return math.nan
    coherence = min(float(coherence), 1.0)
    return math.sqrt(1 - coherence) / (math.sqrt(coherence) * math.sqrt(2 * n_independent))


def cross_spectrum(
    a: xr.DataArray | np.ndarray,
    b: xr.DataArray | np.ndarray,
    fs_hz: float | None = None,
    *,
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
) -> xr.Dataset:
    """Cross-spectral density and coherence of two signals, and their peak.

    Parameters
    ----------
    a, b : xarray.DataArray with a ``time`` coordinate (seconds), or 1-D arrays
        The two signals, same length and sampling.
    fs_hz : float, optional
        Sampling rate, Hz; required for plain arrays, else taken from ``time``.
    nperseg : int, optional
        Welch segment length, samples (see :func:`segment_length`).
    f_min_hz, f_max_hz : float, optional
        Band searched for the peak, Hz (the zero-frequency bin is always excluded).

    Returns
    -------
    xarray.Dataset
        ``csd(frequency)`` (complex, signal units^2/Hz), ``coherence(frequency)``
        (magnitude-squared, 0..1), coordinate ``frequency`` (Hz), and attributes
        ``f_peak_hz``, ``f_resolution_hz``, ``phase_rad`` (at the peak, in
        (-pi, pi]), ``phase_uncertainty_rad``, ``coherence_at_peak``,
        ``nperseg``, ``n_segments`` (Welch, overlapped), ``n_independent``
        (record / segment), ``peak_over_next`` (:func:`peak_over_next`).
    """
    a_values, fs_a = _signal_values(a, fs_hz)
    b_values, fs_b = _signal_values(b, fs_hz)
    if a_values.size != b_values.size:
        raise ValueError(f"signals differ in length ({a_values.size} and {b_values.size} samples)")
    if not math.isclose(fs_a, fs_b, rel_tol=1e-6):
        raise ValueError(f"signals differ in sampling rate ({fs_a:g} and {fs_b:g} Hz)")
    nperseg = segment_length(a_values.size, fs_a, nperseg, f_min_hz)
    welch = dict(fs=fs_a, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend="constant")
    frequency, csd = signal.csd(a_values, b_values, **welch)
    # A constant signal has zero auto-spectrum: its coherence is 0/0 -> NaN, not a warning.
    with np.errstate(invalid="ignore", divide="ignore"):
        _, coherence = signal.coherence(a_values, b_values, **welch)
    n_segments = welch_segment_count(a_values.size, nperseg)
    spectrum = xr.Dataset(
        {
            "csd": ("frequency", csd, {"units": "signal units^2/Hz", "long_name": "cross-spectral density conj(A) B"}),
            "coherence": ("frequency", coherence, {"units": "1", "long_name": "magnitude-squared coherence"}),
        },
        coords={"frequency": ("frequency", frequency, {"units": "Hz"})},
        attrs={
            "nperseg": nperseg,
            "n_segments": n_segments,
            "n_independent": a_values.size / nperseg,
            "f_resolution_hz": fs_a / nperseg,
        },
    )
    peak = peak_index(frequency, np.abs(csd), f_min_hz, f_max_hz)
    spectrum.attrs.update(_values_at(spectrum, peak))
    spectrum.attrs["peak_over_next"] = peak_over_next(frequency, np.abs(csd), peak, f_min_hz, f_max_hz)
    return spectrum


def peak_over_next(frequency: np.ndarray, magnitude: np.ndarray, peak: int, f_min_hz=None, f_max_hz=None) -> float:
    """The peak's magnitude over the largest one in the band more than one bin away from it: how
    distinct the peak is (1.1 means another frequency is nearly as strong; a broadband spectrum
    gives values near 1). NaN when the band holds nothing beyond the peak's neighbours."""
    band = frequency > 0
    if f_min_hz is not None:
        band &= frequency >= f_min_hz
    if f_max_hz is not None:
        band &= frequency <= f_max_hz
    band &= np.abs(np.arange(frequency.size) - peak) >= 2
    if not band.any():
        return math.nan
    other = float(np.max(magnitude[band]))
    return float(magnitude[peak] / other) if other > 0 else math.inf


def peak_index(frequency: np.ndarray, magnitude: np.ndarray, f_min_hz=None, f_max_hz=None) -> int:
    """Index of the largest ``magnitude`` with ``0 < frequency`` inside the band."""
    band = frequency > 0
    if f_min_hz is not None:
        band &= frequency >= f_min_hz
    if f_max_hz is not None:
        band &= frequency <= f_max_hz
    if not band.any():
        raise ValueError(
            f"no frequency bin in the band [{f_min_hz}, {f_max_hz}] Hz "
            f"(bins: {frequency[1] if frequency.size > 1 else 0:g} to {frequency[-1]:g} Hz)"
        )
    masked = np.where(band, magnitude, -np.inf)
    if not np.any(masked[band] > 0):
        raise ValueError("signals do not fluctuate in the band: no spectral peak")
    return int(np.argmax(masked))


def spectrum_at(spectrum: xr.Dataset, f_hz: float) -> dict:
    """Peak-style values (frequency, phase, coherence, ...) at the bin nearest ``f_hz``."""
    index = int(np.argmin(np.abs(spectrum["frequency"].values - f_hz)))
    return _values_at(spectrum, index)


def _values_at(spectrum: xr.Dataset, index: int) -> dict:
    csd = complex(spectrum["csd"].values[index])
    n_segments = spectrum.attrs["n_segments"]
    coherence = float(spectrum["coherence"].values[index]) if n_segments >= 2 else math.nan
    return {
        "f_peak_hz": float(spectrum["frequency"].values[index]),
        "phase_rad": math.atan2(csd.imag, csd.real),
        "phase_uncertainty_rad": phase_standard_error(coherence, n_segments, spectrum.attrs["n_independent"]),
        "coherence_at_peak": coherence,
        "csd_magnitude_at_peak": abs(csd),
    }


def _signal_values(x: xr.DataArray | np.ndarray, fs_hz: float | None) -> tuple[np.ndarray, float]:
    """1-D float values and sampling rate (Hz) of a signal."""
    if isinstance(x, xr.DataArray):
        if x.ndim != 1:
            raise ValueError(f"expected a 1-D signal, got dimensions {x.dims}")
        if fs_hz is None:
            if "time" not in x.coords:
                raise ValueError("signal has no 'time' coordinate: pass fs_hz")
            fs_hz = 1.0 / sampling_interval_s(x["time"].values)
        values = x.values
    else:
        values = np.asarray(x)
        if values.ndim != 1:
            raise ValueError(f"expected a 1-D signal, got shape {values.shape}")
        if fs_hz is None:
            raise ValueError("fs_hz is required for plain arrays")
    if not fs_hz > 0:
        raise ValueError(f"sampling rate must be positive, got {fs_hz!r}")
    return np.asarray(values, dtype=float), float(fs_hz)
