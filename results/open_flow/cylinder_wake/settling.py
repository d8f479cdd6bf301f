"""Does the 2D-1 wake still grow when `cylinder` measures it?  The recirculation length over time.

`sphstudy validate cylinder` averaged the wake's u on the axis over the second half of its 6 s
(12 convective times D / U_mean after a 1 s ramp) until stop 38 and found the bubble 6-9 % shorter
than the benchmark's 0.0847 m at N = 15-30, while C_D is within 1 %; since then it runs 36 s and
averages over 6-36 s, which these records' 36 s runs showed to be needed (uncertainty.py). The bubble of a start from rest
grows on the viscous time D^2 / nu = 10 s as well as the convective 0.5 s, so it may not have
settled by 3 s. This runs the same case for longer and measures the bubble, and the drag, over
windows of the run (each window's mean u on the axis, the same reading as `cylinder.run`'s).

    python -P results/open_flow/cylinder_wake/settling.py N T_END [WINDOW [SAMPLES]]    # 15 12 1

SAMPLES (default `cylinder.SAMPLES`, 600) sets how many force samples, and so wake samples, the
run takes: 600 over 36 s is one every 0.06 s, 1800 one every 0.02 s.

One JSON line on stdout (append it to settling.jsonl).
"""

from __future__ import annotations

import json
import sys

import numpy as np

from sphstudy.cases import cylinder


def main(argv: list[str]) -> dict:
    n, t_end = int(argv[0]), float(argv[1])
    window = float(argv[2]) if len(argv) > 2 else 1.0
    if len(argv) > 3:
        cylinder.SAMPLES = int(argv[3])
    line = cylinder.axis_points(cylinder.D / n)
    edges = np.arange(0.0, t_end + 1e-9, window)
    sums = np.zeros((len(edges) - 1, len(line)))
    counts = np.zeros(len(edges) - 1)

    def observe(sim):
        k = min(int(sim.time / window - 1e-9), len(counts) - 1)
        sums[k] += sim.sample(line)[:, 2]
        counts[k] += 1

    result = cylinder.run(n=n, threads=1, t_end=t_end, observe=observe)
    hist = result.extra["drag_history"]
    t, cd = np.asarray(hist["t_s"]), np.asarray(hist["c_d"])
    windows = []
    for k in range(len(counts)):
        in_k = (t > edges[k]) & (t <= edges[k + 1])
        la = cylinder.recirculation_length(line[:, 0], sums[k] / max(counts[k], 1))
        windows.append({"t_from_s": float(edges[k]), "t_to_s": float(edges[k + 1]),
                        "recirculation_length_m": la, "c_d": float(cd[in_k].mean()),
                        "u_axis_m_s": (sums[k] / max(counts[k], 1)).round(6).tolist()})
    return {"n": n, "t_end_s": t_end, "window_s": window, "samples": cylinder.SAMPLES, "p_back_pa": result.extra["p_back_pa"],
            "c_d_second_half": result.extra["drag_coefficient"],
            "recirculation_length_second_half_m": result.extra["recirculation_length_m"],
            "reference_recirculation_length_m": cylinder.LA_REFERENCE,
            "axis_x_m": line[:, 0].round(7).tolist(), "windows": windows,
            "steps": result.steps, "wall_s": result.wall_s,
            "command": "python -P results/open_flow/cylinder_wake/settling.py " + " ".join(argv)}


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])))
