"""A picture of the particles: liquid, gas (coloured by speed) and walls."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config import KIND_CODES


def write_snapshot_png(path: str | Path, positions: np.ndarray, velocities: np.ndarray, phase: np.ndarray,
                       kind: np.ndarray, title: str, dx: float, liquid_phase: int = -1, xlim=None, ylim=None,
                       speed_max: float | None = None) -> Path:
    """PNG of one state: gas particles coloured by |u| (m/s), liquid in red, walls grey,
    buffers black. Axes in mm. Written atomically (temporary file, then rename)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    mm = 1e3 * np.asarray(positions)
    speed = np.hypot(*np.asarray(velocities).T)
    fluid = (kind == KIND_CODES["fluid"])
    walls = (kind == KIND_CODES["wall"]) | (kind == KIND_CODES["slip_wall"])
    buffers = (kind == KIND_CODES["inflow"]) | (kind == KIND_CODES["outflow"])
    liquid = fluid & (phase == liquid_phase)
    gas = fluid & ~liquid
    xlim = xlim or (mm[:, 0].min(), mm[:, 0].max())
    ylim = ylim or (mm[:, 1].min(), mm[:, 1].max())
    width_in = 12.0
    fig, ax = plt.subplots(figsize=(width_in, max(3.0, width_in * (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])) + 0.8),
                           dpi=120)
    # Marker area (points^2) of about one particle spacing on the axes.
    dx_pt = 0.8 * width_in * 72 * 1e3 * dx / (xlim[1] - xlim[0])
    size = max(0.2, (0.9 * dx_pt) ** 2)
    ax.scatter(*mm[walls].T, s=size, c="0.6", marker="s", linewidths=0, label="walls")
    ax.scatter(*mm[buffers].T, s=size, c="k", marker="s", linewidths=0, label="inflow/outflow buffers")
    sc = ax.scatter(*mm[gas].T, s=size, c=speed[gas], cmap="viridis", vmin=0, vmax=speed_max, linewidths=0)
    if liquid.any():
        ax.scatter(*mm[liquid].T, s=size * 1.5, c="#e31a1c", linewidths=0, label="liquid")
    fig.colorbar(sc, ax=ax, label="gas speed |u| [m/s]", fraction=0.025, pad=0.01)
    ax.set_aspect("equal")
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel("x [mm] (nozzle exit at 0)")
    ax.set_ylabel("y [mm]")
    ax.set_title(title)
    ax.legend(loc="upper right", markerscale=min(4.0, 5.0 / np.sqrt(size)), fontsize=8)
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)
    return path
