"""PL6 against the particle spacing: one figure from variants.csv.

    python results/study/variants/resolution.py        # writes resolution.png beside this script

One panel per quantity that issue 15's resolution check asks about (the peak frequency, the
wave speed, the liquid core, the mode's share) and the two gas measures of issue 12, each
against dx, one line per scheme (`quiet` with its Riemann dissipation, and the former `quiet`
without it). The frequency's error bars are the one-FFT resolution; the core length's are its
10-90 % range over the record. The PL6 of the 13-case set at 0.3 mm (results/dx0.3mm/study/PL6,
the same options and fingerprint as PL6_quiet_dx0.3mm, run on another machine: floating-point
differences grow in a breaking jet) is drawn as a hollow point, a second realisation: a move
with dx smaller than the gap between the two 0.3 mm points is not a trend. A run whose one-FFT
peak lies within two bins of 0 Hz has no frequency or wave speed: it is marked "no resolved
peak" at the foot of those panels.
"""

import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent

SECOND_REALISATION = HERE.parents[1] / "dx0.3mm" / "study" / "PL6" / "summary.json"


def second_realisation() -> dict:
    """The 13-case set's PL6 at 0.3 mm in the keys of variants.csv (its campaign analysed it with
    one FFT over the record, so its peak is the one-FFT peak). Its gas measures start at the
    end of the start-up (1.47 ms), the variants' at 1 ms."""
    s = json.loads(SECOND_REALISATION.read_text())
    if s["spectrum_segments"] != 1:
        raise ValueError(f"{SECOND_REALISATION}: analysed with {s['spectrum_segments']} segments, expected 1")
    return {"dx_mm": 1e3 * s["run"]["dx_m"], "one_segment_f_peak_hz": s["f_peak_hz"],
            "one_segment_wave_speed_m_s": s["wave_speed_m_s"], "core_length_median_D_l": s["core_length_median_D_l"],
            "mode_symmetric_share": s["mode_symmetric_share"],
            "coflow_rms_uv_over_Ug": s["gas_quality"]["coflow_rms_uv_over_Ug"],
            "lda_mean_u_peak_over_slot_peak": s["gas_quality"]["lda_mean_u_peak_over_slot_peak"]}


def read_runs() -> list[dict]:
    with open(HERE / "variants.csv", newline="") as handle:
        return [r for r in csv.DictReader(handle) if r["case"] == "PL6" and r["status"] == "complete"]


def as_float(value: str) -> float:
    return float("nan") if value in ("", None) else float(value)


def main() -> int:
    runs = read_runs()
    second = second_realisation()
    schemes = {
        "quiet (Riemann dissipation 3)": [r for r in runs if as_float(r["riemann_dissipation"]) > 0],
        "former quiet (no Riemann dissipation)": [r for r in runs if as_float(r["riemann_dissipation"]) == 0],
    }
    panels = [
        ("one_segment_f_peak_hz", "peak frequency, one FFT [Hz]", "one_segment_f_resolution_hz"),
        ("one_segment_wave_speed_m_s", "wave speed u_c [m/s]", None),
        ("core_length_median_D_l", "liquid core, median [D_l]", "core"),
        ("mode_symmetric_share", "symmetric (pulsating) share", None),
        ("coflow_rms_uv_over_Ug", "co-flow RMS of u, v / U_g", None),
        ("lda_mean_u_peak_over_slot_peak", "exit peak of mean u / slot peak", None),
    ]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), constrained_layout=True)
    for ax, (key, label, error) in zip(axes.flat, panels):
        for (name, rows), marker in zip(schemes.items(), ("o-", "s--")):
            rows = sorted(rows, key=lambda r: as_float(r["dx_mm"]))
            dx = [as_float(r["dx_mm"]) for r in rows]
            y = [as_float(r[key]) for r in rows]
            if key.startswith("one_segment_"):
                # summarise.py leaves the frequency and wave speed of a peak within two bins of
                # 0 Hz (the record's drift) empty: said at the axis' foot.
                for d, v in zip(dx, y):
                    if v != v:
                        ax.annotate("no resolved peak", (d, 0.02), xycoords=("data", "axes fraction"),
                                    ha="center", fontsize=7, color="tab:blue")
            if error == "core":
                yerr = [[v - as_float(r["core_length_p10_D_l"]) for v, r in zip(y, rows)],
                        [as_float(r["core_length_p90_D_l"]) - v for v, r in zip(y, rows)]]
            elif error:
                yerr = [as_float(r[error]) for r in rows]
            else:
                yerr = None
            ax.errorbar(dx, y, yerr=yerr, fmt=marker, capsize=3, label=name)
        ax.plot(second["dx_mm"], second[key], "o", mfc="none", color="tab:blue",
                label="quiet, a second realisation")
        if key == "lda_mean_u_peak_over_slot_peak":
            ax.axhspan(0.95, 1.05, color="tab:green", alpha=0.15, label="issue 12's target")
        if key == "coflow_rms_uv_over_Ug":
            ax.axhline(0.03, color="tab:green", lw=1, label="issue 12's target (3 %)")
        ax.set_xlabel("particle spacing dx [mm]")
        ax.set_ylabel(label)
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    for ax in axes.flat[4:]:
        ax.legend(fontsize=7)
    fig.suptitle("PL6 over 20 ms (1.5-20 ms analysed) against the particle spacing: finer to the right")
    fig.savefig(HERE / "resolution.png", dpi=110)
    print(HERE / "resolution.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
