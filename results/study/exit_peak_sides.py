"""The exit peak's two sides: why it scatters from one liquid case to the next.

    python -P results/study/exit_peak_sides.py PL4 PL6 PL8 AL2M5 > results/study/exit_peak_sides.txt

`sphstudy gas-quality`'s exit peak is the maximum over the whole LDA line of the time-mean u, so
it is the faster of the two gas jets.  For each case this prints each jet's peak over 8/7 U_g on
the time-mean profile of CASE/summary.json; where the probe file CASE/CASE.nc is still there (it
is not committed), also the same from the LDA record after the start-up, and where the liquid
lies: the centroid in y of the time-mean liquid fraction of the image column nearest x.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from sphstudy.analysis.support import default_start_up_s, discard_start_up

STUDY = Path(__file__).parent
SLOT_PEAK_OVER_BULK = 8.0 / 7.0
CENTROID_X_M = (1e-3, 2e-3, 4e-3, 6e-3, 8e-3)


def sides(y: np.ndarray, u: np.ndarray, reference: float) -> str:
    top, bottom = u[y > 0].max() / reference, u[y < 0].max() / reference
    return f"top {top:.3f}, bottom {bottom:.3f}"


for case in sys.argv[1:]:
    summary = json.loads((STUDY / case / "summary.json").read_text())
    reference = SLOT_PEAK_OVER_BULK * summary["U_gas_m_s"]
    profile = summary["profiles"]
    print(f"{case} (U_g = {summary['U_gas_m_s']} m/s): exit peak (gas-quality) "
          f"{summary['gas_quality']['lda_mean_u_peak_over_slot_peak']:.3f}")
    print(f"  summary.json's mean profile: {sides(np.asarray(profile['line_y_m']), np.asarray(profile['u_mean_m_s']), reference)}")
    probe_file = STUDY / case / f"{case}.nc"
    if not probe_file.exists():
        print("  (no probe file here: the LDA record and the images are not read)")
        continue
    with xr.open_dataset(probe_file) as ds:
        # A gas-only case's summary has no start-up of its own (no spectral analysis): the
        # default the campaign's gas quality used.
        start_up_s = summary["start_up_s"] if summary["start_up_s"] is not None else default_start_up_s(ds.attrs)
        record = discard_start_up(ds.load(), start_up_s)
        u = record["u"].mean("time").values
        print(f"  LDA record after the start-up:  {sides(record['line_y'].values, u, reference)}")
        if "image" not in record:
            continue
        mean_image = record["image"].mean("frame").values
        x, y = record["pixel_x"].values, record["pixel_y"].values
        for x0 in CENTROID_X_M:
            column = mean_image[:, int(np.argmin(np.abs(x - x0)))]
            if column.sum() <= 0.0:  # a gas-only case: no liquid to centre
                continue
            print(f"  x = {x0 * 1e3:.0f} mm: liquid centroid y = {np.sum(column * y) / np.sum(column) * 1e3:+.3f} mm")
