"""The Fig. 8 analogue: peak frequency against gas mass flow, (a) the parallel nozzle with L1,
(b) the angle nozzle with L2; error bars are the FFT's frequency resolution (as the paper's), and
a least-squares line f = a mdot + b where a panel has two or more frequencies; (c) the wave speed
u_c on the interface and the wavelength lambda = u_c / f_p of panel (a)'s cases, with their
standard errors (called by rule fig8_frequency)."""

import csv
import json
import sys
from pathlib import Path

import numpy as np

COLUMNS = ("panel", "case", "mdot_gas_kg_h", "f_peak_hz", "f_resolution_hz", "f_peak_over_next", "mode",
           "fit_slope_hz_per_kg_h",
           "fit_intercept_hz", "wave_speed_m_s", "wave_speed_uncertainty_m_s", "wavelength_m",
           "wavelength_uncertainty_m")
WAVE_KEYS = COLUMNS[-4:]


def linear_fit(mdot: list[float], frequency: list[float]) -> tuple[float, float] | None:
    """(slope, intercept) of the least-squares line, or None with fewer than three distinct flows:
    a line through two points has no residual to judge it by (and drawn over a series it
    extrapolates to whatever the two give, negative frequencies included)."""
    if len(set(mdot)) < 3:
        return None
    slope, intercept = np.polyfit(mdot, frequency, 1)
    return float(slope), float(intercept)


def panel_rows(panels: dict[str, list[str]], summaries: dict[str, dict]) -> list[dict]:
    rows = []
    for panel, cases in panels.items():
        measured = [summaries[c] for c in cases if summaries[c]["f_peak_hz"] is not None]
        fit = linear_fit([s["mdot_gas_kg_h"] for s in measured], [s["f_peak_hz"] for s in measured])
        for case in cases:
            s = summaries[case]
            rows.append({"panel": panel, "case": case, "mdot_gas_kg_h": s["mdot_gas_kg_h"],
                         "f_peak_hz": s["f_peak_hz"], "f_resolution_hz": s["f_resolution_hz"],
                         "f_peak_over_next": s.get("f_peak_over_next"),
                         "mode": s["mode_table3"],
                         "fit_slope_hz_per_kg_h": fit[0] if fit else None,
                         "fit_intercept_hz": fit[1] if fit else None,
                         **{key: s.get(key) for key in WAVE_KEYS}})
    return rows


def point_label(row: dict) -> str:
    """The case, and how far its peak stands above the spectrum's next one: a point whose peak is
    barely the highest of a broadband spectrum (1.05x) is not the frequency a clear one (3x) is."""
    ratio = row.get("f_peak_over_next")
    return row["case"] if ratio is None else f"{row['case']} ({ratio:.2f}x)"


def plot(rows: list[dict], panels: dict[str, list[str]], path: str, preset: str) -> None:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15, 4), layout="constrained")
    axes = fig.subplots(1, len(panels) + 1, squeeze=False)[0]
    for ax, (letter, panel) in zip(axes, zip("ab", panels)):
        ax.set_title(f"{letter}) {panel}")
        ax.set_xlabel("gas mass flow (kg/h)")
        ax.set_ylabel("peak frequency (Hz)")
        mine = [r for r in rows if r["panel"] == panel]
        measured = [r for r in mine if r["f_peak_hz"] is not None]
        if not mine:
            ax.text(0.5, 0.5, "no case of this panel\nin the campaign", ha="center", va="center",
                    transform=ax.transAxes)
            continue
        if measured:
            ax.errorbar([r["mdot_gas_kg_h"] for r in measured], [r["f_peak_hz"] for r in measured],
                        yerr=[r["f_resolution_hz"] for r in measured], fmt="s", capsize=4, label="simulation")
            for r in measured:
                ax.annotate(point_label(r), (r["mdot_gas_kg_h"], r["f_peak_hz"]), textcoords="offset points",
                            xytext=(6, 6), fontsize="small")
        missing = [r for r in mine if r["f_peak_hz"] is None]
        for r in missing:  # on the flow axis still, so that a panel shows every case it should hold
            ax.axvline(r["mdot_gas_kg_h"], color="0.6", ls=":")
            ax.text(r["mdot_gas_kg_h"], 0.5, f"{r['case']}: no frequency", rotation=90, ha="right", va="center",
                    transform=ax.get_xaxis_transform(), fontsize="small", color="0.4")
        flows = [r["mdot_gas_kg_h"] for r in mine]
        ax.set_xlim(min(flows) - 1, max(flows) + 1)
        slope, intercept = mine[0]["fit_slope_hz_per_kg_h"], mine[0]["fit_intercept_hz"]
        if slope is not None:
            mdot = np.linspace(min(r["mdot_gas_kg_h"] for r in mine) - 0.5, max(r["mdot_gas_kg_h"] for r in mine) + 0.5)
            ax.plot(mdot, slope * mdot + intercept, "--", label=f"f = {slope:.3g} mdot {intercept:+.3g} (Hz, kg/h)")
        if measured:
            ax.legend(fontsize="small")
    plot_wave(axes[-1], [r for r in rows if r["panel"] == next(iter(panels), None)], next(iter(panels), ""))
    fig.suptitle(f"Fig. 8 analogue, preset {preset}: peak frequency of the liquid-presence cross-spectrum "
                 "(beside each case, its peak's height over the next peak's)")
    fig.savefig(path, dpi=100)


def plot_wave(ax, rows: list[dict], panel: str) -> None:
    """Panel (c): u_c (filled) and lambda (open, right axis) against the gas flow."""
    ax.set_title(f"c) wave speed and wavelength, {panel}")
    ax.set_xlabel("gas mass flow (kg/h)")
    ax.set_ylabel("wave speed u_c (m/s)")
    measured = [r for r in rows if r["wave_speed_m_s"] is not None]
    if not measured:
        ax.text(0.5, 0.5, "no wave speed\n(no resolved peak, or no phase lag)", ha="center", va="center",
                transform=ax.transAxes)
        return
    flows = [r["mdot_gas_kg_h"] for r in measured]
    ax.errorbar(flows, [r["wave_speed_m_s"] for r in measured],
                yerr=[r["wave_speed_uncertainty_m_s"] or 0 for r in measured], fmt="s", capsize=4, label="u_c")
    for r in measured:
        ax.annotate(r["case"], (r["mdot_gas_kg_h"], r["wave_speed_m_s"]), textcoords="offset points",
                    xytext=(6, 6), fontsize="small")
    right = ax.twinx()
    right.set_ylabel("wavelength lambda (mm)")
    right.errorbar(flows, [1e3 * r["wavelength_m"] for r in measured],
                   yerr=[1e3 * (r["wavelength_uncertainty_m"] or 0) for r in measured], fmt="s", mfc="none",
                   color="C1", capsize=4, label="lambda")
    ax.set_xlim(min(r["mdot_gas_kg_h"] for r in rows) - 1, max(r["mdot_gas_kg_h"] for r in rows) + 1)
    handles = ax.get_legend_handles_labels()[0] + right.get_legend_handles_labels()[0]
    ax.legend(handles, ["u_c", "lambda"], fontsize="small")


if "snakemake" in globals():
    # Tracebacks and warnings go to the job's log (left open: the interpreter writes to it last).
    sys.stderr = log = open(snakemake.log[0], "w")
    summaries = {s["case"]: s for s in (json.loads(Path(p).read_text()) for p in snakemake.input.summaries)}
    panels = dict(snakemake.params.panels)
    rows = panel_rows(panels, summaries)
    plot(rows, panels, snakemake.output.figure, snakemake.config["preset"])
    with open(snakemake.output.data, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows({k: "" if r[k] is None else r[k] for k in COLUMNS} for r in rows)
