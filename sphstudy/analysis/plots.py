"""PNG plots of spectra, velocity profiles, POD modes and liquid-presence frames.

Figures are drawn with ``matplotlib.figure.Figure`` and saved through the Agg
renderer directly, without pyplot: no window opens, no global backend is
switched under the caller's feet, and nothing is left in pyplot's figure list.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .core_length import DEFAULT_THRESHOLD, LIQUID_DIAMETER_M, camera_image, liquid_core_length, pixel_centres
from .support import silent_probes_because


def _figure(**kwargs):
    from matplotlib.figure import Figure  # imported here: matplotlib is slow to import

    return Figure(**kwargs)


def plot_spectrum(spectrum: xr.Dataset, path: str | Path, title: str = "", *, no_peak_because: str | None = None) -> Path:
    """|CSD| and coherence against frequency, the peak and its resolution marked.

    With ``no_peak_because`` (for example probes that see no liquid) no peak is marked, and the
    reason is written across the plot instead.
    """
    fig = _figure(figsize=(7, 5), layout="constrained")
    ax_csd, ax_coh = fig.subplots(2, 1, sharex=True)
    frequency = spectrum["frequency"].values[1:]  # skip 0 Hz: log axis, and it is detrended away
    magnitude = np.abs(spectrum["csd"].values[1:])
    ax_csd.semilogy(frequency, np.where(magnitude > 0, magnitude, np.nan))
    if spectrum.attrs["n_segments"] >= 2:
        ax_coh.plot(frequency, spectrum["coherence"].values[1:])
    else:  # one FFT over the record: its coherence is 1 at every frequency by construction
        ax_coh.text(0.5, 0.5, "one segment: no coherence (it is 1 by construction)", ha="center", va="center",
                    transform=ax_coh.transAxes)
    if no_peak_because is None:
        f_peak, df = spectrum.attrs["f_peak_hz"], spectrum.attrs["f_resolution_hz"]
        for ax in (ax_csd, ax_coh):
            ax.axvspan(f_peak - df, f_peak + df, color="tab:orange", alpha=0.25, label=f"f_p = {f_peak:.4g} ± {df:.2g} Hz")
        ax_csd.legend()
    else:
        ax_csd.text(0.5, 0.5, "no peak: " + textwrap.fill(no_peak_because, 70), ha="center", va="center",
                    transform=ax_csd.transAxes, fontsize=8, color="tab:red")
    ax_csd.set_ylabel("|CSD| (1/Hz)")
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


def frames_nearest(image: xr.DataArray, times_s: Sequence[float]) -> np.ndarray:
    """Indices of the frames nearest ``times_s`` (seconds), in the order given.

    A time more than half a frame step outside the record is an error naming it and the
    record's span, rather than a silent repeat of the first or last frame.
    """
    if "frame_time" not in image.coords:
        raise ValueError("times_s needs the record's frame_time coordinate, and this image has none")
    frame_time = np.asarray(image["frame_time"].values, dtype=float)
    wanted = np.atleast_1d(np.asarray(times_s, dtype=float))
    if wanted.size == 0 or not np.all(np.isfinite(wanted)):
        raise ValueError(f"times_s must be one or more finite times in seconds, got {times_s!r}")
    half_step = 0.5 * (frame_time[-1] - frame_time[0]) / max(frame_time.size - 1, 1)
    outside = (wanted < frame_time[0] - half_step) | (wanted > frame_time[-1] + half_step)
    if outside.any():
        raise ValueError(
            f"times_s: {wanted[outside][0]:.6g} s lies outside the frames' record, "
            f"{frame_time[0]:.6g} s to {frame_time[-1]:.6g} s"
        )
    return np.abs(frame_time[None, :] - wanted[:, None]).argmin(axis=1)


def plot_frame_strip(
    dataset: xr.Dataset | xr.DataArray,
    path: str | Path,
    n_frames: int = 8,
    *,
    times_s: Sequence[float] | None = None,
    threshold: float = DEFAULT_THRESHOLD,
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
) -> Path:
    """Liquid-presence frames, one above the other (the paper's Fig. 7).

    ``n_frames`` evenly spaced over the record, or, with ``times_s``, the frame nearest each of
    those times (:func:`frames_nearest`): consecutive frames over one period show the time
    series of one cycle, as the paper's Fig. 7 does.  Grey scale from gas (white) to liquid
    (black), x downstream and y across, both in mm at equal scale, the frame time in ms above
    each panel and the liquid-core length of each frame
    (:func:`~sphstudy.analysis.core_length.liquid_core_length` with ``threshold`` and
    ``liquid_diameter_m``) as a vertical line.  Fewer frames are drawn if fewer exist.
    """
    if isinstance(n_frames, bool) or not isinstance(n_frames, (int, np.integer)) or n_frames < 1:
        raise ValueError(f"n_frames must be a whole number >= 1, got {n_frames!r}")
    image = camera_image(dataset)
    if image.sizes["frame"] == 0:
        raise ValueError("no frame to draw: the image record is empty")
    if times_s is None:
        shown = np.unique(np.linspace(0, image.sizes["frame"] - 1, min(n_frames, image.sizes["frame"])).round().astype(int))
    else:
        shown = frames_nearest(image, times_s)
    image = image.isel(frame=shown)
    core_mm = liquid_core_length(image, threshold, liquid_diameter_m=liquid_diameter_m)["core_length"].values * 1e3
    x_m, y_m, _ = pixel_centres(image)
    half_x, half_y = image.attrs["pixel_size_x_m"] / 2, image.attrs["pixel_size_y_m"] / 2
    # imshow's extent is the outer pixel edges; with origin "lower" row 0 is drawn at y[0].
    step_y = np.sign(y_m[-1] - y_m[0]) if y_m.size > 1 else 1.0
    extent = 1e3 * np.array([x_m[0] - half_x, x_m[-1] + half_x, y_m[0] - step_y * half_y, y_m[-1] + step_y * half_y])
    width_mm, height_mm = abs(extent[1] - extent[0]), abs(extent[3] - extent[2])
    # Panels placed in inches, not by a layout engine: constrained layout misplaces a column of
    # equal-aspect panels sharing one colour bar and clips their labels.
    left, right, top, title, gap = 0.75, 0.25, 0.1, 0.3, 0.1  # inches
    x_axis, bar, bar_labels, bottom = 0.55, 0.15, 0.5, 0.1
    panel_width_in = 6.0
    panel_height_in = panel_width_in * height_mm / width_mm
    width_in = left + panel_width_in + right
    strip_in = shown.size * (title + panel_height_in) + (shown.size - 1) * gap
    height_in = top + strip_in + x_axis + bar + bar_labels + bottom
    fig = _figure(figsize=(width_in, height_in))

    def place(bottom_in, height):
        return [left / width_in, bottom_in / height_in, panel_width_in / width_in, height / height_in]

    axes = []
    for k in range(shown.size):
        bottom_in = height_in - top - (k + 1) * (title + panel_height_in) - k * gap
        axes.append(fig.add_axes(place(bottom_in, panel_height_in), sharex=axes[0] if axes else None))
    times = image["frame_time"].values if "frame_time" in image.coords else None
    for k, ax in enumerate(axes):
        drawn = ax.imshow(image.isel(frame=k).transpose("row", "col").values, cmap="Greys", vmin=0, vmax=1,
                          origin="lower", extent=extent, aspect="equal", interpolation="nearest")
        ax.axvline(core_mm[k], color="tab:red", linewidth=1.2, label="core length")
        ax.set_title(f"t = {times[k] * 1e3:.3f} ms" if times is not None else f"frame {shown[k]}", fontsize=9)
        ax.set_ylabel("y (mm)")
    axes[0].legend(loc="upper right", fontsize=8)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("x (mm)")
    colour_axes = fig.add_axes(place(bottom + bar_labels, bar))
    fig.colorbar(drawn, cax=colour_axes, orientation="horizontal", label="liquid volume fraction")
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
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
    probe_set: xr.Dataset | None = None,
    pod_nperseg: int | None = None,
) -> list[Path]:
    """Write every plot the (validated) Dataset allows into ``directory``; return the paths.

    ``spectrum.png`` (cross-spectrum of ``reference_probes`` of ``probe_set``, default the
    dataset's own probes; :func:`sphstudy.analysis.edge_probes.image_edge_probes` for the images';
    none when their liquid presence never changes, as in a gas-only run),
    ``profiles.png``
    (with u/v), ``pod_modes.png`` and ``frames.png`` (with images; the liquid core is
    measured with ``liquid_diameter_m`` as D_l, see :func:`plot_frame_strip`). ``pod_nperseg``
    is the segment of the POD's spectra in frames, as the summary's (``nperseg`` counts probe
    samples), so that each mode's title gives the frequency the summary reports.
    """
    from .pod import snapshot_pod
    from .profiles import velocity_profiles
    from .spectra import cross_spectrum

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    top, bottom = reference_probes
    probes = dataset if probe_set is None else probe_set
    liquid = probes["liquid"]
    spectral = dict(nperseg=nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz)
    written = []
    # Probes whose presence never changes (a gas-only run's) have no spectrum to draw.
    if float(liquid.isel(probe=[top, bottom]).std("time").max()) > 0.0:
        spectrum = cross_spectrum(liquid.isel(probe=top), liquid.isel(probe=bottom), **spectral)
        silent = silent_probes_because(probes, tuple(dict.fromkeys((top, bottom))))
        if probes.attrs.get("probe_source") == "image-edge":
            x_mm, y_mm = (float(probes[name].values[top]) * 1e3 for name in ("probe_x", "probe_y"))
            title = f"cross-spectrum, pixels at the mean edge: x = {x_mm:.3g} mm, y = \u00b1{y_mm:.2g} mm"
        else:
            title = f"cross-spectrum, probes {top} and {bottom}"
        written.append(plot_spectrum(spectrum, directory / "spectrum.png", title, no_peak_because=silent))
    if "u" in dataset:
        written.append(plot_profiles(velocity_profiles(dataset), directory / "profiles.png"))
    if "image" in dataset:
        pod = snapshot_pod(dataset, nperseg=pod_nperseg, f_min_hz=f_min_hz, f_max_hz=f_max_hz)
        written.append(plot_pod(pod, directory / "pod_modes.png"))
        written.append(plot_frame_strip(dataset, directory / "frames.png", liquid_diameter_m=liquid_diameter_m))
    return written
