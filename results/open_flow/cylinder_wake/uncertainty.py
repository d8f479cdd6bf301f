"""How well a run of the 2D-1 case can know its recirculation length: the bubble with its error bar.

The time-mean u on the axis behind the cylinder crosses zero at the bubble's end with a shallow
slope (0.3-0.8 1/s at N = 10-20), and the particles' noise there is slow (the fluid near the end
of the bubble moves at millimetres a second, so its disorder passes the axis over seconds: the
one-second means of u at the crossing wander by about 0.005 m/s, coherent over 0.04 m of the
axis only, not a bulk oscillation of the channel). So a short window moves the crossing by
several per cent. This reads settling.py's records (the axis profile averaged over each window
of the run), pools the windows after T_FROM into B batches of equal length, and gives

* the bubble L_a of the pooled mean profile (the reading of `cylinder.run`);
* its standard error by the batch means (`cylinder.recirculation_length_with_error`, as the
  case itself gives it since stop 38): the spread of the batches' mean u at the crossing, over
  sqrt(B), divided by the pooled profile's slope there (a least-squares line over +-2 dx);
  meaningful when a batch is longer than the noise's correlation time (about 1-3 s, printed as
  the lag-one correlation of the batch means);
* the batches' own L_a, for the eye.

    python -P results/open_flow/cylinder_wake/uncertainty.py RECORDS.jsonl T_FROM B

RECORDS.jsonl: lines of settling.py (results/open_flow/cylinder_wake/settling.jsonl).
"""

from __future__ import annotations

import json
import sys

import numpy as np

from sphstudy.cases import cylinder


def bubble_with_error(record: dict, t_from: float, batches: int) -> dict:
    x = np.asarray(record["axis_x_m"])
    windows = [w for w in record["windows"] if w["t_from_s"] >= t_from - 1e-9]
    if len(windows) < batches or len(windows) % batches:
        raise ValueError(f"{len(windows)} windows after t = {t_from} s do not split into {batches} equal batches")
    profiles = np.array([w["u_axis_m_s"] for w in windows])
    batch_means = profiles.reshape(batches, -1, x.size).mean(axis=1)
    dx = cylinder.D / record["n"]
    la, error = cylinder.recirculation_length_with_error(x, batch_means, dx)
    x_r = la + cylinder.CENTRE[0] + 0.5 * cylinder.D
    near = np.abs(x - x_r) <= 2.0 * dx
    slope = np.polyfit(x[near], batch_means.mean(axis=0)[near], 1)[0]
    at_crossing = np.array([np.interp(x_r, x, b) for b in batch_means])
    # Two or three batches give one or two pairs: no correlation to speak of.
    lag_one = float(np.corrcoef(at_crossing[:-1], at_crossing[1:])[0, 1]) if batches >= 4 else float("nan")
    return {
        "n": record["n"], "t_from_s": t_from, "t_to_s": windows[-1]["t_to_s"], "batches": batches,
        "recirculation_length_m": la, "standard_error_m": error,
        "against_reference": la / cylinder.LA_REFERENCE - 1.0,
        "slope_per_s": float(slope), "u_at_crossing_batch_means_m_s": at_crossing.round(5).tolist(),
        "batch_means_lag_one_correlation": lag_one,
        "batch_recirculation_lengths_m": [round(cylinder.recirculation_length(x, b), 5) for b in batch_means],
    }


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    path, t_from, batches = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
    for line in open(path):
        record = json.loads(line)
        try:
            r = bubble_with_error(record, t_from, batches)
        except ValueError as exc:
            print(f"N = {record['n']}, T_END = {record['t_end_s']:g} s: {exc}")
            continue
        print(f"N = {r['n']}, {r['t_from_s']:g}-{r['t_to_s']:g} s in {batches} batches: L_a = {r['recirculation_length_m']:.4f}"
              f" +- {r['standard_error_m']:.4f} m ({r['against_reference']:+.1%} against 0.0847 m); slope"
              f" {r['slope_per_s']:.3f} 1/s; batch means of u there {r['u_at_crossing_batch_means_m_s']} m/s"
              f" (lag-one correlation {r['batch_means_lag_one_correlation']:+.2f}); the batches' own L_a"
              f" {r['batch_recirculation_lengths_m']} m")
