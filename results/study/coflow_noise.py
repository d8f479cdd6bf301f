"""What the co-flow's RMS on the LDA line is made of: flow or particle noise.

    python -P results/study/coflow_noise.py PG6 PG8 AG4 AG6 > results/study/coflow_noise.txt

Issue 12's co-flow measure is the RMS of u and v at 4 <= |y| <= 5 mm on the LDA line, where the
entrained gas flows slowly beside the jets. A fluctuation of the flow there (the jets' large
eddies, the cavity's acoustics) is coherent over millimetres and slow; the particles' own noise,
read through the line's Shepard interpolation, is coherent over the kernel's support only (3 dx)
and, carried past the line by the co-flow, fast. For each case whose probe file CASE/CASE.nc is
there (not committed), over the record after the start-up the analysis discards, this prints:
the RMS over U_g; the share of its variance below 500 Hz, 2 kHz and 5 kHz (Welch, 256-sample
segments; the line is sampled at 20 kHz, so faster noise folds into the band: white noise gives
0.05, 0.20 and 0.50, printed beside them); the
correlation between the band's innermost point and points 0.125-1 mm further out; and between
the upper and lower band, 8-10 mm apart, which only a flow can correlate. Then the same RMS,
spectral share and correlations on the way in from the band to the upper jet's outer shear
layer (its u-RMS peak between 2 and 3 mm, and 3.0, 3.5 mm), which shows whether the band's
fluctuation is the layer's carried outwards or made in the co-flow itself.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import signal

from sphstudy.analysis.support import default_start_up_s, discard_start_up
from sphstudy.atomizer.gas_quality import COFLOW_BAND

STUDY = Path(__file__).parent
SEPARATIONS_M = (0.125e-3, 0.25e-3, 0.5e-3, 1e-3)
CUTOFFS_HZ = (500.0, 2000.0, 5000.0)


def describe(case: str) -> list[str]:
    path = STUDY / case / f"{case}.nc"
    if not path.exists():
        return [f"{case}: no probe file results/study/{case}/{case}.nc (not committed): run the case first"]
    with xr.open_dataset(path) as ds:
        ds = discard_start_up(ds.load(), default_start_up_s(ds.attrs))
    U_g = float(ds.attrs["U_gas_m_s"])
    t, y = ds["time"].values, ds["line_y"].values
    fs = 1.0 / float(np.median(np.diff(t)))
    band = (np.abs(y) >= COFLOW_BAND[0]) & (np.abs(y) <= COFLOW_BAND[1])
    inner_upper = int(np.flatnonzero(band & (y > 0))[0])
    inner_lower = int(np.flatnonzero(band & (y < 0))[-1])
    dy = float(np.median(np.diff(y)))
    lines = [f"{case}: {t.size} samples at {fs:.0f} Hz from t = {t[0] * 1e3:.2f} ms, U_g = {U_g:g} m/s"]
    for name in ("u", "v"):
        a = ds[name].values - ds[name].values.mean(axis=0)
        f, power = signal.welch(a[:, band], fs=fs, axis=0, nperseg=256)
        power = power.mean(axis=1)
        total = np.trapezoid(power, f)
        shares = ", ".join(f"{np.trapezoid(power[f <= fc], f[f <= fc]) / total:.2f} below {fc:g} Hz"
                           f" (white: {fc / (fs / 2):.2f})" for fc in CUTOFFS_HZ)
        correlations = ", ".join(
            f"{np.corrcoef(a[:, inner_upper], a[:, inner_upper + k])[0, 1]:+.2f} at {k * dy * 1e3:g} mm"
            for k in (int(round(s / dy)) for s in SEPARATIONS_M) if inner_upper + k < y.size)
        across = np.corrcoef(a[:, inner_upper], a[:, inner_lower])[0, 1]
        rms = float(np.sqrt(a[:, band].var(axis=0).mean()))
        lines += [f"  {name}: RMS {rms:.2f} m/s = {rms / U_g * 100:.2f} % of U_g; variance {shares}",
                  f"     correlation with y = {y[inner_upper] * 1e3:g} mm: {correlations}; "
                  f"with the lower band's y = {y[inner_lower] * 1e3:g} mm: {across:+.2f}"]
    lines += towards_the_jet(ds, U_g, fs, dy)
    return lines


def towards_the_jet(ds: xr.Dataset, U_g: float, fs: float, dy: float) -> list[str]:
    """The fluctuation at the upper jet's outer shear layer and between it and the band."""
    y = ds["line_y"].values
    u = ds["u"].values - ds["u"].values.mean(axis=0)
    layer = np.flatnonzero((y > 2e-3) & (y < 3e-3))
    peak = int(layer[np.argmax(u[:, layer].std(axis=0))])
    lines = [f"  towards the jet (the outer shear layer's u-RMS peak at y = {y[peak] * 1e3:g} mm):"]
    for i in (peak, int(np.argmin(np.abs(y - 3.0e-3))), int(np.argmin(np.abs(y - 3.5e-3)))):
        for name in ("u", "v"):
            a = ds[name].values[:, i] - ds[name].values[:, i].mean()
            f, power = signal.welch(a, fs=fs, nperseg=256)
            low = np.trapezoid(power[f <= CUTOFFS_HZ[1]], f[f <= CUTOFFS_HZ[1]]) / np.trapezoid(power, f)
            a_all = ds[name].values - ds[name].values.mean(axis=0)
            correlations = ", ".join(f"{np.corrcoef(a, a_all[:, i + k])[0, 1]:+.2f}"
                                     for k in (int(round(s / dy)) for s in SEPARATIONS_M) if i + k < y.size)
            lines.append(f"    y = {y[i] * 1e3:g} mm, {name}: RMS {a.std() / U_g * 100:.2f} % of U_g; variance"
                         f" {low:.2f} below {CUTOFFS_HZ[1]:g} Hz; correlation 0.125, 0.25, 0.5, 1 mm out: {correlations}")
    return lines


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for case in sys.argv[1:]:
        print("\n".join(describe(case)))
