"""Snapshot POD of camera image stacks.

The stack ``image(frame, row, col)`` is reshaped to a (frames x pixels) matrix
``X'`` with its temporal mean removed, ``X' = U S V^T``.  Sirovich's method of
snapshots gets ``U`` and ``S^2`` from ``numpy.linalg.svd`` of the small
(frames x frames) correlation matrix ``X' X'^T``, then the kept spatial modes as
``V^T = U^T X' / S``: far cheaper in time and memory than the SVD of ``X'``
itself when pixels outnumber frames (always, for camera images), and exact
for the energetic modes that matter (round-off ~ eps * S_max^2 / S_k^2).
Rows of ``V^T`` are the spatial modes (unit norm), ``U S`` the temporal
coefficients, ``S^2 / n_frames`` the modal energies (image units^2 per frame).
Mode signs are fixed so that each mode's largest-magnitude pixel is positive
(SVD signs are arbitrary).

* Frequency of a mode: peak of the Welch spectrum of its coefficient (same
  rules as :mod:`.spectra`); uncertainty = resolution ``frame_rate / nperseg``.
* Wavelength: dominant wavenumber ``kappa`` (cycles/m) along x (``col``) of the
  leading mode, the peak of the row-averaged ``|FFT|^2`` of the Hann-windowed
  mode.  An image holds only a few wavelengths, so the FFT is zero-padded
  ``WAVENUMBER_OVERSAMPLING`` times to place the peak between the coarse bins
  (within ~1 % for a single wave, against up to half a bin without).
  ``lambda = 1 / kappa``; its stated uncertainty is the resolution
  ``dkappa = 1 / L`` (``L = n_col * pixel_size_x_m``, the image width) mapped to
  lambda: ``lambda^2 / L`` = lambda / (number of wavelengths in the image).
  Waves closer than that in wavenumber are not told apart.

Cost: O(frames^2 x pixels) for the correlation matrix, memory O(frames^2).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy import signal

from .schema import ProbeSchemaError, sampling_interval_s
from .spectra import peak_index, segment_length

DEFAULT_N_MODES = 10
#: Zero-padding factor of the spatial FFT (peak located to 1/16 of a bin).
WAVENUMBER_OVERSAMPLING = 16


def snapshot_pod(
    images: xr.Dataset | xr.DataArray,
    *,
    n_modes: int = DEFAULT_N_MODES,
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
) -> xr.Dataset:
    """Snapshot POD of ``image(frame, row, col)`` (a validated Dataset, or the DataArray).

    The DataArray needs coordinate ``frame_time`` (s) and attributes
    ``pixel_size_x_m`` / ``pixel_size_y_m`` (m).  ``n_modes`` modes are kept
    (at most the numerical rank; energy fractions always refer to the total
    fluctuation energy).

    Returns
    -------
    xarray.Dataset
        ``spatial_mode(pod_mode, row, col)`` (unit norm), ``temporal_coefficient(frame, pod_mode)``,
        ``energy(pod_mode)``, ``energy_fraction(pod_mode)``, ``peak_frequency(pod_mode)`` (Hz),
        ``mean_image(row, col)``; attributes ``f_resolution_hz``, ``wavelength_m``,
        ``wavelength_uncertainty_m``, ``pixel_size_x_m``, ``pixel_size_y_m``.
    """
    image = images["image"] if isinstance(images, xr.Dataset) else images
    if "frame_time" not in image.coords:
        raise ProbeSchemaError("frame_time", "missing coordinate frame_time(frame) in seconds")
    for attr in ("pixel_size_x_m", "pixel_size_y_m"):
        if attr not in image.attrs:
            raise ProbeSchemaError(f"image.{attr}", "missing pixel size attribute (metres)")
    image = image.transpose("frame", "row", "col")
    n_frames, n_rows, n_cols = image.shape
    if n_frames < 2:
        raise ValueError("POD needs at least two frames")
    frame_rate_hz = 1.0 / sampling_interval_s(image["frame_time"].values)
    pixel_x_m = float(image.attrs["pixel_size_x_m"])

    snapshots = image.values.reshape(n_frames, n_rows * n_cols).astype(float)
    mean_image = snapshots.mean(axis=0)
    fluctuation = snapshots - mean_image
    left, singular_squared, _ = np.linalg.svd(fluctuation @ fluctuation.T, hermitian=True)
    singular_squared = np.clip(singular_squared, 0, None)  # round-off can dip below 0
    total = float(np.sum(singular_squared))
    if total == 0:
        raise ValueError("image stack does not change in time: no POD modes")
    # Modes beyond the numerical rank (S^2 at round-off level) carry no information.
    rank = int(np.sum(singular_squared > singular_squared[0] * n_frames * np.finfo(float).eps))
    n_modes = max(1, min(int(n_modes), rank))
    singular = np.sqrt(singular_squared[:n_modes])
    right = (left[:, :n_modes].T @ fluctuation) / singular[:, None]
    signs = np.sign(right[np.arange(n_modes), np.argmax(np.abs(right), axis=1)])
    modes = right * signs[:, None]
    coefficients = left[:, :n_modes] * (singular * signs)

    nperseg = segment_length(n_frames, frame_rate_hz, nperseg, f_min_hz)
    peak_frequency = []
    for k in range(n_modes):
        frequency, power = signal.welch(
            coefficients[:, k], fs=frame_rate_hz, window="hann", nperseg=nperseg, noverlap=nperseg // 2
        )
        try:
            peak_frequency.append(frequency[peak_index(frequency, power, f_min_hz, f_max_hz)])
        except ValueError:  # a mode with no energy in the band (round-off modes)
            peak_frequency.append(np.nan)

    wavelength_m, wavelength_error_m = dominant_wavelength(modes[0].reshape(n_rows, n_cols), pixel_x_m)
    mode_index = np.arange(n_modes)
    return xr.Dataset(
        {
            "spatial_mode": (("pod_mode", "row", "col"), modes.reshape(n_modes, n_rows, n_cols), {"units": "1"}),
            "temporal_coefficient": (("frame", "pod_mode"), coefficients, {"units": "image units"}),
            "energy": ("pod_mode", singular**2 / n_frames, {"units": "image units^2"}),
            "energy_fraction": ("pod_mode", singular**2 / total, {"units": "1"}),
            "peak_frequency": ("pod_mode", np.asarray(peak_frequency, dtype=float), {"units": "Hz"}),
            "mean_image": (("row", "col"), mean_image.reshape(n_rows, n_cols), {"units": "image units"}),
        },
        coords={"pod_mode": mode_index, "frame_time": ("frame", image["frame_time"].values, {"units": "s"})},
        attrs={
            "f_resolution_hz": frame_rate_hz / nperseg,
            "wavelength_m": wavelength_m,
            "wavelength_uncertainty_m": wavelength_error_m,
            "pixel_size_x_m": pixel_x_m,
            "pixel_size_y_m": float(image.attrs["pixel_size_y_m"]),
        },
    )


def dominant_wavelength(mode: np.ndarray, pixel_size_x_m: float) -> tuple[float, float]:
    """Wavelength (m) of the dominant wavenumber along columns of a 2-D mode, and its resolution (m)."""
    n_cols = mode.shape[1]
    if n_cols < 4:
        raise ValueError("need at least 4 image columns to find a wavelength")
    n_fft = WAVENUMBER_OVERSAMPLING * n_cols
    # Remove each row's mean first: a windowed constant would leak into the
    # lowest bins and could outweigh a long wave.
    along_x = (mode - mode.mean(axis=1, keepdims=True)) * np.hanning(n_cols)
    power = np.mean(np.abs(np.fft.rfft(along_x, n=n_fft, axis=1)) ** 2, axis=0)
    # Search from one wavelength per image width (coarse bin 1) upwards.
    first = WAVENUMBER_OVERSAMPLING
    wavenumber_per_m = (first + int(np.argmax(power[first:]))) / (n_fft * pixel_size_x_m)
    width_m = n_cols * pixel_size_x_m
    wavelength_m = 1 / wavenumber_per_m
    return wavelength_m, wavelength_m**2 / width_m
