"""The Fig. 6 analogue: mean and RMS of u and v on the LDA line for the gas-only cases
(called by rule fig6_profiles).  One row of panels per nozzle, one line per case, y vertical as
in the paper."""

import csv
import json
import sys
from pathlib import Path

QUANTITIES = (("u_mean", "mean u (m/s)"), ("u_rms", "RMS u (m/s)"), ("v_mean", "mean v (m/s)"),
              ("v_rms", "RMS v (m/s)"))


def profile_rows(summaries: list[dict]) -> list[dict]:
    """Long-format table: one row per case and LDA-line point."""
    rows = []
    for summary in summaries:
        profiles = summary["profiles"]
        if profiles is None:
            continue
        for index, y_m in enumerate(profiles["line_y_m"]):
            rows.append({"case": summary["case"], "nozzle": summary["nozzle"], "y_m": y_m,
                         **{name: profiles[f"{name}_m_s"][index] for name, _ in QUANTITIES}})
    return rows


def plot(summaries: list[dict], path: str, preset: str) -> None:
    from matplotlib.figure import Figure  # no pyplot: no global state, no window

    nozzles = sorted({s["nozzle"] for s in summaries}, key=["PAR", "ANG"].index)
    fig = Figure(figsize=(12, 3.4 * len(nozzles)), layout="constrained")
    axes = fig.subplots(len(nozzles), len(QUANTITIES), sharey=True, squeeze=False)
    for row, nozzle in zip(axes, nozzles):
        for summary in (s for s in summaries if s["nozzle"] == nozzle):
            profiles = summary["profiles"]
            if profiles is None:
                continue
            y_mm = [y * 1e3 for y in profiles["line_y_m"]]
            label = f"{summary['case']} ({summary['mdot_gas_kg_h']:g} kg/h)"
            for ax, (name, _) in zip(row, QUANTITIES):
                ax.plot(profiles[f"{name}_m_s"], y_mm, "-", label=label)
        for ax, (_, xlabel) in zip(row, QUANTITIES):
            ax.set_xlabel(xlabel)
            ax.axvline(0, color="0.8", lw=0.8)
        row[0].set_ylabel(f"{nozzle} nozzle: y (mm)")
        row[0].legend(fontsize="small")
    fig.suptitle(f"Fig. 6 analogue, preset {preset}: LDA-line profiles of the gas-only cases")
    fig.savefig(path, dpi=100)


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    summaries = [json.loads(Path(p).read_text()) for p in snakemake.input.summaries]
    plot(summaries, snakemake.output.figure, snakemake.config["preset"])
    rows = profile_rows(summaries)
    with open(snakemake.output.data, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=["case", "nozzle", "y_m"] + [q for q, _ in QUANTITIES])
        writer.writeheader()
        writer.writerows(rows)
