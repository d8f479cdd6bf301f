"""How fast the liquid leaves, read two ways from a run, and the convection speed the waves should have.

    python -P results/study/liquid_speed.py PL6 AL2M5 PL4 > results/study/liquid_speed.txt

1. Mass conservation.  In a statistically steady jet the time-mean liquid flux through every
   column is the inflow's, U_l D_l per unit depth (the 2D slice), so the presence-weighted mean
   liquid speed at x is u_l(x) = U_l D_l / A(x), with A(x) the integral over y of the time-mean
   liquid fraction of the images (drops included).  It is exact for a steady mean and needs no
   velocity record; it fails where liquid leaves the image's +-5 mm or piles up.
2. The waves' speed u_c from the analysis (`sphstudy analyze --segments 1`, phase lags between
   stations at 2, 4, 6, 8 mm).
3. Dimotakis' convection speed of a mixing layer between two streams of unequal density (AIAA J.
   24:1791, 1986), u_D = (sqrt(rho_l) U_l + sqrt(rho_g) U_g) / (sqrt(rho_l) + sqrt(rho_g)), the
   speed at which the primary shear waves of an air-blast jet are observed to travel (Marmottant &
   Villermaux, J. Fluid Mech. 498:73, 2004): an estimate for inviscid streams, not an exact answer.

It also writes CASE/plots/liquid_speed.png: A(x) in D_l and u_l(x) beside u_c and u_D.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from sphstudy.analysis import analyze, load_probes  # noqa: E402
from sphstudy.analysis.support import discard_start_up  # noqa: E402
from sphstudy.cases.fluids import GAS, L1, L2  # noqa: E402

STUDY = Path(__file__).resolve().parent
LIQUID_DIAMETER_M = 2e-3
STATIONS_MM = (1.0, 2.0, 4.0, 6.0, 8.0, 12.0, 16.0)


def dimotakis_m_s(rho_l: float, u_l: float, rho_g: float, u_g: float) -> float:
    return (math.sqrt(rho_l) * u_l + math.sqrt(rho_g) * u_g) / (math.sqrt(rho_l) + math.sqrt(rho_g))


def main(cases: list[str]) -> int:
    for case in cases:
        path = STUDY / case / f"{case}.nc"
        dataset = load_probes(path)
        with xr.open_dataset(path) as raw:
            attrs = dict(raw.attrs)
            x_m, y_m = raw["pixel_x"].values.astype(float), raw["pixel_y"].values.astype(float)
        result = analyze(dataset, segments_per_record=1)
        analysed = discard_start_up(dataset, result["start_up_s"])
        mean = analysed["image"].values.mean(axis=0)  # (row, col), liquid fraction
        dy = float(np.median(np.diff(np.sort(y_m))))
        area_m = mean.sum(axis=0) * dy  # liquid cross-section per unit depth, m
        u_l, u_g = float(attrs["U_liquid_m_s"]), float(attrs["U_gas_m_s"])
        rho_l = {"L1": L1, "L2": L2}[attrs["liquid"]]["rho"]
        flux = u_l * LIQUID_DIAMETER_M
        speed = np.where(area_m > 0, flux / np.maximum(area_m, 1e-30), np.nan)
        u_d = dimotakis_m_s(rho_l, u_l, GAS["rho"], u_g)
        u_c, du_c = result["wave_speed_m_s"], result["wave_speed_uncertainty_m_s"]
        print(f"{case} ({attrs['dx_m'] * 1e3:.4g} mm, U_l = {u_l:g} m/s, U_g = {u_g:g} m/s, "
              f"{analysed.sizes['frame']} frames after the start-up)")
        print(f"  Dimotakis u_D = {u_d:.2f} m/s; waves (probes: {result['probe_source']}): u_c = "
              + ("n/a" if u_c is None else f"{u_c:.2f} +- {du_c:.2f} m/s") + f" at {result['f_peak_hz']} Hz")
        for x_mm in STATIONS_MM:
            col = int(np.argmin(abs(x_m - x_mm * 1e-3)))
            print(f"  x = {x_mm:4g} mm: mean liquid cross-section {area_m[col] * 1e3:.3f} mm = "
                  f"{area_m[col] / LIQUID_DIAMETER_M:.3f} D_l, liquid speed U_l D_l / A = {speed[col]:.2f} m/s")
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
        out = STUDY / case / "plots" / "liquid_speed.png"
        out.parent.mkdir(exist_ok=True)
        figure.savefig(out, dpi=110)
        plt.close(figure)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["PL6", "AL2M5"]))
