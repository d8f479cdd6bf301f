"""Wave speed u_c and wavelength lambda from probes along x.

Method.  For each pair of consecutive stations (see :mod:`.pairing`) the phase
lag of the downstream probe at the peak frequency ``f_p`` is read from their
cross-spectrum, ``dphi = -arg(conj(A) B)`` wrapped to [0, 2 pi): the time lag is
``dt = dphi / (2 pi f_p)`` and the pair's speed ``dx / dt``.  This assumes the
wave travels downstream and the stations are less than one wavelength apart.

The pairs are combined through the wavenumber ``k_i = dphi_i / dx_i`` (rad/m):
a weighted mean with weights ``1 / sigma_k_i^2`` (``sigma_k_i`` from the phase
standard error, Bendat & Piersol), its error inflated by the Birge ratio
``sqrt(chi^2 / (n - 1))`` when the pairs scatter more than their errors say
(e.g. an accelerating wave).  Then

    lambda = 2 pi / k,            sigma_lambda / lambda = sigma_k / k
    u_c = f_p lambda (= dx/dt),   sigma_u / u_c = sqrt((sigma_k / k)^2 + (df / f_p)^2)

For a narrow-band wave the measured phase belongs to the true frequency, not to
the bin ``f_p``, so the resolution ``df`` enters u_c but cancels in
``lambda = u_c / f_p = 2 pi dx / dphi``; propagating ``df`` into lambda as well
would count it twice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .pairing import line_stations
from .spectra import cross_spectrum, peak_index, spectrum_at


@dataclass(frozen=True)
class WaveSpeed:
    """Wave speed and wavelength with their standard uncertainties."""

    wave_speed_m_s: float
    wave_speed_uncertainty_m_s: float
    wavelength_m: float
    wavelength_uncertainty_m: float
    f_hz: float  #: frequency at which the phases were read, Hz
    f_resolution_hz: float  #: its resolution, Hz
    stations: tuple[int, ...]  #: probe indices, sorted by x
    station_x_m: tuple[float, ...]
    phase_lag_rad: tuple[float, ...]  #: per consecutive pair, in [0, 2 pi)
    phase_lag_uncertainty_rad: tuple[float, ...]  #: per pair (NaN: one segment)
    time_lag_s: tuple[float, ...]  #: per pair, dphi / (2 pi f)
    pair_wave_speed_m_s: tuple[float, ...]  #: per pair, dx / dt


def wave_speed(
    dataset: xr.Dataset,
    *,
    f_hz: float | None = None,
    stations: list[int] | None = None,
    y_line_m: float | None = None,
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
) -> WaveSpeed:
    """Wave speed (m/s) and wavelength (m) along x for a (validated) probe Dataset.

    ``f_hz`` is the frequency to read the phases at (nearest bin); by default the
    peak of the summed ``|CSD|`` of the consecutive pairs.  ``stations`` (probe
    indices) overrides the line chosen by :func:`.pairing.line_stations`.
    """
    stations = list(stations) if stations is not None else line_stations(dataset, y_line_m)
    if len(stations) < 2:
        raise ValueError("need at least two probes on a line along x to measure a wave speed")
    x = dataset["probe_x"].values[stations].astype(float)
    dx = np.diff(x)
    if np.any(dx <= 0):
        raise ValueError("stations must be sorted by strictly increasing probe_x")
    liquid = dataset["liquid"]
    spectra = [
        cross_spectrum(
            liquid.isel(probe=up), liquid.isel(probe=down), nperseg=nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz
        )
        for up, down in zip(stations[:-1], stations[1:])
    ]
    frequency = spectra[0]["frequency"].values
    if f_hz is None:
        summed = sum(np.abs(s["csd"].values) for s in spectra)
        f_hz = float(frequency[peak_index(frequency, summed, f_min_hz, f_max_hz)])
    at_f = [spectrum_at(s, f_hz) for s in spectra]
    f_bin = at_f[0]["f_peak_hz"]
    if f_bin <= 0:
        raise ValueError(f"cannot read phases at {f_hz:g} Hz (nearest bin is the zero frequency)")
    phase_lag = np.array([(-v["phase_rad"]) % (2 * math.pi) for v in at_f])
    phase_error = np.array([v["phase_uncertainty_rad"] for v in at_f])
    wavenumber, wavenumber_error = _combined_wavenumber(phase_lag / dx, phase_error / dx)
    if not wavenumber > 0:
        raise ValueError("no phase lag between the stations: no travelling wave at this frequency")
    resolution = spectra[0].attrs["f_resolution_hz"]
    wavelength = 2 * math.pi / wavenumber
    relative_k_error = wavenumber_error / wavenumber
    speed = f_bin * wavelength
    time_lag = phase_lag / (2 * math.pi * f_bin)
    return WaveSpeed(
        wave_speed_m_s=speed,
        wave_speed_uncertainty_m_s=speed * math.hypot(relative_k_error, resolution / f_bin),
        wavelength_m=wavelength,
        wavelength_uncertainty_m=wavelength * relative_k_error,
        f_hz=f_bin,
        f_resolution_hz=resolution,
        stations=tuple(int(i) for i in stations),
        station_x_m=tuple(float(v) for v in x),
        phase_lag_rad=tuple(float(v) for v in phase_lag),
        phase_lag_uncertainty_rad=tuple(float(v) for v in phase_error),
        time_lag_s=tuple(float(v) for v in time_lag),
        pair_wave_speed_m_s=tuple(
            float(v) for v in np.divide(dx, time_lag, out=np.full_like(dx, math.inf), where=time_lag > 0)
        ),
    )


def _combined_wavenumber(k: np.ndarray, k_error: np.ndarray) -> tuple[float, float]:
    """Weighted mean of per-pair wavenumbers (rad/m) and its standard error."""
    n = k.size
    if np.all(np.isfinite(k_error)) and np.all(k_error > 0):
        weights = 1 / k_error**2
        mean = float(np.sum(weights * k) / np.sum(weights))
        error = float(1 / math.sqrt(np.sum(weights)))
        if n > 1:
            birge = math.sqrt(float(np.sum(weights * (k - mean) ** 2)) / (n - 1))
            error *= max(1.0, birge)
        return mean, error
    # No usable phase errors (single Welch segment, or noise-free data):
    # fall back to the scatter of the pairs, unknown (NaN) with a single pair.
    mean = float(np.mean(k))
    error = float(np.std(k, ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    return mean, error
