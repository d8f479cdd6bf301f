"""Time-mean gas speed and pressure around the angle nozzle's upper slot mouth, from 1 ms on.

    python -P results/open_flow/inclined_walls/mouth_map.py OUT.png RUN_DIR [RUN_DIR ...]

RUN_DIR: an AG6 run folder with its particle snapshots AG6_particles.nc (drive.py's runs, not
committed). Bins of 0.1 mm; white lines: the inclined section's walls and the face.
"""
import sys
from pathlib import Path

import matplotlib
import numpy as np
import xarray as xr

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, runs = sys.argv[1], sys.argv[2:]
fig, axs = plt.subplots(2, len(runs), figsize=(6 * len(runs), 9), squeeze=False)
for j, run in enumerate(runs):
    d = xr.open_dataset(Path(run) / "AG6_particles.nc")
    t = d.snapshot_time.values; cnt = d["count"].values; start = np.concatenate([[0], np.cumsum(cnt)])
    xe = np.arange(-1.6e-3, 1.61e-3, 0.1e-3); ye = np.arange(0.6e-3, 3.91e-3, 0.1e-3)
    S = np.zeros((len(xe) - 1, len(ye) - 1)); P = S.copy(); N = S.copy()
    for k in range(len(t)):
        if t[k] < 1e-3 - 1e-9: continue
        sl = slice(start[k], start[k + 1])
        x, y, u, v, p, kind = (d[n].values[sl] for n in ("x", "y", "u", "v", "p", "kind"))
        m = kind == 0
        S += np.histogram2d(x[m], y[m], [xe, ye], weights=np.hypot(u[m], v[m]))[0]
        P += np.histogram2d(x[m], y[m], [xe, ye], weights=p[m])[0]
        N += np.histogram2d(x[m], y[m], [xe, ye])[0]
    with np.errstate(invalid="ignore"):
        for i, (A, lab, vr) in enumerate(((S / N, "mean |u| [m/s]", (0, 120)), (P / N / 1e3, "mean p [kPa]", (36, 46)))):
            ax = axs[i, j]
            im = ax.pcolormesh(xe * 1e3, ye * 1e3, A.T, vmin=vr[0], vmax=vr[1], cmap="viridis")
            fig.colorbar(im, ax=ax, label=lab)
            for y0 in (1.5, 3.1):
                ax.plot([-1.5, 0], [y0 + 1.5 * np.tan(np.radians(30)), y0], "w-", lw=0.8)
            ax.axvline(0, color="w", lw=0.8); ax.set_aspect("equal"); ax.set_title(f"{Path(run).name}, from 1 ms")
fig.tight_layout(); fig.savefig(out, dpi=80)
