"""How fast the liquid leaves, read two ways from a run, and the convection speed the waves should have.

    python -P results/study/liquid_speed.py PL6 AL2M5 PL4 PL8 AL2M4 AL2M6 contraction/PL6 > results/study/liquid_speed.txt

For each case: the liquid's mean speed along the jet from mass conservation, U_l D_l / A(x)
(:func:`sphstudy.analysis.liquid_speed.mean_liquid_speed`, over the frames after the start-up),
the waves' speed u_c from the analysis (`sphstudy analyze --segments 1`: phase lags between the
stations at 2, 4, 6, 8 mm), and Dimotakis' convection speed u_D
(:func:`~sphstudy.analysis.liquid_speed.dimotakis_speed`).  It also writes
CASE/plots/liquid_speed.png: A(x) in D_l, and u_l(x) beside u_c and u_D; and, for a case given
at more than one spacing (PL6 and contraction/PL6), results/study/liquid_speed_CASE.png.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from sphstudy.analysis import analyze, load_probes  # noqa: E402
from sphstudy.analysis.liquid_speed import dimotakis_speed, mean_liquid_speed  # noqa: E402
from sphstudy.analysis.support import discard_start_up  # noqa: E402
from sphstudy.cases.fluids import GAS, L1, L2  # noqa: E402

STUDY = Path(__file__).resolve().parent
LIQUID_DIAMETER_M = 2e-3
STATIONS_MM = (1.0, 2.0, 4.0, 6.0, 8.0, 12.0, 16.0)


def compare_spacings(case: str, runs: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]]) -> Path:
    """One case's A(x) and u_l(x) at its spacings on one figure: results/study/liquid_speed_CASE.png."""
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, layout="constrained")
    for dx_m, x_m, area_m, speed in sorted(runs):
        top.plot(x_m * 1e3, area_m / LIQUID_DIAMETER_M, label=f"dx = {dx_m * 1e3:.4g} mm")
        bottom.plot(x_m * 1e3, speed, label=f"dx = {dx_m * 1e3:.4g} mm")
    top.set_ylabel("mean liquid cross-section A / D_l")
    top.set_title(f"{case} at {len(runs)} spacings: time mean after the start-up")
    top.legend(fontsize=8)
    bottom.set_xlabel("x, mm downstream of the exit")
    bottom.set_ylabel("liquid speed U_l D_l / A, m/s")
    bottom.set_ylim(0, 8)
    out = STUDY / f"liquid_speed_{case}.png"
    figure.savefig(out, dpi=110)
    plt.close(figure)
    return out


def main(cases: list[str]) -> int:
    by_case: dict[str, list] = {}
    for folder in cases:  # a case's folder under results/study: PL6, or contraction/PL6
        case = Path(folder).name
        path = STUDY / folder / f"{case}.nc"
        dataset = load_probes(path)
        with xr.open_dataset(path) as raw:
            attrs = dict(raw.attrs)
        result = analyze(dataset, segments_per_record=1)
        analysed = discard_start_up(dataset, result["start_up_s"])
        u_l, u_g = float(attrs["U_liquid_m_s"]), float(attrs["U_gas_m_s"])
        mean = mean_liquid_speed(analysed, u_l * LIQUID_DIAMETER_M)
        x_m, area_m, speed = mean["x"].values, mean["cross_section"].values, mean["speed"].values
        rho_l = {"L1": L1, "L2": L2}[attrs["liquid"]]["rho"]
        u_d = dimotakis_speed(rho_l, u_l, GAS["rho"], u_g)
        u_c, du_c = result["wave_speed_m_s"], result["wave_speed_uncertainty_m_s"]
        print(f"{folder} ({attrs['dx_m'] * 1e3:.4g} mm, U_l = {u_l:g} m/s, U_g = {u_g:g} m/s, "
              f"{analysed.sizes['frame']} frames after the start-up)")
        print(f"  Dimotakis u_D = {u_d:.2f} m/s; waves (probes: {result['probe_source']}): u_c = "
              + ("n/a" if u_c is None else f"{u_c:.2f} +- {du_c:.2f} m/s") + f" at {result['f_peak_hz']} Hz")
        for x_mm in STATIONS_MM:
            col = int(np.argmin(abs(x_m - x_mm * 1e-3)))
            print(f"  x = {x_mm:4g} mm: mean liquid cross-section {area_m[col] * 1e3:.3f} mm = "
                  f"{area_m[col] / LIQUID_DIAMETER_M:.3f} D_l, liquid speed U_l D_l / A = {speed[col]:.2f} m/s")
        by_case.setdefault(case, []).append((float(attrs["dx_m"]), x_m, area_m, speed))
        figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, layout="constrained")
        top.plot(x_m * 1e3, area_m / LIQUID_DIAMETER_M, color="C0")
        top.set_ylabel("mean liquid cross-section A / D_l")
        top.set_title(f"{case}, dx = {attrs['dx_m'] * 1e3:.4g} mm: time mean after the start-up")
        bottom.plot(x_m * 1e3, speed, color="C0", label="U_l D_l / A (mass conservation)")
        bottom.axhline(u_d, color="C2", ls="--", label=f"Dimotakis u_D = {u_d:.2f} m/s")
        if u_c is not None:
            lo, hi = result["wave_station_x_m"][0] * 1e3, result["wave_station_x_m"][-1] * 1e3
            bottom.fill_between([lo, hi], u_c - du_c, u_c + du_c, color="C3", alpha=0.25)
            bottom.plot([lo, hi], [u_c, u_c], color="C3", label=f"waves u_c = {u_c:.2f} +- {du_c:.2f} m/s")
        bottom.axhline(u_l, color="0.5", ls=":", label=f"inflow U_l = {u_l:g} m/s")
        bottom.set_ylim(0, max(2 * u_d, 1.2 * np.nanmax(speed[x_m < 16e-3])))
        bottom.set_xlabel("x, mm downstream of the exit")
        bottom.set_ylabel("speed, m/s")
        bottom.legend(fontsize=8)
        out = STUDY / folder / "plots" / "liquid_speed.png"
        out.parent.mkdir(exist_ok=True)
        figure.savefig(out, dpi=110)
        plt.close(figure)
    for case, runs in by_case.items():
        if len(runs) > 1:
            print(f"{case} at {len(runs)} spacings: {compare_spacings(case, runs).relative_to(STUDY.parent.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["PL6", "AL2M5"]))
