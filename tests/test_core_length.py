"""Known-answer tests of the liquid-core length (sphstudy.analysis.core_length) and its plot.

Every image is drawn here pixel by pixel, so the core's extent is known by construction.
Tolerance: one pixel.  The image is sampled at pixel centres, so a length can only be
known to the pixel grid: a core drawn over whole pixels must come out exactly (to float
round-off), and a core of arbitrary length L drawn by its pixel centres (centre < L) has
its far edge within half a pixel of L; one pixel is the quantisation of the image itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from sphstudy.analysis import analyze, write_plots
from sphstudy.analysis.core_length import liquid_core_length
from sphstudy.analysis.plots import frames_nearest, plot_frame_strip

PIXEL_M = 143e-6  # the camera pixel of `sphstudy run`
N_ROWS, N_COLS = 70, 140  # its 10 mm x 20 mm window
D_L_M = 2e-3
X_M = (np.arange(N_COLS) + 0.5) * PIXEL_M  # as the recorder writes pixel_x: from the nozzle exit
Y_M = -5e-3 + (np.arange(N_ROWS) + 0.5) * PIXEL_M  # and pixel_y: -5 mm .. +5 mm
MID = N_ROWS // 2  # a row at the axis (y = +0.07 mm)
ROUND_OFF_M = 1e-12  # far below a pixel: equality of lengths made of whole pixels
FPS = 1200.0


def frames(*images, coordinates=True):
    """A Dataset of ``image(frame, row, col)`` like the recorder's, optionally without pixel_x / pixel_y."""
    stack = np.stack(images).astype(float)
    coords = {"frame_time": ("frame", np.arange(len(images)) / FPS, {"units": "s"})}
    if coordinates:
        coords.update(pixel_x=("col", X_M), pixel_y=("row", Y_M))
    attrs = {"pixel_size_x_m": PIXEL_M, "pixel_size_y_m": PIXEL_M}
    return xr.Dataset({"image": (("frame", "row", "col"), stack, attrs)}, coords=coords)


def empty():
    return np.zeros((N_ROWS, N_COLS))


def core(n_cols, *, half_width_m=0.8e-3, value=1.0):
    """A straight core on the axis over the first ``n_cols`` columns: length n_cols pixels."""
    image = empty()
    image[np.abs(Y_M) <= half_width_m, :n_cols] = value
    return image


def lengths(dataset, **kwargs):
    return liquid_core_length(dataset, **kwargs)["core_length"].values


def test_rectangle_core_of_known_length():
    for length_m in (0.7e-3, 4.0e-3, 4.1e-3, 11.3e-3):  # on and off the pixel grid
        image = empty()
        image[np.abs(Y_M) <= 0.8e-3] = X_M < length_m  # pixel centres inside the core
        assert abs(lengths(frames(image))[0] - length_m) <= PIXEL_M
    # Whole pixels: exact.
    assert lengths(frames(core(28)))[0] == pytest.approx(28 * PIXEL_M, abs=ROUND_OFF_M)


def test_detached_liquid_does_not_count():
    image = core(14)
    image[MID - 3:MID + 3, 30:45] = 1.0  # a blob on the axis downstream, broken off
    image[Y_M > 3e-3, :120] = 1.0  # liquid at the first column, but outside the liquid nozzle
    assert lengths(frames(image))[0] == pytest.approx(14 * PIXEL_M, abs=ROUND_OFF_M)
    # Joined to the core by a bridge of one pixel, the blob is part of it.
    image[MID, 14:30] = 1.0
    assert lengths(frames(image))[0] == pytest.approx(45 * PIXEL_M, abs=ROUND_OFF_M)


def test_meandering_core_stays_connected():
    image = empty()
    n_cols = 110
    centre = MID + np.round(8 * np.sin(2 * np.pi * np.arange(n_cols) / 40)).astype(int)
    for col in range(n_cols):
        low, high = sorted((centre[col], centre[col - 1] if col else centre[col]))
        image[low - 1:high + 2, col] = 1.0  # a band 3 pixels wide, its steps filled: 4-connected
    assert lengths(frames(image))[0] == pytest.approx(n_cols * PIXEL_M, abs=ROUND_OFF_M)


def test_corner_contact_does_not_join():
    image = core(20, half_width_m=2.5 * PIXEL_M)  # rows MID-2 .. MID+2 (y = MID row + 0.07 mm)
    top = int(np.flatnonzero(image[:, 0]).max())
    image[top + 1:top + 4, 20:60] = 1.0  # touches the core's last column at a corner only
    assert lengths(frames(image))[0] == pytest.approx(20 * PIXEL_M, abs=ROUND_OFF_M)


def test_no_liquid_at_the_exit_gives_zero():
    blob = empty()
    blob[MID - 3:MID + 3, 10:40] = 1.0
    result = liquid_core_length(frames(blob, empty(), core(30)))
    assert result["core_length"].values.tolist() == [0.0, 0.0, pytest.approx(30 * PIXEL_M, abs=ROUND_OFF_M)]


def test_threshold():
    assert lengths(frames(core(40, value=0.5 - 1e-9)))[0] == 0.0  # just below: gas
    assert lengths(frames(core(40, value=0.5)))[0] == pytest.approx(40 * PIXEL_M, abs=ROUND_OFF_M)  # >=
    image = core(50, value=0.49)
    image[core(20) > 0] = 0.8  # above the threshold only over the first 20 columns
    assert lengths(frames(image))[0] == pytest.approx(20 * PIXEL_M, abs=ROUND_OFF_M)
    assert lengths(frames(image), threshold=0.4)[0] == pytest.approx(50 * PIXEL_M, abs=ROUND_OFF_M)


def test_statistics_units_and_pixel_coordinates():
    n_cols = np.array([10, 70, 20, 100, 30, 0, 60, 40, 90, 50])
    dataset = frames(*(core(n) for n in n_cols))
    result = liquid_core_length(dataset, liquid_diameter_m=D_L_M)
    known_m = n_cols * PIXEL_M
    np.testing.assert_allclose(result["core_length"].values, known_m, rtol=0, atol=ROUND_OFF_M)
    np.testing.assert_allclose(result["core_length_D_l"].values, known_m / D_L_M, rtol=1e-12)
    expected = {"median": np.median(known_m), "mean": known_m.mean(),
                "p10": np.percentile(known_m, 10), "p90": np.percentile(known_m, 90)}
    for name, value in expected.items():
        assert result.attrs[f"{name}_m"] == pytest.approx(value, abs=ROUND_OFF_M)
        assert result.attrs[f"{name}_D_l"] == pytest.approx(value / D_L_M, rel=1e-12)
    assert result["core_length"].attrs["units"] == "m" and result["core_length_D_l"].attrs["units"] == "D_l"
    assert result["frame_time"].values.tolist() == dataset["frame_time"].values.tolist()
    assert result.attrs["n_frames"] == n_cols.size and result.attrs["liquid_diameter_m"] == D_L_M
    # Without pixel_x / pixel_y the centres are rebuilt from the pixel size: same lengths here.
    np.testing.assert_allclose(lengths(frames(*(core(n) for n in n_cols), coordinates=False)), known_m,
                               rtol=0, atol=ROUND_OFF_M)


def test_no_frame_gives_nan_statistics():
    dataset = frames(core(10)).isel(frame=slice(0, 0))
    result = liquid_core_length(dataset)
    assert result.sizes["frame"] == 0 and math.isnan(result.attrs["median_m"])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"threshold": 0.0}, "threshold"),
        ({"threshold": 1.5}, "threshold"),
        ({"threshold": math.nan}, "threshold"),
        ({"liquid_diameter_m": -1e-3}, "liquid_diameter_m"),
        ({"liquid_diameter_m": 1e-5}, "no pixel row"),  # narrower than the row nearest the axis
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        liquid_core_length(frames(core(10)), **kwargs)


def test_missing_pixel_size():
    dataset = frames(core(10))
    dataset["image"].attrs.pop("pixel_size_y_m")
    with pytest.raises(ValueError, match="pixel_size_y_m"):
        liquid_core_length(dataset)


# --- analyze() and the plots -----------------------------------------------------------

FS_HZ = 20_000.0
CORE_COLS = np.array([14, 12, 16, 15, 13, 14, 18, 11] * 4)  # about 2 D_l, as the paper's PL6


def probe_dataset(n_samples=2048, images=True):
    """Two probes across the jet (flapping at 437 Hz) and, optionally, frames of a known core."""
    rng = np.random.default_rng(3)
    t = np.arange(n_samples) / FS_HZ
    wave = 0.3 * np.sin(2 * np.pi * 437.0 * t)
    liquid = np.clip(0.5 + np.stack([wave, -wave], axis=1) + 0.05 * rng.standard_normal((n_samples, 2)), 0, 1)
    ds = xr.Dataset(
        {"liquid": (("time", "probe"), liquid)},
        coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", [4e-3, 4e-3]),
                "probe_y": ("probe", [0.5e-3, -0.5e-3])},
    )
    if images:
        ds = ds.merge(frames(*(core(n) for n in CORE_COLS)))
    return ds


def test_analyze_reports_the_core_length():
    result = analyze(probe_dataset())
    known_m = CORE_COLS * PIXEL_M
    assert result["core_length_median_m"] == pytest.approx(np.median(known_m), abs=ROUND_OFF_M)
    assert result["core_length_p10_m"] == pytest.approx(np.percentile(known_m, 10), abs=ROUND_OFF_M)
    assert result["core_length_p90_m"] == pytest.approx(np.percentile(known_m, 90), abs=ROUND_OFF_M)
    assert result["core_length_median_D_l"] == pytest.approx(np.median(known_m) / D_L_M, rel=1e-12)
    # D_l is analyze's liquid_diameter_m.
    halved = analyze(probe_dataset(), liquid_diameter_m=D_L_M / 2)
    assert halved["core_length_median_D_l"] == pytest.approx(2 * result["core_length_median_D_l"], rel=1e-12)


def test_analyze_has_the_same_keys_on_every_path():
    with_images = analyze(probe_dataset())
    without = analyze(probe_dataset(images=False))
    too_short = analyze(probe_dataset(n_samples=5))  # fewer than MIN_SAMPLES: nothing resolved
    assert with_images.keys() == without.keys() == too_short.keys()
    for result in (without, too_short):
        assert all(result[key] is None for key in ("core_length_median_m", "core_length_p10_m",
                                                   "core_length_p90_m", "core_length_median_D_l"))


def test_plot_frame_strip_writes_a_png(tmp_path):
    path = plot_frame_strip(probe_dataset(), tmp_path / "strip.png", n_frames=5)
    assert path.stat().st_size > 1000 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # More frames asked for than recorded: all of them, no error.
    few = plot_frame_strip(frames(core(10), core(20)), tmp_path / "few.png", n_frames=8)
    assert few.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="n_frames"):
        plot_frame_strip(frames(core(10)), tmp_path / "none.png", n_frames=0)


def test_frames_nearest_picks_the_frame_of_each_time_asked_for():
    record = frames(*(core(10 + k) for k in range(6)))["image"]  # frames at k / FPS
    asked_s = np.array([2.4, 0.4, 4.6, 5.45]) / FPS  # in any order, off the frame times
    # The nearest frame, found another way: the frame number is the time in frame steps, rounded.
    assert frames_nearest(record, asked_s).tolist() == np.rint(asked_s * FPS).astype(int).tolist() == [2, 0, 5, 5]
    for outside_s in (-0.6 / FPS, 5.6 / FPS):  # beyond half a frame step outside the record
        with pytest.raises(ValueError, match="outside the frames' record"):
            frames_nearest(record, [1 / FPS, outside_s])
    with pytest.raises(ValueError, match="times_s"):
        frames_nearest(record, [])


def test_plot_frame_strip_draws_the_frames_at_the_times_asked_for(tmp_path):
    record = frames(*(core(10 + 10 * k) for k in range(6)))
    path = plot_frame_strip(record, tmp_path / "cycle.png", times_s=[1 / FPS, 2 / FPS, 3 / FPS])
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Three panels drawn: the figure is shorter than one of all six frames.
    every = plot_frame_strip(record, tmp_path / "all.png", n_frames=6)
    from matplotlib.image import imread

    assert imread(path).shape[0] < imread(every).shape[0]


def test_write_plots_includes_the_frame_strip(tmp_path):
    written = write_plots(probe_dataset(), tmp_path, reference_probes=(0, 1))
    assert (tmp_path / "frames.png") in written
    assert (tmp_path / "frames.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    without = write_plots(probe_dataset(images=False), tmp_path / "no_images", reference_probes=(0, 1))
    assert all(path.name != "frames.png" for path in without)
