"""Known-answer tests of the gas-quality measures (sphstudy.atomizer.gas_quality) and of their
place in the campaign's per-case summary.

The synthetic run file carries, on the LDA line, a 1/7-power-like mean profile whose peak is a
chosen fraction of the slot profile's 8/7 U_g, plus sinusoidal fluctuations of chosen RMS in the
co-flow band (4-5 mm from the axis); its particle count and mass records change by chosen
amounts.  The measures must give those numbers back.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphstudy.atomizer.gas_quality import SLOT_PEAK_OVER_BULK, gas_quality
from sphstudy.cases.table import CASES

FS_HZ = 20e3
T_END_S = 20e-3
F_NOISE_HZ = 2e3  # 10 samples a period
SIGMA_U, SIGMA_V = 2.0, 3.0  # m/s, RMS of the co-flow fluctuations
PEAK_FRACTION = 0.96  # peak of the mean u over 8/7 U_g
N_START, N_GROWTH = 10_000, 0.004  # particle count and its rise over the record
WORKFLOW_SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"


def run_file(path: Path, case: str) -> Path:
    U_g = CASES[case].U_gas
    t = np.arange(round(T_END_S * FS_HZ) + 1) / FS_HZ
    y = np.linspace(-6e-3, 6e-3, 49)  # 0.25 mm apart: five points in each co-flow band
    band = (np.abs(y) >= 4e-3) & (np.abs(y) <= 5e-3)
    phase = np.random.default_rng(3).uniform(0, 2 * np.pi, y.size)
    wave = np.sqrt(2) * np.sin(2 * np.pi * F_NOISE_HZ * t[:, None] + phase[None, :])
    mean_u = PEAK_FRACTION * SLOT_PEAK_OVER_BULK * U_g * np.exp(-((np.abs(y) - 1.5e-3) / 1e-3) ** 2)
    u = mean_u[None, :] + np.where(band, SIGMA_U, 0.0) * wave
    v = np.where(band, SIGMA_V, 0.0) * np.roll(wave, 3, axis=0)
    n = np.round(N_START * (1 + N_GROWTH * t / T_END_S)).astype(np.int64)
    mass_in = np.stack([2e-3 * t, 0 * t], axis=1)  # kg/m by phase (gas, liquid)
    mass_out = np.stack([1e-3 * t, 0 * t], axis=1)
    mass_inside = np.stack([1e-5 + 1e-3 * t, 1e-4 + 0 * t], axis=1)
    xr.Dataset(
        {"liquid": (("time", "probe"), np.zeros((t.size, 2))),
         "u": (("time", "line_point"), u), "v": (("time", "line_point"), v),
         "n_particles": ("time", n),
         "mass_in": (("time", "phase"), mass_in), "mass_out": (("time", "phase"), mass_out),
         "mass_inside": (("time", "phase"), mass_inside)},
        coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", [4e-3, 4e-3]),
                "probe_y": ("probe", [1e-3, -1e-3]), "line_y": ("line_point", y)},
        attrs={"case": case, "U_gas_m_s": U_g, "p_back_pa": 8e3, "preset": "synthetic", "scheme": "quiet"},
    ).to_netcdf(path / f"{case}.nc")
    return path / f"{case}.nc"


def test_gas_quality_gives_back_the_constructed_noise_peak_and_count(tmp_path):
    run_file(tmp_path, "PG6")
    U_g = CASES["PG6"].U_gas
    record = gas_quality(tmp_path, "PG6", t_from=1e-3)
    # The window, 1-20 ms, holds 38 periods of the 2 kHz fluctuation and one sample more: the
    # variance of a sinusoid over it is off by at most 1 in 380 samples.
    assert record["coflow_rms_u_over_Ug"] == pytest.approx(SIGMA_U / U_g, rel=3e-3)
    assert record["coflow_rms_v_over_Ug"] == pytest.approx(SIGMA_V / U_g, rel=3e-3)
    assert record["coflow_rms_uv_over_Ug"] == pytest.approx(np.hypot(SIGMA_U, SIGMA_V) / U_g, rel=3e-3)
    # The fluctuations are zero-mean over whole periods: the mean profile's peak is what was built.
    assert record["lda_mean_u_peak_over_slot_peak"] == pytest.approx(PEAK_FRACTION, rel=1e-3)
    assert record["particles_change_in_window"] == pytest.approx(N_GROWTH * 19 / 20, rel=2e-2)  # counts are whole
    assert record["mass_in_kg_per_m"] == pytest.approx(2e-3 * 19e-3)
    assert record["mass_out_kg_per_m"] == pytest.approx(1e-3 * 19e-3)


def test_gas_quality_refuses_a_window_past_the_record(tmp_path):
    run_file(tmp_path, "PG6")
    with pytest.raises(ValueError, match="fewer than 2 samples"):
        gas_quality(tmp_path, "PG6", t_from=25e-3)


def load_analyse_case():
    spec = importlib.util.spec_from_file_location("analyse_case", WORKFLOW_SCRIPTS / "analyse_case.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_campaign_summary_carries_the_gas_quality_after_the_start_up(tmp_path):
    probes = run_file(tmp_path, "PG6")
    record = tmp_path / "PG6.json"
    record.write_text("{}")
    summary = load_analyse_case().summarise(str(probes), str(record), "PG6")
    json.dumps(summary, allow_nan=False)  # what the rule writes
    gas = summary["gas_quality"]
    start_up = 3 * 0.04 / CASES["PG6"].U_gas  # the analysis's start-up: 1.47 ms
    assert gas["t_from_s"] == pytest.approx(start_up)
    assert gas["coflow_rms_uv_over_Ug"] == pytest.approx(np.hypot(SIGMA_U, SIGMA_V) / CASES["PG6"].U_gas, rel=3e-3)


def test_campaign_summary_says_why_a_record_has_no_gas_quality(tmp_path):
    probes = run_file(tmp_path, "PG6")
    with xr.open_dataset(probes) as ds:  # a smoke-length record: 0.2 ms, all start-up
        short = ds.isel(time=slice(0, 5)).load()
    probes.unlink()
    short.to_netcdf(probes)
    record = tmp_path / "PG6.json"
    record.write_text("{}")
    summary = load_analyse_case().summarise(str(probes), str(record), "PG6")
    assert summary["gas_quality"] is None
    assert any(note.startswith("no gas quality: ") for note in summary["notes"]), summary["notes"]


def test_campaign_summary_profiles_leave_out_the_start_up(tmp_path):
    """Fig. 6 is averaged after the start-up has left: gas at rest on the LDA line for the first
    1.47 ms (the analysis's start-up, 7 % of the record), then the built profile. The summary's
    mean profile must peak at the built peak (the fluctuations average out over whole periods,
    as in the gas-quality test: 1e-3); over the whole record it would be 7 % low (the control)."""
    probes = run_file(tmp_path, "PG6")
    start_up = 3 * 0.04 / CASES["PG6"].U_gas
    with xr.open_dataset(probes) as ds:
        record = ds.load()
    at_rest = record["time"] < start_up
    record["u"] = record["u"].where(~at_rest, 0.0)
    probes.unlink()
    record.to_netcdf(probes)
    (tmp_path / "PG6.json").write_text("{}")
    summary = load_analyse_case().summarise(str(probes), str(tmp_path / "PG6.json"), "PG6")
    built_peak = PEAK_FRACTION * SLOT_PEAK_OVER_BULK * CASES["PG6"].U_gas
    assert summary["profiles"]["t_from_s"] == pytest.approx(start_up)
    assert max(summary["profiles"]["u_mean_m_s"]) == pytest.approx(built_peak, rel=1e-3)
    assert summary["profile_statistics"]["jet_upper_u_peak_m_s"] == pytest.approx(built_peak, rel=1e-3)
    whole_record = float(record["u"].mean("time").max())
    assert whole_record < 0.95 * built_peak  # what the summary gave before it left the start-up out
