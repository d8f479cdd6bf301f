"""Summaries of the study's variant runs (resolution, scheme) and one table comparing them.

    python results/study/variants/summarise.py            # every results/study/variants/*/CASE.nc

Each run folder holds what `sphstudy run` wrote (CASE.nc, CASE.json, CASE.png; the .nc is not
committed). This writes FOLDER/summary.json with the campaign's own per-case analysis
(workflow/scripts/analyse_case.py, the same code as rule analyse_case) and variants.csv beside
this script: one line per run with its spacing, scheme, cost and the quantities of Table 3 and
Figs. 7-8. A folder whose probe file is gone (a clone holds only the committed summaries) keeps
its line, rebuilt from its summary.json.
"""

import csv
import json
import sys
from pathlib import Path

import xarray as xr

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "workflow" / "scripts"))
from analyse_case import summarise  # noqa: E402

from sphstudy.analysis import analyze  # noqa: E402
from sphstudy.atomizer.gas_quality import gas_quality  # noqa: E402

COLUMNS = ("run", "case", "scheme", "riemann_dissipation", "dx_mm", "t_end_ms", "analysed_ms", "mode_table3", "mode_experiment",
           "mode_paper_simulation", "symmetry", "f_peak_hz", "f_resolution_hz", "mode_symmetric_share",
           "one_segment_f_peak_hz", "one_segment_f_resolution_hz", "one_segment_symmetry", "one_segment_mode",
           "wave_speed_m_s", "wavelength_mm", "one_segment_wave_speed_m_s", "one_segment_wavelength_mm",
           "pod_f_hz", "core_length_median_D_l", "core_length_p10_D_l", "core_length_p90_D_l",
           "coflow_rms_uv_over_Ug", "lda_mean_u_peak_over_slot_peak", "particles", "steps", "wall_min",
           "particle_steps_per_s", "status")


def row(folder: Path, summary: dict, scheme: str, riemann: float) -> dict:
    record = summary["run"]["record"]
    d_l = 2e-3
    def mm(v):
        return None if v is None else round(1e3 * v, 3)
    def in_d(v):
        return None if v is None else round(v / d_l, 2)
    return {
        "run": folder.name, "case": summary["case"],
        "scheme": scheme, "riemann_dissipation": riemann,
        "dx_mm": mm(summary["run"]["dx_m"]), "t_end_ms": mm(summary["run"]["t_end_s"]),
        "analysed_ms": mm(summary["analysed_length_s"]), "mode_table3": summary["mode_table3"],
        "mode_experiment": summary["mode_experiment"], "mode_paper_simulation": summary["mode_paper_simulation"],
        "symmetry": summary["symmetry"], "f_peak_hz": summary["f_peak_hz"], "f_resolution_hz": summary["f_resolution_hz"],
        "mode_symmetric_share": summary["mode_symmetric_share"],
        **{f"one_segment_{k}": summary["one_segment"][k] for k in ("f_peak_hz", "f_resolution_hz", "symmetry", "mode")},
        "wave_speed_m_s": summary["wave_speed_m_s"], "wavelength_mm": mm(summary["wavelength_m"]),
        "one_segment_wave_speed_m_s": summary["one_segment"]["wave_speed_m_s"],
        "one_segment_wavelength_mm": mm(summary["one_segment"]["wavelength_m"]),
        "pod_f_hz": summary["pod_f_hz"], "core_length_median_D_l": summary["core_length_median_D_l"],
        "core_length_p10_D_l": in_d(summary["core_length_p10_m"]), "core_length_p90_D_l": in_d(summary["core_length_p90_m"]),
        "coflow_rms_uv_over_Ug": round(summary["gas_quality"]["coflow_rms_uv_over_Ug"], 4),
        "lda_mean_u_peak_over_slot_peak": round(summary["gas_quality"]["lda_mean_u_peak_over_slot_peak"], 3),
        "particles": summary["run"]["n_particles"], "steps": summary["run"]["steps"],
        "wall_min": None if summary["run"]["wall_time_s"] is None else round(summary["run"]["wall_time_s"] / 60, 1),
        "particle_steps_per_s": record.get("particle_steps_per_s"), "status": "complete",
    }


def main() -> int:
    rows = []
    analysed = set()
    for probes in sorted(HERE.glob("*/*.nc")):
        if probes.name.endswith(("_particles.nc", ".partial.nc")):
            continue
        folder, case = probes.parent, probes.stem
        summary = summarise(str(probes), str(folder / f"{case}.json"), case)
        with xr.open_dataset(probes) as dataset:
            scheme = dataset.attrs.get("scheme", "paper")  # files before the schemes were named: paper
            # Runs from before the option have none in their parameters: it was off.
            numerics = json.loads(dataset.attrs["parameters_json"]).get("numerics", {})
            riemann = float(numerics.get("riemann_dissipation", 0.0))
        summary["scheme"] = scheme
        summary["riemann_dissipation"] = riemann
        # The paper's way (one FFT over the record, resolution 1 / record): beside the campaign's
        # Welch estimate of 4 segments, whose resolution is 4 times coarser.
        if summary["liquid"] is None:
            # A gas-only case has no jet to take a spectrum of: its line is the gas's quality.
            one = dict.fromkeys(("f_peak_hz", "f_resolution_hz", "phase_rad", "symmetry", "mode",
                                 "wave_speed_m_s", "wavelength_m"))
            one["peak_resolved"] = False
        else:
            with xr.open_dataset(probes) as dataset:
                start_up = summary["start_up_s"] or 0.0
                samples = int((dataset["time"].values > dataset["time"].values[0] + start_up).sum())
                one = analyze(dataset.load(), liquid_diameter_m=2e-3, nperseg=samples)
        # The gas's quality over the whole record after 1 ms (sphstudy gas-quality, issue 12's measures).
        summary["gas_quality"] = gas_quality(folder, case, t_from=1e-3)
        summary["one_segment"] = {k: one[k] for k in ("f_peak_hz", "f_resolution_hz", "phase_rad", "symmetry", "mode",
                                                      "wave_speed_m_s", "wavelength_m", "peak_resolved")}
        if not one["peak_resolved"]:
            # A peak within two bins of 0 Hz is the record's drift: no frequency, phase or wave
            # speed of the jet (as the campaign's analyse_case leaves them empty).
            summary["one_segment"].update(dict.fromkeys(("f_peak_hz", "phase_rad", "wave_speed_m_s", "wavelength_m")))
        (folder / "summary.json").write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n")
        rows.append(row(folder, summary, scheme, riemann))
        analysed.add(folder)
    for stored in sorted(HERE.glob("*/summary.json")):
        if stored.parent in analysed:
            continue
        summary = json.loads(stored.read_text())
        rows.append(row(stored.parent, summary, summary["scheme"], summary["riemann_dissipation"]))
    rows.sort(key=lambda r: r["run"])
    # A run that blew up leaves its partial probe file and, beside it, the message (blowup.txt,
    # copied from the run's output): one line saying so.
    for message in sorted(HERE.glob("*/blowup.txt")):
        rows.append({**dict.fromkeys(COLUMNS), "run": message.parent.name, "status": message.read_text().strip()})
    with open(HERE / "variants.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows({k: "" if r[k] is None else r[k] for k in COLUMNS} for r in rows)
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
