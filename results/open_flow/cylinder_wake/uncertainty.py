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

    python -P results/open_flow/cylinder_wake/uncertainty.py RECORDS.jsonl T_FROM B [PNG]

RECORDS.jsonl: lines of settling.py (results/open_flow/cylinder_wake/settling.jsonl). With PNG,
the records that split (three or more N; each realisation a point) are also fitted as L_a = L_inf - a / N, weighted by
their errors (the first-order convergence a particle approximation of the wall gives), and
drawn with the fit against 1 / N beside the benchmark's range.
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
    _, slope, at_crossing = cylinder.bubble_crossing(x, batch_means, dx)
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


def first_order_fit(results: list[dict]) -> tuple[float, float, float]:
    """L_inf, its standard error and a of L_a = L_inf - a / N, weighted least squares."""
    inv_n = np.array([1.0 / r["n"] for r in results])
    la = np.array([r["recirculation_length_m"] for r in results])
    sigma = np.array([r["standard_error_m"] for r in results])
    design = np.column_stack([np.ones_like(inv_n), -inv_n]) / sigma[:, None]
    coefficients, *_ = np.linalg.lstsq(design, la / sigma, rcond=None)
    covariance = np.linalg.inv(design.T @ design)
    return float(coefficients[0]), float(np.sqrt(covariance[0, 0])), float(coefficients[1])


def plot(results: list[dict], png: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    l_inf, l_inf_error, a = first_order_fit(results)
    fig, ax = plt.subplots(figsize=(5.5, 3.8), constrained_layout=True)
    inv_n = np.array([1.0 / r["n"] for r in results])
    ax.errorbar(inv_n, [r["recirculation_length_m"] for r in results], [r["standard_error_m"] for r in results],
                fmt="o", capsize=4, label=f"{results[0]['t_from_s']:g}-{results[0]['t_to_s']:g} s, +- one standard error")
    runs = {}
    for r, x in zip(results, inv_n):
        runs.setdefault(r["n"], []).append((x, r["recirculation_length_m"]))
    for n, points in runs.items():
        label = f"N = {n}" + (f" ({len(points)} runs)" if len(points) > 1 else "")
        ax.annotate(label, points[0], textcoords="offset points", xytext=(6, -12))
    grid = np.linspace(0.0, inv_n.max() * 1.05, 50)
    ax.plot(grid, l_inf - a * grid, "--", label=f"L_inf - a / N: L_inf = {l_inf:.4f} +- {l_inf_error:.4f} m")
    ax.axhspan(0.0842, 0.0852, color="grey", alpha=0.3, label="benchmark 0.0842-0.0852 m")
    ax.axhspan(0.95 * cylinder.LA_REFERENCE, 1.05 * cylinder.LA_REFERENCE, color="grey", alpha=0.1,
               label="0.0847 m +- 5 % (issue 12)")
    ax.set(xlabel="1 / N (N particles across D)", ylabel="recirculation length L_a [m]", xlim=(0.0, None),
           title="2D-1: the bubble against the resolution")
    ax.legend(fontsize=7, loc="lower left")
    fig.savefig(png, dpi=120)
    print(f"first-order fit over N = {', '.join(str(r['n']) for r in results)}: L_inf = {l_inf:.4f} +- "
          f"{l_inf_error:.4f} m ({l_inf / cylinder.LA_REFERENCE - 1:+.1%}), a = {a:.3f} m; drawn in {png}")


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        raise SystemExit(__doc__)
    path, t_from, batches = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
    results = []
    for line in open(path):
        record = json.loads(line)
        try:
            r = bubble_with_error(record, t_from, batches)
        except ValueError as exc:
            print(f"N = {record['n']}, T_END = {record['t_end_s']:g} s: {exc}")
            continue
        results.append(r)
        print(f"N = {r['n']}, {r['t_from_s']:g}-{r['t_to_s']:g} s in {batches} batches: L_a = {r['recirculation_length_m']:.4f}"
              f" +- {r['standard_error_m']:.4f} m ({r['against_reference']:+.1%} against 0.0847 m); slope"
              f" {r['slope_per_s']:.3f} 1/s; batch means of u there {r['u_at_crossing_batch_means_m_s']} m/s"
              f" (lag-one correlation {r['batch_means_lag_one_correlation']:+.2f}); the batches' own L_a"
              f" {r['batch_recirculation_lengths_m']} m")
    if len(sys.argv) == 5:
        # Every record is a point of its own: two realisations at one N weigh as two.
        if len({r["n"] for r in results}) < 3:
            raise SystemExit(f"a convergence fit needs three resolutions, these records give {sorted({r['n'] for r in results})}")
        plot(sorted(results, key=lambda r: r["n"]), sys.argv[4])
