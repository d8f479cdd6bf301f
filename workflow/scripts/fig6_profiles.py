"""The Fig. 6 analogue: mean and RMS of u and v on the LDA line for the gas-only cases
(called by rule fig6_profiles).  One row of panels per nozzle, one line per case, y vertical as
in the paper."""

import csv
import json
import sys
from pathlib import Path

from sphstudy.atomizer.gas_quality import SLOT_PEAK_OVER_BULK
from sphstudy.atomizer.nozzle import LDA_LINE_X, power7_shape
from sphstudy.cases.table import NOZZLES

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


def slot_jet(nozzle: str, U_gas: float, x_m: float, y_m):
    """The slot's 1/7-power exit profile carried straight from the face to the line x = x_m
    (u, v in m/s at y in m; 0 outside the band it crosses), the reference for the jets' peak,
    width and direction: each slot's last section points at the nozzle's angle theta towards the
    axis (0 for the parallel nozzle), so on the line the speed is 8/7 U_g at the centre of a band
    H_g wide, shifted by x tan(theta) towards the axis, u = speed cos(theta) and v = -+ speed
    sin(theta). No spreading, no turning: what the jets would be without their co-flow and each
    other."""
    import numpy as np

    geometry = NOZZLES[nozzle]
    r_i = geometry["D_l"] / 2 + geometry["e_s"]
    theta = np.radians(geometry["angle_deg"])
    y_m = np.asarray(y_m, dtype=float)
    # Distance across the exit section from its inner wall, over its width H_g cos(theta).
    xi = (x_m * np.sin(theta) + (np.abs(y_m) - r_i) * np.cos(theta)) / (geometry["H_g"] * np.cos(theta))
    speed = SLOT_PEAK_OVER_BULK * U_gas * power7_shape(xi)
    return speed * np.cos(theta), -np.sign(y_m) * speed * np.sin(theta)


def plot(summaries: list[dict], path: str, preset: str) -> None:
    import numpy as np
    from matplotlib.figure import Figure  # no pyplot: no global state, no window

    nozzles = sorted({s["nozzle"] for s in summaries}, key=["PAR", "ANG"].index)
    fig = Figure(figsize=(15, 3.4 * len(nozzles)), layout="constrained")
    axes = fig.subplots(len(nozzles), len(QUANTITIES), sharey=True, squeeze=False)
    for row, nozzle in zip(axes, nozzles):
        for summary in (s for s in summaries if s["nozzle"] == nozzle):
            profiles = summary["profiles"]
            if profiles is None:
                continue
            y_mm = [y * 1e3 for y in profiles["line_y_m"]]
            label = f"{summary['case']} ({summary['mdot_gas_kg_h']:g} kg/h)"
            lines = [ax.plot(profiles[f"{name}_m_s"], y_mm, "-", label=label)[0]
                     for ax, (name, _) in zip(row, QUANTITIES)]
            y_line = np.linspace(-5e-3, 5e-3, 801)
            u_jet, v_jet = slot_jet(nozzle, summary["U_gas_m_s"], LDA_LINE_X[nozzle], y_line)
            outside = (u_jet == 0) & (v_jet == 0)
            u_jet[outside] = v_jet[outside] = np.nan  # drawn inside the slots' jets only
            label_jet = f"{summary['case']}: slot profile carried straight to the line"
            row[0].plot(u_jet, y_line * 1e3, "--", lw=0.8, color=lines[0].get_color(), label=label_jet)
            if NOZZLES[nozzle]["angle_deg"]:
                row[2].plot(v_jet, y_line * 1e3, "--", lw=0.8, color=lines[2].get_color())
        geometry = NOZZLES[nozzle]
        r_i, r_o = geometry["D_l"] / 2 + geometry["e_s"], geometry["D_g"] / 2
        for ax, (_, xlabel) in zip(row, QUANTITIES):
            ax.set_xlabel(xlabel)
            ax.axvline(0, color="0.8", lw=0.8)
            for sign in (1, -1):
                ax.axhspan(sign * r_i * 1e3, sign * r_o * 1e3, color="0.93", zorder=0)
        row[0].set_ylabel(f"{nozzle} nozzle, x = {LDA_LINE_X[nozzle] * 1e3:g} mm: y (mm)\n(grey: the gas slots at the face)")
        # Beside the row, not over it: the jets fill the mean-u panel from edge to edge.
        row[-1].legend(*row[0].get_legend_handles_labels(), fontsize="small", loc="center left",
                       bbox_to_anchor=(1.02, 0.5))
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
