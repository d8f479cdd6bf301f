"""The wake's recirculation length and the drag, window by window, from settling.jsonl.

    python -P results/open_flow/cylinder_wake/plot_settling.py      # writes settling.png beside it

It also prints, per N, the bubble of the second half's mean axis profile as found (the first
crossing, `cylinder.recirculation_length`) and after a running mean over 1, 2 and 3 particle
spacings: how much of its spread the profile's particle-scale wiggles make.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sphstudy.cases import cylinder  # noqa: E402

HERE = Path(__file__).resolve().parent


def running_mean(u: np.ndarray, samples: int) -> np.ndarray:
    """Mean over `samples` neighbouring points, the ends held at their edge values."""
    pad = samples // 2
    return np.convolve(np.pad(u, pad, mode="edge"), np.ones(samples) / samples, mode="same")[pad:pad + len(u)]


def main() -> None:
    records = [json.loads(line) for line in (HERE / "settling.jsonl").read_text().splitlines() if line.strip()]
    fig, (ax_l, ax_d) = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    for r in sorted(records, key=lambda r: r["n"]):
        w = r["windows"]
        mid = np.array([0.5 * (v["t_from_s"] + v["t_to_s"]) for v in w])
        x = np.array(r["axis_x_m"])
        u = np.array([v["u_axis_m_s"] for v in w])
        half = mid > 0.5 * r["t_end_s"]
        la_half = cylinder.recirculation_length(x, u[half].mean(axis=0))
        per_dx = round(cylinder.D / r["n"] / (x[1] - x[0]))  # axis samples per spacing (10)
        smoothed = [cylinder.recirculation_length(x, running_mean(u[half].mean(axis=0), k * per_dx)) for k in (1, 2, 3)]
        print(f"N = {r['n']}: second half {la_half:.4f} m; smoothed over 1, 2, 3 dx: "
              + ", ".join(f"{v:.4f}" for v in smoothed) + " m")
        line, = ax_l.plot(mid, [v["recirculation_length_m"] for v in w], "o-", ms=3,
                          label=f"N = {r['n']}: {la_half:.4f} m over the second half")
        ax_l.hlines(la_half, mid[half][0] - 0.5 * r["window_s"], mid[half][-1] + 0.5 * r["window_s"],
                    color=line.get_color(), lw=2, alpha=0.5)
        ax_d.plot(mid, [v["c_d"] for v in w], "o-", ms=3, color=line.get_color(), label=f"N = {r['n']}")
    ax_l.axhspan(0.95 * cylinder.LA_REFERENCE, 1.05 * cylinder.LA_REFERENCE, color="grey", alpha=0.2,
                 label="0.0847 m +- 5 %")
    ax_l.set(xlabel="t [s] (window centre)", ylabel="recirculation length [m]", ylim=(0.0, 0.1),
             title="2D-1: the bubble of each 1 s window's mean u on the axis")
    ax_d.axhspan(0.97 * cylinder.CD_REFERENCE, 1.03 * cylinder.CD_REFERENCE, color="grey", alpha=0.2,
                 label="5.58 +- 3 %")
    ax_d.set(xlabel="t [s] (window centre)", ylabel="C_D, window mean", ylim=(5.0, 6.5), title="drag")
    ax_l.legend(fontsize=7)
    ax_d.legend(fontsize=7)
    fig.savefig(HERE / "settling.png", dpi=120)


if __name__ == "__main__":
    main()
