"""One line per case: its mode, frequency, wave, profile extrema and cost (called by rule cases_csv)."""

import csv
import json
import sys
from pathlib import Path

from sphstudy.report_tables import write_html_table

COLUMNS = ("case", "nozzle", "liquid", "mdot_gas_kg_h", "U_gas_m_s", "mode_this_run", "symmetry", "probe_source",
           "mode_symmetric_share", "f_peak_hz", "f_resolution_hz", "f_peak_over_next", "wave_speed_m_s", "wavelength_m", "liquid_speed_2Dl_m_s", "dimotakis_speed_m_s", "pod_f_hz", "core_length_median_D_l", "u_mean_max_m_s", "u_rms_max_m_s",
           "jet_upper_fwhm_m", "jet_lower_fwhm_m", "jet_upper_angle_towards_axis_deg", "jet_lower_angle_towards_axis_deg",
           "coflow_rms_uv_over_Ug", "lda_mean_u_peak_over_slot_peak", "particles_change_in_window",
           "record_length_s", "analysed_length_s", "wall_time_s", "steps", "n_particles", "notes")


def speed_at(summary: dict, x_m: float) -> float | None:
    """The summary's mass-conservation liquid speed (m/s) at its station nearest ``x_m``, or None."""
    stations, speeds = summary.get("liquid_speed_station_x_m"), summary.get("liquid_speed_m_s")
    if not stations or not speeds:
        return None
    return speeds[min(range(len(stations)), key=lambda k: abs(stations[k] - x_m))]


def case_row(summary: dict) -> dict:
    stats = summary["profile_statistics"] or {}
    gas = summary.get("gas_quality") or {}
    run = summary["run"]
    return {
        "case": summary["case"],
        "nozzle": summary["nozzle"],
        "liquid": summary["liquid"] or "gas only",
        "mdot_gas_kg_h": summary["mdot_gas_kg_h"],
        "U_gas_m_s": summary["U_gas_m_s"],
        "mode_this_run": summary["mode_table3"],
        "symmetry": summary["symmetry"],
        "probe_source": summary.get("probe_source"),
        "mode_symmetric_share": summary["mode_symmetric_share"],
        "f_peak_hz": summary["f_peak_hz"],
        "f_resolution_hz": summary["f_resolution_hz"],
        "f_peak_over_next": summary.get("f_peak_over_next"),
        "wave_speed_m_s": summary["wave_speed_m_s"],
        "wavelength_m": summary["wavelength_m"],
        "liquid_speed_2Dl_m_s": speed_at(summary, 2 * 2e-3),
        "dimotakis_speed_m_s": summary.get("dimotakis_speed_m_s"),
        "pod_f_hz": summary["pod_f_hz"],
        "core_length_median_D_l": summary.get("core_length_median_D_l"),
        "u_mean_max_m_s": stats.get("u_mean_max_m_s"),
        "u_rms_max_m_s": stats.get("u_rms_max_m_s"),
        "jet_upper_fwhm_m": stats.get("jet_upper_fwhm_m"),
        "jet_lower_fwhm_m": stats.get("jet_lower_fwhm_m"),
        "jet_upper_angle_towards_axis_deg": stats.get("jet_upper_angle_towards_axis_deg"),
        "jet_lower_angle_towards_axis_deg": stats.get("jet_lower_angle_towards_axis_deg"),
        **{key: gas.get(key) for key in ("coflow_rms_uv_over_Ug", "lda_mean_u_peak_over_slot_peak",
                                         "particles_change_in_window")},
        "record_length_s": summary["record_length_s"],
        "analysed_length_s": summary["analysed_length_s"],
        "wall_time_s": run["wall_time_s"],
        "steps": run["steps"],
        "n_particles": run["n_particles"],
        "notes": "; ".join(summary["notes"]),
    }


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    rows = [case_row(json.loads(Path(path).read_text())) for path in snakemake.input.summaries]
    with open(snakemake.output.table, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows({key: "" if row[key] is None else row[key] for key in COLUMNS} for row in rows)
    write_html_table(rows, COLUMNS, snakemake.output.html, f"Every case, preset {snakemake.config['preset']}")
