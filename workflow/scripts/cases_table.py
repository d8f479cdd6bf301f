"""One line per case: its mode, frequency, wave, profile extrema and cost (called by rule cases_csv)."""

import csv
import json
import sys
from pathlib import Path

COLUMNS = ("case", "nozzle", "liquid", "mdot_gas_kg_h", "U_gas_m_s", "mode_this_run", "f_peak_hz",
           "f_resolution_hz", "wave_speed_m_s", "wavelength_m", "u_mean_max_m_s", "u_rms_max_m_s",
           "record_length_s", "wall_time_s", "steps", "n_particles", "notes")


def case_row(summary: dict) -> dict:
    stats = summary["profile_statistics"] or {}
    run = summary["run"]
    return {
        "case": summary["case"],
        "nozzle": summary["nozzle"],
        "liquid": summary["liquid"] or "gas only",
        "mdot_gas_kg_h": summary["mdot_gas_kg_h"],
        "U_gas_m_s": summary["U_gas_m_s"],
        "mode_this_run": summary["mode_table3"],
        "f_peak_hz": summary["f_peak_hz"],
        "f_resolution_hz": summary["f_resolution_hz"],
        "wave_speed_m_s": summary["wave_speed_m_s"],
        "wavelength_m": summary["wavelength_m"],
        "u_mean_max_m_s": stats.get("u_mean_max_m_s"),
        "u_rms_max_m_s": stats.get("u_rms_max_m_s"),
        "record_length_s": summary["record_length_s"],
        "wall_time_s": run["wall_time_s"],
        "steps": run["steps"],
        "n_particles": run["n_particles"],
        "notes": "; ".join(summary["notes"]),
    }


def write_html(rows: list[dict], columns, path: str, title: str) -> None:
    """The table as a small HTML page: the report shows HTML inline, a CSV only as a download."""
    import pandas as pd

    frame = pd.DataFrame(rows, columns=list(columns)).astype(object)
    table = frame.where(frame.notna(), "").to_html(index=False, border=0)  # empty, not "None"
    style = ("body{font-family:sans-serif;font-size:13px} table{border-collapse:collapse} "
             "th,td{padding:3px 8px;border-bottom:1px solid #ddd;text-align:left} th{background:#f0f0f0}")
    with open(path, "w") as handle:
        handle.write(f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title>"
                     f"<style>{style}</style></head><body><h3>{title}</h3>{table}</body></html>\n")


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    rows = [case_row(json.loads(Path(path).read_text())) for path in snakemake.input.summaries]
    with open(snakemake.output.table, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows({key: "" if row[key] is None else row[key] for key in COLUMNS} for row in rows)
    write_html(rows, COLUMNS, snakemake.output.html, f"Every case, preset {snakemake.config['preset']}")
