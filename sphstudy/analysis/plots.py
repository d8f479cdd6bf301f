"""PNG plots of spectra, velocity profiles and POD modes.

Figures are drawn with ``matplotlib.figure.Figure`` and saved through the Agg
renderer directly, without pyplot: no window opens, no global backend is
switched under the caller's feet, and nothing is left in pyplot's figure list.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr


def _figure(**kwargs):
    from matplotlib.figure import Figure  # imported here: matplotlib is slow to import

    return Figure(**kwargs)


def plot_spectrum(spectrum: xr.Dataset, path: str | Path, title: str = "") -> Path:
    """|CSD| and coherence against frequency, the peak and its resolution marked."""
    fig = _figure(figsize=(7, 5), layout="constrained")
    ax_csd, ax_coh = fig.subplots(2, 1, sharex=True)
    frequency = spectrum["frequency"].values[1:]  # skip 0 Hz: log axis, and it is detrended away
    magnitude = np.abs(spectrum["csd"].values[1:])
    ax_csd.semilogy(frequency, np.where(magnitude > 0, magnitude, np.nan))
    ax_coh.plot(frequency, spectrum["coherence"].values[1:])
    f_peak, df = spectrum.attrs["f_peak_hz"], spectrum.attrs["f_resolution_hz"]
    for ax in (ax_csd, ax_coh):
        ax.axvspan(f_peak - df, f_peak + df, color="tab:orange", alpha=0.25, label=f"f_p = {f_peak:.4g} ± {df:.2g} Hz")
    ax_csd.set_ylabel("|CSD| (1/Hz)")
    ax_csd.legend()
    ax_csd.set_title(title)
    ax_coh.set_ylabel("coherence")
    ax_coh.set_ylim(0, 1.05)
    ax_coh.set_xlabel("frequency (Hz)")
    fig.savefig(path, dpi=100)
    return Path(path)


def plot_profiles(profiles: xr.Dataset, path: str | Path) -> Path:
    """Mean and RMS of u and v against the distance from the axis (mm)."""
    fig = _figure(figsize=(8, 4), layout="constrained")
    ax_mean, ax_rms = fig.subplots(1, 2, sharey=True)
    y_mm = profiles["line_y"].values * 1e3
    for name in ("u", "v"):
        ax_mean.plot(profiles[f"{name}_mean"].values, y_mm, "o-", label=name)
        ax_rms.plot(profiles[f"{name}_rms"].values, y_mm, "o-", label=name)
    ax_mean.set_xlabel("mean velocity (m/s)")
    ax_rms.set_xlabel("RMS velocity (m/s)")
    ax_mean.set_ylabel("y (mm)")
    ax_mean.legend()
    fig.savefig(path, dpi=100)
    return Path(path)


def plot_pod(pod: xr.Dataset, path: str | Path, n_shown: int = 4) -> Path:
    """The leading spatial modes (x, y in mm) and the energy fraction of each mode."""
    n_shown = min(n_shown, pod.sizes["pod_mode"])
    fig = _figure(figsize=(3 * (n_shown + 1), 3), layout="constrained")
    axes = fig.subplots(1, n_shown + 1)
    n_rows, n_cols = pod.sizes["row"], pod.sizes["col"]
    extent = [0, n_cols * pod.attrs["pixel_size_x_m"] * 1e3, n_rows * pod.attrs["pixel_size_y_m"] * 1e3, 0]
    for k in range(n_shown):
        mode = pod["spatial_mode"].values[k]
        limit = np.abs(mode).max()
        axes[k].imshow(mode, cmap="RdBu_r", vmin=-limit, vmax=limit, extent=extent, aspect="auto")
        f_k = pod["peak_frequency"].values[k]
        axes[k].set_title(f"mode {k}: {pod['energy_fraction'].values[k]:.1%}, {f_k:.4g} Hz")
        axes[k].set_xlabel("x (mm)")
    axes[0].set_ylabel("y (mm)")
    axes[-1].bar(pod["pod_mode"].values, pod["energy_fraction"].values)
    axes[-1].set_xlabel("mode")
    axes[-1].set_ylabel("energy fraction")
    fig.savefig(path, dpi=100)
    return Path(path)


def write_plots(
    dataset: xr.Dataset,
    directory: str | Path,
    *,
    reference_probes: tuple[int, int] = (0, 0),
    nperseg: int | None = None,
    f_min_hz: float | None = None,
    f_max_hz: float | None = None,
) -> list[Path]:
    """Write every plot the (validated) Dataset allows into ``directory``; return the paths.

    ``spectrum.png`` (cross-spectrum of ``reference_probes``), ``profiles.png``
    (with u/v), ``pod_modes.png`` (with images).
    """
    from .pod import snapshot_pod
    from .profiles import velocity_profiles
    from .spectra import cross_spectrum

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    top, bottom = reference_probes
    liquid = dataset["liquid"]
    spectral = dict(nperseg=nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz)
    spectrum = cross_spectrum(liquid.isel(probe=top), liquid.isel(probe=bottom), **spectral)
    written = [plot_spectrum(spectrum, directory / "spectrum.png", f"cross-spectrum, probes {top} and {bottom}")]
    if "u" in dataset:
        written.append(plot_profiles(velocity_profiles(dataset), directory / "profiles.png"))
    if "image" in dataset:
        pod = snapshot_pod(dataset, f_min_hz=f_min_hz, f_max_hz=f_max_hz)
        written.append(plot_pod(pod, directory / "pod_modes.png"))
    return written
