"""Known-answer tests of sphstudy.analysis on synthetic probe signals.

Every signal is built here with a known frequency, phase, speed or wavelength;
the analysis must recover it within the uncertainty it states itself:

* frequencies: |f - f_true| <= f_resolution (the bin spacing; the true peak lies
  within half a bin of the reported one unless noise moves it a bin);
* phases, wavelengths: within 4 stated standard errors (a false failure has
  probability ~6e-5 for a calibrated error; the calibration itself is tested by
  Monte Carlo in test_phase_uncertainty_is_calibrated);
* each test also checks that the stated uncertainty is small, so that a wide
  error bar cannot make it pass.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from sphstudy.analysis import (
    ProbeSchemaError,
    analyze,
    cross_spectrum,
    jet_mode,
    line_stations,
    pair_symmetry,
    snapshot_pod,
    top_bottom_pairs,
    validate_probes,
    velocity_profiles,
    wave_speed,
)
from sphstudy.analysis.cli import main
from sphstudy.analysis.profiles import profile_statistics

FS_HZ = 20_000.0  # probe sampling rate
N_SAMPLES = 8192  # 0.41 s record
F_TRUE_HZ = 437.0  # deliberately not on a frequency bin
UC_TRUE_M_S = 3.1
STATIONS_M = np.array([2e-3, 4e-3, 6e-3, 8e-3])
Y_PROBE_M = 0.5e-3
CAMERA_FPS = 1200.0
PIXEL_M = 143e-6


def wrap(phase):
    """Phase wrapped to (-pi, pi]."""
    return math.atan2(math.sin(phase), math.cos(phase))


def jet_dataset(*, bottom_sign=-1.0, noise=0.08, seed=0, n=N_SAMPLES, f_hz=F_TRUE_HZ, uc=UC_TRUE_M_S):
    """Top/bottom probes at STATIONS_M carrying a wave x - u_c t with a 2nd harmonic.

    ``bottom_sign`` -1: bottom in antiphase (flapping), +1: in phase (pulsating).
    """
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS_HZ
    x = np.concatenate([STATIONS_M, STATIONS_M])
    y = np.concatenate([np.full(4, Y_PROBE_M), np.full(4, -Y_PROBE_M)])
    side = np.concatenate([np.ones(4), np.full(4, bottom_sign)])
    phase = 2 * np.pi * f_hz * (t[:, None] - x[None, :] / uc)
    wave = 0.25 * np.sin(phase) + 0.05 * np.sin(2 * phase + 0.3)
    liquid = np.clip(0.5 + side * wave + noise * rng.standard_normal((n, 8)), 0, 1)
    return xr.Dataset(
        {"liquid": (("time", "probe"), liquid)},
        coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", x), "probe_y": ("probe", y)},
    )


def pair_dataset(top, bottom, x_m=4e-3):
    """One top/bottom pair at x_m from two signals sampled at FS_HZ."""
    t = np.arange(top.size) / FS_HZ
    return xr.Dataset(
        {"liquid": (("time", "probe"), np.stack([top, bottom], axis=1))},
        coords={"time": t, "probe_x": ("probe", [x_m, x_m]), "probe_y": ("probe", [Y_PROBE_M, -Y_PROBE_M])},
    )


def blob_train_images(*, f_hz, uc, n_frames=240, n_rows=40, n_cols=200, noise=0.05, seed=0):
    """Gaussian blobs shed at f_hz and convected at uc: wavelength uc / f_hz along the columns."""
    rng = np.random.default_rng(seed)
    frame_time = np.arange(n_frames) / CAMERA_FPS
    wavelength = uc / f_hz
    x = (np.arange(n_cols) + 0.5) * PIXEL_M
    y = (np.arange(n_rows) - n_rows / 2 + 0.5) * PIXEL_M
    # Distance to the nearest blob centre of the periodic train.
    along = (x[None, None, :] - uc * frame_time[:, None, None] + wavelength / 2) % wavelength - wavelength / 2
    image = np.exp(-(along**2) / (2 * (wavelength / 6) ** 2)) * np.exp(-(y[None, :, None] ** 2) / (2 * 1e-3**2))
    image = image + noise * rng.standard_normal((n_frames, n_rows, n_cols))
    attrs = {"pixel_size_x_m": PIXEL_M, "pixel_size_y_m": PIXEL_M}
    return xr.Dataset(
        {"image": (("frame", "row", "col"), image, attrs)},
        coords={"frame_time": ("frame", frame_time, {"units": "s"})},
    )


def harmonic_signal(rng, n, f_hz=F_TRUE_HZ, noise=0.2):
    t = np.arange(n) / FS_HZ
    w = 2 * np.pi * f_hz * t
    return 0.4 * np.sin(w) + 0.2 * np.sin(2 * w + 1.0) + 0.1 * np.sin(3 * w) + noise * rng.standard_normal(n)


# --- spectra ---------------------------------------------------------------------------


def test_peak_frequency_with_noise_and_harmonics():
    rng = np.random.default_rng(1)
    a, b = harmonic_signal(rng, N_SAMPLES), harmonic_signal(rng, N_SAMPLES)
    spectrum = cross_spectrum(a, b, fs_hz=FS_HZ)
    assert spectrum.attrs["f_resolution_hz"] == pytest.approx(FS_HZ / spectrum.attrs["nperseg"])
    assert spectrum.attrs["f_resolution_hz"] < 0.03 * F_TRUE_HZ
    assert abs(spectrum.attrs["f_peak_hz"] - F_TRUE_HZ) <= spectrum.attrs["f_resolution_hz"]
    assert spectrum["frequency"].attrs["units"] == "Hz"
    # DataArrays with a time coordinate give the same answer without fs_hz.
    t = xr.DataArray(np.arange(N_SAMPLES) / FS_HZ, dims="time")
    from_xarray = cross_spectrum(xr.DataArray(a, coords={"time": t}), xr.DataArray(b, coords={"time": t}))
    assert from_xarray.attrs["f_peak_hz"] == spectrum.attrs["f_peak_hz"]


def test_band_limits_select_the_harmonic():
    rng = np.random.default_rng(2)
    a = harmonic_signal(rng, N_SAMPLES)
    spectrum = cross_spectrum(a, a, fs_hz=FS_HZ, f_min_hz=1.5 * F_TRUE_HZ)
    assert abs(spectrum.attrs["f_peak_hz"] - 2 * F_TRUE_HZ) <= spectrum.attrs["f_resolution_hz"]


def test_peak_over_next_is_the_power_ratio_of_two_tones():
    """Two tones on exact bins of one Hann-windowed FFT leak only into their neighbouring bins:
    the peak over the next beyond them is the power ratio, (2 / 1)^2 = 4. White noise has no
    peak: 1.10 for the seed used, 1.14-1.56 for seeds 0-4."""
    n, fs = 400, 20_000.0
    t = np.arange(n) / fs
    tones = 2.0 * np.sin(2 * np.pi * 25 * fs / n * t) + np.sin(2 * np.pi * 60 * fs / n * t)
    spectrum = cross_spectrum(tones, tones, fs_hz=fs, nperseg=n)
    assert spectrum.attrs["peak_over_next"] == pytest.approx(4.0, rel=1e-9)
    noise = np.random.default_rng(5).normal(size=n)
    assert cross_spectrum(noise, noise, fs_hz=fs, nperseg=n).attrs["peak_over_next"] < 1.6


@pytest.mark.parametrize("n", [400, 1600, 6400])
def test_resolution_of_short_records(n):
    """One FFT of the whole record (the paper's method): resolution = 1 / record length."""
    rng = np.random.default_rng(n)
    a, b = harmonic_signal(rng, n, noise=0.05), harmonic_signal(rng, n, noise=0.05)
    spectrum = cross_spectrum(a, b, fs_hz=FS_HZ, nperseg=n)
    resolution = spectrum.attrs["f_resolution_hz"]
    assert resolution == pytest.approx(1 / (n / FS_HZ))
    assert abs(spectrum.attrs["f_peak_hz"] - F_TRUE_HZ) <= resolution
    # A single segment has coherence 1 by construction: reported as unknown.
    assert math.isnan(spectrum.attrs["coherence_at_peak"])
    assert math.isnan(spectrum.attrs["phase_uncertainty_rad"])


def test_phase_uncertainty_is_calibrated():
    """b(t) = a(t - tau): phase = -2 pi f tau, and the stated error is a true standard error."""
    tau_s = 3e-4
    t = np.arange(N_SAMPLES) / FS_HZ
    z = []
    for seed in range(300):
        rng = np.random.default_rng(seed)
        a = 0.2 * np.sin(2 * np.pi * F_TRUE_HZ * t) + 0.3 * rng.standard_normal(t.size)
        b = 0.2 * np.sin(2 * np.pi * F_TRUE_HZ * (t - tau_s)) + 0.3 * rng.standard_normal(t.size)
        spectrum = cross_spectrum(a, b, fs_hz=FS_HZ)
        error = wrap(spectrum.attrs["phase_rad"] + 2 * np.pi * F_TRUE_HZ * tau_s)
        z.append(error / spectrum.attrs["phase_uncertainty_rad"])
    z = np.array(z)
    # 300 draws: the sample std of z is known to ~4 %, its mean to ~0.06 (bounds ~3.5 sigma).
    assert abs(z.mean()) < 0.2
    assert 0.85 < z.std() < 1.15


# --- pairing ---------------------------------------------------------------------------


def test_pairing_convention_on_shuffled_probes():
    x = np.array([4e-3, 2e-3, 2e-3, 4e-3, 6e-3, 2e-3, 6e-3, 3e-3])
    y = np.array([-0.5e-3, 0.5e-3, 0.0, 0.5e-3, 0.5e-3, -0.5e-3, -1.0e-3, -0.5e-3])
    ds = xr.Dataset(
        {"liquid": (("time", "probe"), np.zeros((4, x.size)))},
        coords={"time": np.arange(4) / FS_HZ, "probe_x": ("probe", x), "probe_y": ("probe", y)},
    )
    # Same x, opposite signs; the axis probe (2) and the lone bottom probe at 3 mm (7) stay unpaired.
    assert top_bottom_pairs(ds) == [(1, 5), (3, 0), (4, 6)]
    # The wave-speed line: the most populated line with y >= 0 (the top line), sorted by x.
    assert line_stations(ds) == [1, 3, 4]


# --- symmetry and mode -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("bottom_sign", "expected", "true_phase"), [(1.0, "varicose", 0.0), (-1.0, "sinusoidal", np.pi)]
)
def test_symmetry_of_in_phase_and_antiphase_pairs(bottom_sign, expected, true_phase):
    result = pair_symmetry(jet_dataset(bottom_sign=bottom_sign, noise=0.15))
    assert result.symmetry == expected
    assert result.probe_x_m == pytest.approx(4e-3)  # the pair nearest 2 D_l = 4 mm
    assert result.phase_uncertainty_rad < 0.05
    assert abs(wrap(result.phase_rad - true_phase)) <= 4 * result.phase_uncertainty_rad
    assert result.coherence > 0.9
    assert abs(result.f_peak_hz - F_TRUE_HZ) <= result.f_resolution_hz


def test_symmetry_undetermined_in_quadrature_or_incoherent():
    rng = np.random.default_rng(3)
    t = np.arange(N_SAMPLES) / FS_HZ
    w = 2 * np.pi * F_TRUE_HZ * t

    def noise():
        return 0.05 * rng.standard_normal(t.size)

    quadrature = pair_symmetry(pair_dataset(0.5 + 0.3 * np.sin(w) + noise(), 0.5 + 0.3 * np.cos(w) + noise()))
    assert quadrature.symmetry == "undetermined"
    assert abs(abs(quadrature.phase_rad) - np.pi / 2) < 0.1
    incoherent = pair_symmetry(pair_dataset(0.5 + 2 * noise(), 0.5 + 2 * noise()))
    assert incoherent.coherence < incoherent.min_coherence
    assert incoherent.symmetry == "undetermined"


def _mode_pair(symmetric_amplitude, antisymmetric_amplitude, noise=0.05, seed=4):
    rng = np.random.default_rng(seed)
    t = np.arange(N_SAMPLES) / FS_HZ
    s = symmetric_amplitude * np.sin(2 * np.pi * F_TRUE_HZ * t)
    a = antisymmetric_amplitude * np.sin(2 * np.pi * 611.0 * t)
    top = 0.5 + s + a + noise * rng.standard_normal(t.size)
    bottom = 0.5 + s - a + noise * rng.standard_normal(t.size)
    # Expected energies: var of a sinusoid A^2/2; independent noise adds noise^2/2 to each part.
    expected_symmetric_share = (symmetric_amplitude**2 / 2 + noise**2 / 2) / (
        (symmetric_amplitude**2 + antisymmetric_amplitude**2) / 2 + noise**2
    )
    return pair_dataset(top, bottom), expected_symmetric_share


@pytest.mark.parametrize(
    ("symmetric_amplitude", "antisymmetric_amplitude", "expected"),
    [(0.2, 0.0, "pulsating"), (0.0, 0.2, "flapping"), (0.15, 0.15, "Puls./Flap.")],
)
def test_jet_mode_from_symmetric_and_antisymmetric_energy(symmetric_amplitude, antisymmetric_amplitude, expected):
    ds, expected_share = _mode_pair(symmetric_amplitude, antisymmetric_amplitude)
    result = jet_mode(ds)
    assert result.mode == expected
    # Sample variances over 8192 samples: relative error ~ sqrt(2/N) = 1.6 %, so 0.02 absolute on a share.
    assert result.symmetric_share == pytest.approx(expected_share, abs=0.02)
    assert result.symmetric_share + result.antisymmetric_share == pytest.approx(1.0)


def test_jet_mode_threshold_is_a_parameter():
    ds, expected_share = _mode_pair(0.2, 0.0)  # antisymmetric share = noise only, ~0.06
    assert 0.03 < 1 - expected_share < 0.1
    assert jet_mode(ds, min_share=0.25).mode == "pulsating"
    assert jet_mode(ds, min_share=0.03).mode == "Puls./Flap."
    with pytest.raises(ValueError, match="min_share"):
        jet_mode(ds, min_share=0.7)


# --- wave speed ------------------------------------------------------------------------


def test_wave_speed_and_wavelength_of_a_travelling_wave():
    result = wave_speed(validate_probes(jet_dataset(noise=0.15)))
    assert result.stations == (0, 1, 2, 3)  # the top line, not the antiphase bottom probes
    assert abs(result.f_hz - F_TRUE_HZ) <= result.f_resolution_hz
    true_wavelength = UC_TRUE_M_S / F_TRUE_HZ
    # u_c carries the frequency resolution (2 % here); lambda only the phase error.
    assert result.wave_speed_uncertainty_m_s < 0.05 * UC_TRUE_M_S
    assert abs(result.wave_speed_m_s - UC_TRUE_M_S) <= result.wave_speed_uncertainty_m_s
    assert result.wavelength_uncertainty_m < 0.02 * true_wavelength
    assert abs(result.wavelength_m - true_wavelength) <= 4 * result.wavelength_uncertainty_m
    # Each pair's time lag is dx / u_c (2 mm / 3.1 m/s = 0.645 ms) within the frequency resolution.
    for lag in result.time_lag_s:
        assert lag == pytest.approx(2e-3 / UC_TRUE_M_S, rel=result.f_resolution_hz / result.f_hz)


def test_wavelength_error_shrinks_with_noise():
    noisy = wave_speed(jet_dataset(noise=0.3, seed=5))
    clean = wave_speed(jet_dataset(noise=0.05, seed=5))
    assert clean.wavelength_uncertainty_m < noisy.wavelength_uncertainty_m / 3


# --- POD -------------------------------------------------------------------------------


def test_pod_of_moving_blobs_recovers_frequency_and_wavelength():
    f_hz, uc = 137.0, 1.1
    pod = snapshot_pod(blob_train_images(f_hz=f_hz, uc=uc))
    fractions = pod["energy_fraction"].values
    assert np.all(np.diff(fractions) <= 0)
    assert fractions[0] + fractions[1] > 0.8  # a travelling wave: a sine/cosine mode pair
    norms = np.sqrt((pod["spatial_mode"] ** 2).sum(("row", "col"))).values
    np.testing.assert_allclose(norms, 1.0, rtol=1e-10)
    assert abs(pod["peak_frequency"].values[0] - f_hz) <= pod.attrs["f_resolution_hz"]
    assert abs(pod["peak_frequency"].values[1] - f_hz) <= pod.attrs["f_resolution_hz"]
    true_wavelength = uc / f_hz  # 8.0 mm, 3.6 wavelengths across the 28.6 mm image
    # Stated uncertainty = wavenumber resolution 1 / width: lambda / 3.6 here.
    assert pod.attrs["wavelength_uncertainty_m"] == pytest.approx(pod.attrs["wavelength_m"] / 3.56, rel=0.05)
    assert abs(pod.attrs["wavelength_m"] - true_wavelength) <= pod.attrs["wavelength_uncertainty_m"]
    # The zero-padded peak does much better for a single wave (< 1 % in trials; a bin-only peak is off by 11 % here).
    assert pod.attrs["wavelength_m"] == pytest.approx(true_wavelength, rel=0.03)


def test_method_of_snapshots_matches_direct_svd():
    images = blob_train_images(f_hz=137.0, uc=1.1, n_frames=60, n_rows=8, n_cols=50)
    pod = snapshot_pod(images, n_modes=6)
    snapshots = images["image"].values.reshape(60, -1)
    _, singular, right = np.linalg.svd(snapshots - snapshots.mean(axis=0), full_matrices=False)
    np.testing.assert_allclose(pod["energy"].values, singular[:6] ** 2 / 60, rtol=1e-9)
    for k in range(6):  # equal up to the arbitrary SVD sign
        mode = pod["spatial_mode"].values[k].ravel()
        np.testing.assert_allclose(abs(mode @ right[k]), 1.0, rtol=1e-8)


# --- profiles --------------------------------------------------------------------------


def test_velocity_profiles_mean_and_rms():
    rng = np.random.default_rng(6)
    line_y = np.linspace(-3e-3, 3e-3, 7)
    u_mean = 20 * (1 - (line_y / 4e-3) ** 2)
    u_rms = 2 + np.abs(line_y) / 1e-3
    v_mean, v_rms = 0.5 * line_y / 3e-3, np.full(7, 1.0)
    ds = jet_dataset().assign_coords(line_y=("line_point", line_y))
    ds["u"] = (("time", "line_point"), u_mean + u_rms * rng.standard_normal((N_SAMPLES, 7)))
    ds["v"] = (("time", "line_point"), v_mean + v_rms * rng.standard_normal((N_SAMPLES, 7)))
    profiles = velocity_profiles(validate_probes(ds))
    # 4 standard errors of a sample mean (rms / sqrt(N)) and a sample std (rms / sqrt(2N)).
    for name, mean, rms in (("u", u_mean, u_rms), ("v", v_mean, v_rms)):
        assert profiles[f"{name}_mean"].attrs["units"] == "m/s"
        assert np.all(np.abs(profiles[f"{name}_mean"].values - mean) <= 4 * rms / math.sqrt(N_SAMPLES))
        assert np.all(np.abs(profiles[f"{name}_rms"].values - rms) <= 4 * rms / math.sqrt(2 * N_SAMPLES))
    assert profiles["line_y"].attrs["units"] == "m"


# --- schema ----------------------------------------------------------------------------


def _with_images(ds):
    return ds.merge(blob_train_images(f_hz=137.0, uc=1.1, n_frames=16, n_rows=4, n_cols=16))


def _nonuniform(ds):
    t = ds["time"].values.copy()
    t[100:] += 0.5 / FS_HZ
    return ds.assign_coords(time=t)


def _nan_liquid(ds):
    liquid = ds["liquid"].values.copy()
    liquid[10, 3] = np.nan
    return ds.assign(liquid=(("time", "probe"), liquid))


def _velocity_without_line_y(ds):
    zeros = np.zeros((ds.sizes["time"], 3))
    return ds.assign(u=(("time", "line_point"), zeros), v=(("time", "line_point"), zeros))


def _nan_velocity(ds):
    u = np.zeros((ds.sizes["time"], 3))
    u[5, 1] = np.nan
    return ds.assign_coords(line_y=("line_point", [0.0, 1e-3, 2e-3])).assign(
        u=(("time", "line_point"), u), v=(("time", "line_point"), np.zeros_like(u))
    )


def _image_without_pixel_size(ds):
    ds = _with_images(ds)
    ds["image"].attrs.pop("pixel_size_x_m")
    return ds


def _nonuniform_frames(ds):
    ds = _with_images(ds)
    frame_time = ds["frame_time"].values.copy()
    frame_time[-1] += 0.5 / CAMERA_FPS
    return ds.assign_coords(frame_time=("frame", frame_time))


SCHEMA_VIOLATIONS = {
    "missing liquid": (lambda ds: ds.drop_vars("liquid"), "liquid", "missing"),
    "missing probe_x": (lambda ds: ds.drop_vars("probe_x"), "probe_x", "missing"),
    "missing probe_y": (lambda ds: ds.drop_vars("probe_y"), "probe_y", "missing"),
    "missing time coordinate": (lambda ds: ds.drop_vars("time"), "time", "missing"),
    "time in milliseconds": (
        lambda ds: ds.assign_coords(time=("time", ds["time"].values * 1e3, {"units": "ms"})),
        "time",
        "seconds",
    ),
    "non-uniform sampling": (_nonuniform, "time", "non-uniform"),
    "NaN in liquid": (_nan_liquid, "liquid", "NaN"),
    "liquid above 1": (lambda ds: ds.assign(liquid=ds["liquid"] + 1.0), "liquid", "[0, 1]"),
    "liquid without probe dim": (lambda ds: ds.assign(liquid=ds["liquid"].isel(probe=0)), "liquid", "dimensions"),
    "u without line_y": (_velocity_without_line_y, "line_y", "missing"),
    "NaN in u": (_nan_velocity, "u", "NaN"),
    "image without pixel size": (_image_without_pixel_size, "image.pixel_size_x_m", "pixel size"),
    "non-uniform frames": (_nonuniform_frames, "frame_time", "non-uniform"),
}


@pytest.mark.parametrize("case", SCHEMA_VIOLATIONS)
def test_schema_violation_names_the_variable(case):
    mutate, variable, words = SCHEMA_VIOLATIONS[case]
    with pytest.raises(ProbeSchemaError) as caught:
        validate_probes(mutate(jet_dataset(n=1024)))
    assert isinstance(caught.value, ValueError)
    assert caught.value.variable == variable
    assert repr(variable) in str(caught.value) and words in str(caught.value)


def test_record_shorter_than_one_period_of_the_lowest_frequency():
    ds = jet_dataset(n=1024)  # 51.2 ms
    validate_probes(ds, min_frequency_hz=20.0)  # 50 ms period: fits
    with pytest.raises(ProbeSchemaError, match="fewer than one period") as caught:
        validate_probes(ds, min_frequency_hz=10.0)
    assert caught.value.variable == "time"


def test_valid_dataset_passes_and_is_normalised():
    ds = _with_images(jet_dataset(n=1024)).transpose("probe", "time", ...)
    out = validate_probes(ds)
    assert out["liquid"].dims == ("time", "probe")
    assert out["time"].dtype == np.float64 and out["image"].attrs["pixel_size_x_m"] == PIXEL_M


def test_analyze_without_pairs_reports_why():
    ds = jet_dataset().isel(probe=[0, 1, 2, 3])  # top line only
    result = analyze(ds)
    assert result["symmetry"] is None and result["mode"] is None
    assert any("top/bottom pair" in note for note in result["notes"])
    assert abs(result["wave_speed_m_s"] - UC_TRUE_M_S) <= result["wave_speed_uncertainty_m_s"]


# --- a verdict only where the record supports one -------------------------------------

U_GAS_M_S = 54.9  # PL4's gas: a default start-up of 3 x 40 mm / 54.9 m/s = 2.19 ms


def jet_arriving(ds, arrival_s):
    """``ds`` with the liquid absent from every probe until ``arrival_s``: a jet leaving the nozzle
    wets both probes of a pair at once, a symmetric step that outweighs any wave after it."""
    early = ds["time"].values < arrival_s
    liquid = ds["liquid"].values.copy()
    liquid[early] = 0.0
    return ds.assign(liquid=(("time", "probe"), liquid))


def test_start_up_default_is_three_convective_times_of_the_cavity():
    from sphstudy.analysis.support import CAVITY_LENGTH_M, START_UP_CONVECTIVE_TIMES, default_start_up_s
    from sphstudy.atomizer.nozzle import CAVITY_LENGTH

    assert CAVITY_LENGTH_M == CAVITY_LENGTH  # the analysis's copy of the geometry's number
    assert default_start_up_s({"U_gas_m_s": U_GAS_M_S}) == pytest.approx(START_UP_CONVECTIVE_TIMES * 0.04 / U_GAS_M_S)
    assert default_start_up_s({}) == 0.0  # an experiment's or a synthetic record: nothing to discard


def test_record_within_the_start_up_is_undetermined():
    # The demo campaign's record: 1 ms, shorter than the start-up, the jet arriving at 0.3 ms.
    ds = jet_arriving(jet_dataset(n=20, bottom_sign=-1.0), 0.3e-3)
    ds.attrs["U_gas_m_s"] = U_GAS_M_S
    result = analyze(ds)
    assert result["mode"] == "undetermined" and result["symmetry"] == "undetermined"
    assert "after the start-up" in result["undetermined_reason"]
    assert result["f_peak_hz"] is None and result["analysed_length_s"] == 0.0
    # The energy split alone calls it pulsating, from the arrival's symmetric step: what Table 3
    # reported before.  Without the discard it is still undetermined: no peak is resolved.
    assert jet_mode(ds).mode in ("pulsating", "Puls./Flap.")
    no_discard = analyze(ds, start_up_s=0.0)
    assert no_discard["mode"] == "undetermined" and no_discard["undetermined_reason"].startswith("no resolved peak")


def test_record_without_a_resolved_peak_is_undetermined():
    # 6.85 ms after no start-up: Welch's default quarter-record segment resolves 588 Hz, so the
    # 437 Hz wave falls in the first bin.
    result = analyze(jet_dataset(n=137))
    assert result["mode"] == "undetermined" and result["symmetry"] == "undetermined"
    assert result["undetermined_reason"].startswith("no resolved peak")
    assert result["peak_resolved"] is False
    assert result["mode_antisymmetric_share"] > 0.5  # the numbers stay; the verdict does not


def silenced(ds, x_m, *, level=1e-4, seed=3):
    """``ds`` with the probes at ``x_m`` left in gas: presence 0 plus round-off-sized noise."""
    out = ds.copy(deep=True)
    at = np.flatnonzero(np.isclose(out["probe_x"].values, x_m))
    noise = level * np.random.default_rng(seed).random((out.sizes["time"], at.size))
    out["liquid"][:, at] = noise
    return out


def test_probes_that_see_no_liquid_give_no_frequency():
    # A jet thinner than the probes' offset: the reference pair at 2 D_l = 4 mm stays in gas.  Its
    # spectrum is noise, and the 437 Hz wave at the other stations must not lend it a verdict.
    jet = jet_dataset(n=370, f_hz=300.0)
    heard = analyze(jet, start_up_s=0.0, segments_per_record=1)
    assert heard["peak_resolved"] is True and heard["mode"] == "flapping"  # the control: the same jet, probes in it
    silent = analyze(silenced(jet, 4e-3), start_up_s=0.0, segments_per_record=1)
    assert silent["peak_resolved"] is False and silent["f_peak_hz"] is None
    assert silent["mode"] == silent["symmetry"] == "undetermined" and silent["wave_speed_m_s"] is None
    assert "see no liquid pass" in silent["undetermined_reason"]
    assert "(4, 0.5) mm" in silent["undetermined_reason"] and "(4, -0.5) mm" in silent["undetermined_reason"]
    # One silent probe of the pair is enough; a pair that sees a small but real signal is heard.
    one = silenced(jet, 4e-3)
    one["liquid"][:, 5] = jet["liquid"][:, 5]
    reason = analyze(one, start_up_s=0.0, segments_per_record=1)["undetermined_reason"]
    assert "sees no liquid pass" in reason and "(4, 0.5) mm" in reason and "(4, -0.5) mm" not in reason
    faint = jet.copy(deep=True)
    faint["liquid"][:] = 0.1 * jet["liquid"]  # presence RMS about 0.02: above MIN_PRESENCE_RMS
    assert analyze(faint, start_up_s=0.0, segments_per_record=1)["mode"] == "flapping"


def test_record_with_too_few_periods_is_undetermined():
    # One segment over 6.85 ms resolves the 437 Hz peak (146 Hz bins, 3 steps above 0 Hz), but
    # the record holds 3 periods of it: fewer than MIN_PERIODS = 4.
    ds = jet_dataset(n=137)
    result = analyze(ds, nperseg=137)
    assert result["peak_resolved"] is True
    assert result["mode"] == "undetermined" and "3 periods" in result["undetermined_reason"]
    assert analyze(ds, nperseg=137, min_periods=2.5)["mode"] == "flapping"  # the threshold decides


def test_one_segment_resolves_what_four_cannot():
    # A 20 ms study record after its start-up: 18.5 ms of a 300 Hz flapping wave.  A quarter-record
    # Welch segment gives 216 Hz bins (300 Hz within 2 of them: not resolved); one FFT over the
    # record, the paper's way, gives 54 Hz bins and 5.5 periods.
    ds = jet_dataset(n=370, f_hz=300.0)
    four = analyze(ds, start_up_s=0.0, segments_per_record=4)
    assert four == analyze(ds, start_up_s=0.0)  # 4 is the default
    assert four["peak_resolved"] is False and four["mode"] == "undetermined"
    one = analyze(ds, start_up_s=0.0, segments_per_record=1)
    assert one["f_resolution_hz"] == pytest.approx(FS_HZ / 370)
    assert abs(one["f_peak_hz"] - 300.0) <= one["f_resolution_hz"]
    assert one["mode"] == "flapping" and one["symmetry"] == "sinusoidal"
    assert one["coherence"] is None  # one segment: a coherence of 1 by construction says nothing
    # The segment is cut from what the start-up leaves, not from the whole record.
    late = analyze(ds, start_up_s=370 / 2 / FS_HZ, segments_per_record=1)
    assert late["f_resolution_hz"] == pytest.approx(FS_HZ / 185)
    # The camera's frames follow the same rule: 22 frames at 1200 Hz over the 18.5 ms.
    filmed = ds.merge(blob_train_images(f_hz=300.0, uc=3.0, n_frames=22, n_rows=8, n_cols=60))
    assert analyze(filmed, start_up_s=0.0)["pod_f_resolution_hz"] == pytest.approx(CAMERA_FPS / 5)
    pod = analyze(filmed, start_up_s=0.0, segments_per_record=1)
    assert pod["pod_f_resolution_hz"] == pytest.approx(CAMERA_FPS / 22)
    assert abs(pod["pod_f_hz"] - 300.0) <= pod["pod_f_resolution_hz"]


@pytest.mark.parametrize("kwargs, message", [
    (dict(segments_per_record=0), "segments_per_record must be a whole number >= 1"),
    (dict(segments_per_record=1.5), "segments_per_record must be a whole number >= 1"),
    (dict(segments_per_record=2, nperseg=64), "not both"),
])
def test_bad_segments_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        analyze(jet_dataset(n=370), **kwargs)


def test_record_long_enough_after_the_start_up_gives_the_mode():
    # 0.41 s of a flapping jet that arrives at 2 ms: the symmetric step of its arrival lies in
    # the discarded start-up (2.19 ms), and the rest holds 180 periods of 437 Hz.
    ds = jet_arriving(jet_dataset(bottom_sign=-1.0), 2e-3)
    ds.attrs["U_gas_m_s"] = U_GAS_M_S
    result = analyze(ds)
    assert result["start_up_s"] == pytest.approx(3 * 0.04 / U_GAS_M_S)
    assert result["analysed_length_s"] == pytest.approx(N_SAMPLES / FS_HZ - result["start_up_s"], abs=1 / FS_HZ)
    assert result["undetermined_reason"] is None
    assert result["mode"] == "flapping" and result["symmetry"] == "sinusoidal"
    assert abs(result["f_peak_hz"] - F_TRUE_HZ) <= result["f_resolution_hz"]
    # The discard is what makes it so: a short record with the arrival inside it is dominated by the
    # symmetric step (share > 0.25: pulsating is called present).
    short = jet_arriving(jet_dataset(bottom_sign=-1.0, n=2000), 10e-3)  # 100 ms, arrival at 10 ms
    assert analyze(short, start_up_s=0.0)["mode_symmetric_share"] > 0.25
    assert analyze(short, start_up_s=10e-3)["mode"] == "flapping"


def test_negative_start_up_is_refused():
    with pytest.raises(ValueError, match="start_up_s"):
        analyze(jet_dataset(n=1024), start_up_s=-1e-3)


# --- command line ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def probe_file(tmp_path_factory):
    """A complete probe file: flapping jet, LDA line, camera images of the same wave."""
    rng = np.random.default_rng(7)
    ds = jet_dataset(noise=0.1)
    line_y = np.linspace(-2e-3, 2e-3, 5)
    ds = ds.assign_coords(line_y=("line_point", line_y))
    ds["u"] = (("time", "line_point"), 15 + rng.standard_normal((N_SAMPLES, 5)))
    ds["v"] = (("time", "line_point"), rng.standard_normal((N_SAMPLES, 5)))
    ds = ds.merge(blob_train_images(f_hz=F_TRUE_HZ, uc=UC_TRUE_M_S, n_frames=120, n_rows=16, n_cols=128))
    path = tmp_path_factory.mktemp("probes") / "probes.nc"
    ds.to_netcdf(path)
    return path


def test_cli_json_and_plots(probe_file, tmp_path, capsys):
    plots = tmp_path / "plots"
    assert main([str(probe_file), "--json", "--plots", str(plots)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert abs(result["f_peak_hz"] - F_TRUE_HZ) <= result["f_resolution_hz"]
    assert result["symmetry"] == "sinusoidal" and result["mode"] == "flapping"
    assert abs(wrap(result["phase_rad"] - np.pi)) <= 4 * result["phase_uncertainty_rad"]
    assert abs(result["wave_speed_m_s"] - UC_TRUE_M_S) <= result["wave_speed_uncertainty_m_s"]
    assert abs(result["wavelength_m"] - UC_TRUE_M_S / F_TRUE_HZ) <= 4 * result["wavelength_uncertainty_m"]
    assert abs(result["pod_f_hz"] - F_TRUE_HZ) <= result["pod_f_resolution_hz"]
    assert abs(result["pod_wavelength_m"] - UC_TRUE_M_S / F_TRUE_HZ) <= result["pod_wavelength_uncertainty_m"]
    assert result["profiles"]["u_mean_m_s"] == pytest.approx([15.0] * 5, abs=0.05)
    written = sorted(p.name for p in plots.iterdir())
    assert written == ["frames.png", "pod_modes.png", "profiles.png", "spectrum.png"]
    for name in written:
        assert (plots / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_pod_plot_shows_the_summarys_frequency(probe_file, tmp_path, capsys, monkeypatch):
    """With --segments 1 the POD's spectra span the whole record: the plot's modes must carry the
    frequency and resolution the summary prints, not those of the images' default segments."""
    import sphstudy.analysis.plots as plots_module

    drawn = {}
    draw = plots_module.plot_pod

    def draw_and_keep(pod, path, **kwargs):
        drawn["pod"] = pod
        return draw(pod, path, **kwargs)

    monkeypatch.setattr(plots_module, "plot_pod", draw_and_keep)
    assert main([str(probe_file), "--json", "--segments", "1", "--plots", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert drawn["pod"].attrs["f_resolution_hz"] == pytest.approx(result["pod_f_resolution_hz"])
    assert drawn["pod"]["peak_frequency"].values[0] == pytest.approx(result["pod_f_hz"])
    default = snapshot_pod(xr.open_dataset(probe_file))
    assert default.attrs["f_resolution_hz"] > 1.5 * result["pod_f_resolution_hz"]  # the two segmentations differ


def test_cli_table(probe_file, capsys):
    assert main([str(probe_file)]) == 0
    out = capsys.readouterr().out
    keys = {line.split()[0] for line in out.splitlines()}
    required = ("f_peak_hz", "f_resolution_hz", "phase_rad", "symmetry", "mode", "wave_speed_m_s", "wavelength_m")
    assert set(required) | {"pod_f_hz"} <= keys
    assert "sinusoidal" in out and "flapping" in out


def test_cli_table_says_when_its_peak_does_not_count(tmp_path, capsys):
    # The 300 Hz jet over 18.5 ms in four Welch segments: its "peak" is within 2 bins of 0 Hz, so the
    # mode is undetermined; the table must say so beside the frequency it prints, and why.
    path = tmp_path / "short.nc"
    jet_dataset(n=370, f_hz=300.0).to_netcdf(path)
    table = {}
    for segments, expected in (("4", "False"), ("1", "True")):  # the control: one FFT resolves it
        assert main([str(path), "--segments", segments]) == 0
        table[segments] = dict(line.split(None, 1) for line in capsys.readouterr().out.splitlines())
        assert table[segments]["peak_resolved"].strip() == expected
    assert table["4"]["undetermined_reason"].startswith("no resolved peak")
    assert table["4"]["mode"].strip() == "undetermined" and table["1"]["undetermined_reason"].strip() == "n/a"


def test_cli_single_segment_gives_null_not_nan(probe_file, capsys):
    assert main([str(probe_file), "--json", "--nperseg", str(N_SAMPLES)]) == 0
    result = json.loads(capsys.readouterr().out)  # strict JSON: NaN would not be emitted
    assert result["coherence"] is None and result["phase_uncertainty_rad"] is None
    assert result["f_resolution_hz"] == pytest.approx(FS_HZ / N_SAMPLES)


def _write_text(path):
    path.write_text("not a netCDF file\n")
    return path


def _write_nan_file(path):
    _nan_liquid(jet_dataset(n=1024)).to_netcdf(path)
    return path


def _write_short_file(path):
    jet_dataset(n=1024).to_netcdf(path)  # 51 ms: shorter than one period of 5 Hz
    return path


@pytest.mark.parametrize(
    ("make_file", "extra", "message"),
    [
        (lambda p: p / "absent.nc", [], "not found"),
        (lambda p: _write_text(p / "text.nc"), [], "cannot read"),
        (lambda p: _write_nan_file(p / "nan.nc"), [], "'liquid'"),
        (lambda p: _write_nan_file(p / "nan.nc"), ["--nperseg", "many"], "invalid int"),
        (lambda p: _write_short_file(p / "short.nc"), ["--fmin", "5"], "'time'"),
    ],
)
def test_cli_bad_input_exits_2_with_a_message(tmp_path, capsys, make_file, extra, message):
    path = make_file(tmp_path)
    assert main([str(path), *extra]) == 2
    captured = capsys.readouterr()
    assert message in captured.err
    assert "Traceback" not in captured.err and captured.out == ""
    assert captured.err.startswith("usage: sphstudy analyze") or captured.err.startswith("sphstudy analyze: error:")


def test_jet_widths_on_the_lda_line_are_those_of_the_profile_drawn():
    """Fig. 6's "their width": two Gaussian jets of known full width at half maximum
    (2 sqrt(2 ln 2) sigma) on the LDA line's 0.125 mm points, the upper wider than the lower.
    Linear interpolation between points errs by h^2 u'' / (8 u') at the half-maximum, 0.3 % of
    sigma here (0.13 and 0.22 % of the widths measured), so they must come back to 0.5 %; the
    peak is the line's point nearest the centre (within half a step, 0.0625 mm, 0.1 % below the
    Gaussian's top). A third profile whose jets merge above half the peak on the axis (the
    control) has no inner edge and no width."""
    y = np.linspace(-5e-3, 5e-3, 81)
    sigma_upper, sigma_lower, centre = 0.7e-3, 0.5e-3, 1.9e-3
    fwhm = 2.0 * np.sqrt(2.0 * np.log(2.0))
    u = 80.0 * np.exp(-0.5 * ((y - centre) / sigma_upper) ** 2) + 60.0 * np.exp(-0.5 * ((y + centre) / sigma_lower) ** 2)

    def profiles(u_mean):
        zero = np.zeros_like(y)
        return xr.Dataset({name: ("line_y", values) for name, values in
                           (("u_mean", u_mean), ("u_rms", zero), ("v_mean", zero), ("v_rms", zero))},
                          coords={"line_y": y})

    stats = profile_statistics(profiles(u))
    assert stats["jet_upper_u_peak_m_s"] == pytest.approx(80.0, rel=0.002)
    assert stats["jet_lower_u_peak_at_y_m"] == pytest.approx(-centre, abs=0.07e-3)
    assert stats["jet_upper_fwhm_m"] == pytest.approx(fwhm * sigma_upper, rel=0.005)
    assert stats["jet_lower_fwhm_m"] == pytest.approx(fwhm * sigma_lower, rel=0.005)
    assert stats["jet_lower_half_max_inner_y_m"] == pytest.approx(-centre + 0.5 * fwhm * sigma_lower, rel=0.005)
    assert stats["jet_upper_half_max_outer_y_m"] == pytest.approx(centre + 0.5 * fwhm * sigma_upper, rel=0.005)

    merged = profile_statistics(profiles(u + 60.0 * np.exp(-0.5 * (y / 1.5e-3) ** 2)))
    assert merged["jet_upper_half_max_inner_y_m"] is None and merged["jet_upper_fwhm_m"] is None
    assert merged["jet_upper_half_max_outer_y_m"] is not None

    one_side = profiles(u).isel(line_y=slice(41, None))  # y > 0 only: no lower jet to measure
    assert profile_statistics(one_side)["jet_lower_fwhm_m"] is None
    assert profile_statistics(one_side)["jet_upper_fwhm_m"] == pytest.approx(fwhm * sigma_upper, rel=0.005)



def test_jet_direction_on_the_lda_line_is_that_of_the_profile_drawn():
    """The angle nozzle's jets cross the LDA line obliquely: two Gaussian jets of peak speed 90
    and 70 m/s flowing 30 degrees towards the axis (v < 0 above it, v > 0 below) must read a
    speed peak at their centres (within half a step of the line, 0.1 % below the Gaussian's top,
    as the widths' test) and an angle of 30 degrees on both sides (the ratio v / u is the same at
    every point but for the other jet's tail, 2e-9 of the peak there: to 1e-6 degrees); their u
    alone peaks at cos 30 of the speed. The controls: jets parallel to the axis read 0 degrees,
    and a jet turned away from the axis a negative angle."""
    y = np.linspace(-5e-3, 5e-3, 81)
    centre, sigma = 1.9e-3, 0.6e-3
    upper, lower = 90.0 * np.exp(-0.5 * ((y - centre) / sigma) ** 2), 70.0 * np.exp(-0.5 * ((y + centre) / sigma) ** 2)
    alpha = np.radians(30.0)

    def stats(u, v):
        zero = np.zeros_like(y)
        return profile_statistics(xr.Dataset({name: ("line_y", values) for name, values in
                                              (("u_mean", u), ("u_rms", zero), ("v_mean", v), ("v_rms", zero))},
                                             coords={"line_y": y}))

    inclined = stats((upper + lower) * np.cos(alpha), (lower - upper) * np.sin(alpha))
    assert inclined["jet_upper_speed_peak_m_s"] == pytest.approx(90.0, rel=0.002)
    assert inclined["jet_lower_speed_peak_m_s"] == pytest.approx(70.0, rel=0.002)
    assert inclined["jet_lower_speed_peak_at_y_m"] == pytest.approx(-centre, abs=0.07e-3)
    assert inclined["jet_upper_angle_towards_axis_deg"] == pytest.approx(30.0, abs=1e-6)
    assert inclined["jet_lower_angle_towards_axis_deg"] == pytest.approx(30.0, abs=1e-6)
    assert inclined["jet_upper_u_peak_m_s"] == pytest.approx(90.0 * np.cos(alpha), rel=0.002)

    parallel = stats(upper + lower, np.zeros_like(y))
    assert parallel["jet_upper_angle_towards_axis_deg"] == 0.0 == parallel["jet_lower_angle_towards_axis_deg"]
    away = stats((upper + lower) * np.cos(alpha), (upper - lower) * np.sin(alpha))
    assert away["jet_upper_angle_towards_axis_deg"] == pytest.approx(-30.0, abs=1e-6)


def test_cli_on_a_gas_only_run_gives_its_jets_and_draws_no_spectrum(tmp_path, capsys):
    """A gas-only run (PG6's kind: probes that never see liquid, no images, the LDA line) is
    analysed for what it has: two Gaussian jets of known width on the line, steady after the
    start-up, with noise of 1 m/s RMS; its table gives their peak and width (to 0.5 %, as
    the widths' own test; the noise averages to 0.05 m/s over 370 samples), a note says why there
    is no frequency, and --plots draws the profiles but no spectrum (a spectrum of a constant
    raised an error before)."""
    rng = np.random.default_rng(11)
    t = np.arange(401) / FS_HZ
    y = np.linspace(-5e-3, 5e-3, 81)
    sigma, fwhm = 0.7e-3, 2.0 * np.sqrt(2.0 * np.log(2.0)) * 0.7e-3
    jets = 80.0 * (np.exp(-0.5 * ((y - 1.9e-3) / sigma) ** 2) + np.exp(-0.5 * ((y + 1.9e-3) / sigma) ** 2))
    u = np.where(t[:, None] < 1e-3, 0.0, jets[None, :]) + rng.standard_normal((t.size, y.size))
    xr.Dataset(
        {"liquid": (("time", "probe"), np.zeros((t.size, 2))),
         "u": (("time", "line_point"), u), "v": (("time", "line_point"), rng.standard_normal((t.size, y.size)))},
        coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", [4e-3, 4e-3], {"units": "m"}),
                "probe_y": ("probe", [1e-3, -1e-3], {"units": "m"}), "line_y": ("line_point", y, {"units": "m"})},
        attrs={"case": "PG6", "liquid": "none (gas only)", "U_gas_m_s": 81.9},
    ).to_netcdf(tmp_path / "PG6.nc")
    plots = tmp_path / "plots"
    assert main([str(tmp_path / "PG6.nc"), "--plots", str(plots)]) == 0
    table = dict(line.split(None, 1) for line in capsys.readouterr().out.splitlines() if line.strip())
    assert float(table["jet_upper_u_peak_m_s"]) == pytest.approx(80.0, rel=0.005)
    assert float(table["jet_upper_fwhm_m"]) == pytest.approx(fwhm, rel=0.005)
    assert float(table["jet_lower_fwhm_m"]) == pytest.approx(fwhm, rel=0.005)
    assert table["mode"] == "undetermined"
    assert sorted(p.name for p in plots.iterdir()) == ["profiles.png"]
    assert main([str(tmp_path / "PG6.nc"), "--json"]) == 0
    notes = json.loads(capsys.readouterr().out)["notes"]
    assert any(note.startswith("gas-only run") for note in notes), notes
