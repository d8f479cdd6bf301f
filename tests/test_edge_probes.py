"""Probes at the jet's measured mean edge, read from the images (sphstudy.analysis.edge_probes).

The known answer: a liquid sheet of half-width ``w`` whose centre (sinuous, flapping) or width
(varicose, pulsating) oscillates at 300 Hz with an amplitude below ``w``, travelling downstream
at 3 m/s, filmed by a camera of the run's pixels (143 um, 10 kHz), with the record's probes at
``y = +-1 mm``, outside the sheet.  At ``y = w`` such a sheet is present exactly half the time,
so the measured mean edge is ``w`` whatever the motion, and the pixel there carries the motion.
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from sphstudy.analysis import analyze
from sphstudy.analysis.edge_probes import image_edge_probes, mean_edges
from sphstudy.analysis.schema import validate_probes

PIXEL_M = 143e-6
FRAME_HZ = 10_000.0
PROBE_HZ = 20_000.0
F_HZ = 300.0
UC_M_S = 3.0
AMPLITUDE_M = 0.12e-3
STATIONS_M = (2e-3, 4e-3, 6e-3, 8e-3)


def covered(low: np.ndarray, high: np.ndarray, y: np.ndarray, width: float) -> np.ndarray:
    """Share of the window [y - width/2, y + width/2] that the interval [low, high] covers."""
    overlap = np.minimum(high, y + width / 2) - np.maximum(low, y - width / 2)
    return np.clip(overlap / width, 0.0, 1.0)


def sheet(half_width_m: float, *, sinuous: bool, n_frames: int = 185, noise: float = 0.02,
          probe_y_m: float = 1e-3, seed: int = 1) -> xr.Dataset:
    """The filmed sheet and its record: probes at +-``probe_y_m`` on STATIONS_M (probe-sized pixels)."""
    rng = np.random.default_rng(seed)

    def edges(t, x):
        phase = 2 * np.pi * F_HZ * (t - x / UC_M_S)
        swing = AMPLITUDE_M * np.sin(phase)
        if sinuous:
            return swing - half_width_m, swing + half_width_m
        return -half_width_m - swing, half_width_m + swing

    frame_t = np.arange(n_frames) / FRAME_HZ
    rows = (np.arange(70) + 0.5 - 35) * PIXEL_M
    cols = (np.arange(70) + 0.5) * PIXEL_M
    low, high = edges(frame_t[:, None, None], cols[None, None, :])
    image = covered(low, high, rows[None, :, None], PIXEL_M)
    image = np.clip(image + noise * rng.standard_normal(image.shape), 0.0, 1.0)

    probe_t = np.arange(2 * n_frames) / PROBE_HZ
    probe_x = np.repeat(STATIONS_M, 2)
    probe_y = np.tile([probe_y_m, -probe_y_m], len(STATIONS_M))
    low, high = edges(probe_t[:, None], probe_x[None, :])
    liquid = covered(low, high, probe_y[None, :], PIXEL_M)
    return validate_probes(xr.Dataset(
        {"liquid": (("time", "probe"), liquid),
         "image": (("frame", "row", "col"), image, {"pixel_size_x_m": PIXEL_M, "pixel_size_y_m": PIXEL_M})},
        coords={"time": probe_t, "probe_x": ("probe", probe_x), "probe_y": ("probe", probe_y),
                "frame_time": ("frame", frame_t), "pixel_y": ("row", rows), "pixel_x": ("col", cols)},
    ))


@pytest.mark.parametrize("half_width_m", [0.25e-3, 0.6e-3])
@pytest.mark.parametrize("sinuous, symmetry, mode", [(True, "sinusoidal", "flapping"), (False, "varicose", "pulsating")])
def test_a_sheet_the_record_misses_is_read_at_its_edge(half_width_m, sinuous, symmetry, mode):
    ds = sheet(half_width_m, sinuous=sinuous)
    missed = analyze(ds, start_up_s=0.0, segments_per_record=1, probes="record")
    assert missed["mode"] == "undetermined" and "see no liquid pass" in missed["undetermined_reason"]

    result = analyze(ds, start_up_s=0.0, segments_per_record=1)
    assert result["probe_source"] == "image-edge"
    assert any("read from the images' pixels" in note for note in result["notes"])
    assert result["f_resolution_hz"] == pytest.approx(FRAME_HZ / 185)
    assert abs(result["f_peak_hz"] - F_HZ) <= result["f_resolution_hz"] / 2  # the nearest bin
    assert result["symmetry"] == symmetry and result["mode"] == mode
    # Mirror-image probes at the measured edge (see test_the_measured_edge_is_the_half_width).
    top, bottom = result["reference_probe_y_m"]
    assert top == -bottom and abs(top - half_width_m) <= 0.1 * PIXEL_M
    # Stations 2 mm apart, a fifth of the 10 mm wavelength.  One FFT over 5.5 periods reads the
    # phases in the bin nearest 300 Hz, 324 Hz: u_c = f_bin lambda is 8 % high (measured 3.24 m/s),
    # which its uncertainty carries (df / f_p = 17 %); lambda = 2 pi dx / dphi does not depend on
    # the bin (measured 10.00 mm; the 2 % pixel noise moves it far less than 1 %).
    assert abs(result["wave_speed_m_s"] - UC_M_S) <= result["wave_speed_uncertainty_m_s"]
    assert result["wavelength_m"] == pytest.approx(UC_M_S / F_HZ, rel=0.01)


def test_the_measured_edge_is_the_half_width():
    for half_width_m in (0.25e-3, 0.6e-3):
        probes = image_edge_probes(sheet(half_width_m, sinuous=True, noise=0.0))
        # Linear interpolation between pixel centres of the mean's arcsine-shaped fall: measured
        # up to 0.07 pixel off at these widths and stations; a tenth of a pixel bounds it.
        assert np.all(np.abs(probes["edge_top_y"].values - half_width_m) <= 0.1 * PIXEL_M)
        assert np.all(np.abs(probes["edge_bottom_y"].values + half_width_m) <= 0.1 * PIXEL_M)
        assert sorted(set(probes["probe_x"].values.round(7))) == pytest.approx(
            [(round(x / PIXEL_M - 0.5) + 0.5) * PIXEL_M for x in STATIONS_M])  # the pixel columns nearest


def test_mean_edges_of_a_known_profile():
    y = (np.arange(40) + 0.5 - 20) * PIXEL_M
    bottom, top = mean_edges(0.8 * np.clip((1.0e-3 - np.abs(y)) / 0.5e-3 + 0.5, 0, 1), y)  # linear flanks
    assert top == pytest.approx(1.0e-3, abs=1e-12) and bottom == pytest.approx(-1.0e-3, abs=1e-12)
    # An off-centre jet keeps its own edges; a jet filling the image ends at its border rows.
    bottom, top = mean_edges(np.where((y > 0.2e-3) & (y < 1.4e-3), 1.0, 0.0), y)
    assert y[y > 0.2e-3].min() - PIXEL_M < bottom < y[y > 0.2e-3].min() and top > y[y < 1.4e-3].max()
    assert mean_edges(np.ones_like(y), y) == (y[0], y[-1])


def test_the_record_is_read_when_its_probes_see_the_jet():
    # The control: the same sheet with the record's probes at its edge; auto keeps them.
    ds = sheet(0.25e-3, sinuous=True, probe_y_m=0.25e-3)
    result = analyze(ds, start_up_s=0.0, segments_per_record=1)
    assert result["probe_source"] == "record" and result["mode"] == "flapping"
    assert abs(result["f_peak_hz"] - F_HZ) <= result["f_resolution_hz"] / 2
    forced = analyze(ds, start_up_s=0.0, segments_per_record=1, probes="image-edge")
    assert forced["probe_source"] == "image-edge" and forced["mode"] == "flapping"


def test_images_that_are_not_liquid_fractions_are_refused():
    ds = sheet(0.25e-3, sinuous=True)
    ds["image"] = ds["image"] * 255.0  # a camera's grey levels
    with pytest.raises(ValueError, match=r"liquid fraction in \[0, 1\]"):
        analyze(ds, start_up_s=0.0, segments_per_record=1, probes="image-edge")
    result = analyze(ds, start_up_s=0.0, segments_per_record=1)  # auto: says why it stays undetermined
    assert result["mode"] == "undetermined" and "image edge probes: image edge probes need images of liquid fraction" in (
        result["undetermined_reason"])
    with pytest.raises(ValueError, match="probes must be one of auto, record, image-edge"):
        analyze(ds, probes="pixels")
    with pytest.raises(ValueError, match=r"station x = 0.05 m lies outside the images"):
        image_edge_probes(sheet(0.25e-3, sinuous=True), [0.05])
