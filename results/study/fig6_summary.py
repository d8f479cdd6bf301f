"""The Fig. 6 analogue in one table: what the four gas-only cases' LDA lines say.

Without the paper's data points (its Fig. 6 is read as an image, not as numbers) the profiles are
compared with what can be known another way: the slot's 1/7-power exit profile (centre 8/7 U_g,
carried straight to the line for the angle nozzle), and the paper's words on its own simulation
(too smooth a mean u, v's extrema a little over-predicted, u's RMS peaks at the right places, no
central u RMS peak, for AG6 too large a central v RMS peak). Every number here is read from the
case's `summary.json` (the campaign's own analysis, profiles after the start-up):

    python -P results/study/fig6_summary.py [CASE ...] > results/study/fig6_summary.md
    python -P results/study/fig6_summary.py AG6 results/study/variants/AG6_quiet_aligned_dx0.2025mm

Velocities over U_g where a ratio helps; y in mm; one row per quantity, one column per case.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

STUDY = Path(__file__).resolve().parent
CASES = ("PG6", "PG8", "AG4", "AG6")
CENTRE_PEAK = 8.0 / 7.0  # the 1/7-power profile's centre speed over its mean


def interior_peaks(y: np.ndarray, f: np.ndarray, side: int) -> list[tuple[float, float]]:
    """Local maxima of f on one side of the axis (side +1 above, -1 below), largest first."""
    keep = side * y > 0
    ys, fs = y[keep], f[keep]
    inner = (fs[1:-1] >= fs[:-2]) & (fs[1:-1] >= fs[2:])
    peaks = sorted(zip(fs[1:-1][inner], ys[1:-1][inner]), reverse=True)
    return [(float(v), float(at)) for v, at in peaks]


def row(summary: dict) -> dict:
    stats, prof, gq = summary["profile_statistics"], summary["profiles"], summary["gas_quality"]
    u_g = summary["U_gas_m_s"]
    y = np.asarray(prof["line_y_m"])
    u, u_rms = np.asarray(prof["u_mean_m_s"]), np.asarray(prof["u_rms_m_s"])
    v, v_rms = np.asarray(prof["v_mean_m_s"]), np.asarray(prof["v_rms_m_s"])
    axis = int(np.argmin(np.abs(y)))
    slot = CENTRE_PEAK * u_g
    # The RMS of u: the two largest local maxima on each side (the shear layers of each jet).
    u_rms_upper = interior_peaks(y, u_rms, +1)[:2]
    u_rms_lower = interior_peaks(y, u_rms, -1)[:2]
    return {
        "U_g [m/s]": f"{u_g:.1f}",
        "jets' peak speed / (8/7 U_g), upper / lower": f"{stats['jet_upper_speed_peak_m_s'] / slot:.3f} / {stats['jet_lower_speed_peak_m_s'] / slot:.3f}",
        "where [mm]": f"{1e3 * stats['jet_upper_speed_peak_at_y_m']:+.3f} / {1e3 * stats['jet_lower_speed_peak_at_y_m']:+.3f}",
        "flow's angle there, towards the axis [deg]": f"{stats['jet_upper_angle_towards_axis_deg']:.1f} / {stats['jet_lower_angle_towards_axis_deg']:.1f}",
        "peak mean u / (8/7 U_g) (gas-quality's measure)": f"{gq['lda_mean_u_peak_over_slot_peak']:.3f}",
        "width at half maximum [mm] (slot 1.6)": f"{1e3 * stats['jet_upper_fwhm_m']:.2f} / {1e3 * stats['jet_lower_fwhm_m']:.2f}",
        "mean v extrema / U_g (at y [mm])": f"{v.min() / u_g:+.3f} ({1e3 * y[np.argmin(v)]:+.2f}), {v.max() / u_g:+.3f} ({1e3 * y[np.argmax(v)]:+.2f})",
        "mean u on the axis / U_g": f"{u[axis] / u_g:+.3f}",
        "u RMS / U_g: largest peaks above (y [mm])": ", ".join(f"{p / u_g:.3f} ({1e3 * at:.2f})" for p, at in u_rms_upper),
        "u RMS / U_g: largest peaks below (y [mm])": ", ".join(f"{p / u_g:.3f} ({1e3 * at:.2f})" for p, at in u_rms_lower),
        "u RMS / U_g on the axis": f"{u_rms[axis] / u_g:.3f}",
        "v RMS / U_g: largest, at y [mm]; on the axis": f"{v_rms.max() / u_g:.3f} at {1e3 * y[np.argmax(v_rms)]:+.2f}; {v_rms[axis] / u_g:.3f}",
        "co-flow RMS of (u, v), 4-5 mm, / U_g": f"{gq['coflow_rms_uv_over_Ug']:.2%}",
        "averaged over [ms]": f"{1e3 * prof['t_from_s']:.2f}-{1e3 * summary['record_length_s']:.0f}",
    }


def main(cases: list[str]) -> str:
    rows = {}
    for case in cases:
        # A name with a slash is a run's folder (a variant, results/study/variants/RUN).
        path = (Path(case) if "/" in case else STUDY / case) / "summary.json"
        if not path.exists():
            raise SystemExit(f"fig6_summary.py: {path} is missing; run and analyse {case} first "
                             f"(bash results/study/run_lanes.sh {case}; bash results/study/analyse_case.sh {case})")
        rows[case] = row(json.loads(path.read_text()))
    names = list(next(iter(rows.values())))
    lines = ["| quantity | " + " | ".join(cases) + " |", "|---|" + "---|" * len(cases)]
    lines += ["| " + name + " | " + " | ".join(rows[c][name] for c in cases) + " |" for name in names]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(main(sys.argv[1:] or list(CASES)), end="")
