"""The angle nozzle's upper slot at its bend, at t = 0: the lattice's staircase (`quiet`), the
aligned layers as they were to stop 42 (the gaps where they meet the lattice left open), and as
they are now (each gap filled with a wall point, scene._wall_hole_centres). With --track it also
follows gas particle 549 through the unfilled bend from t = 0 to 0.5 ms (one thread, about 5 min
at 0.2025 mm), the one that ended AG6's 20 ms run with `quiet_aligned` inside the nozzle's body.

    python -P results/study/variants/bend_gap.py [--track] [OUT.png]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

import sphstudy.atomizer.scene as scene_module  # noqa: E402
from sphstudy import _core  # noqa: E402
from sphstudy.config import KIND_CODES  # noqa: E402

DX = 2.025e-4
CASE = "AG6"
CROSSING = np.array([-2.805e-3, 4.816e-3])  # where particle 549 was first outside its duct [m]
args = [a for a in sys.argv[1:] if not a.startswith("--")]
out = Path(args[0]) if args else Path(__file__).parent / "AG6_quiet_aligned_dx0.2025mm" / "bend_gap.png"
fill = scene_module._wall_hole_centres


def unfilled(*a, **k):
    return np.zeros((0, 2))


def build(scheme: str, filled: bool):
    scene_module._wall_hole_centres = fill if filled else unfilled
    try:
        return scene_module.build_atomizer_scene(CASE, DX, scheme=scheme)
    finally:
        scene_module._wall_hole_centres = fill


def track(particle: int = 549, t_end: float = 0.5e-3) -> np.ndarray:
    """(time, x, y) of one particle in the unfilled scene, after each of the run's substeps."""
    from sphstudy.atomizer.presets import preset
    from sphstudy.atomizer.run import AtomizerRun
    from sphstudy.simulation import Simulation

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from run_sequence import advance_like_the_run

    scene_module._wall_hole_centres = unfilled
    try:
        r = AtomizerRun(CASE, preset("study").replace(threads=1), "/tmp/bend_gap_track", progress=False,
                        scheme="quiet_aligned")
    finally:
        scene_module._wall_hole_centres = fill
    sim = Simulation(r.built.scene, threads=1)
    rows = []
    for _ in advance_like_the_run(r, sim, t_end):
        i = np.flatnonzero(sim.ids == particle)[0]
        rows.append((sim.time, *sim.positions[i]))
    return np.array(rows)


path = track() if "--track" in sys.argv else None
fig, axes = plt.subplots(1, 3, figsize=(16, 5.6), sharey=True)
panels = (("quiet", True, "staircase (quiet)"), ("quiet_aligned", False, "aligned layers, gaps open (to stop 42)"),
          ("quiet_aligned", True, "aligned layers, gaps filled (stop 43)"))
for ax, (scheme, filled, title) in zip(axes, panels):
    built = build(scheme, filled)
    s, duct = built.scene, built.geometry.ducts[0]
    p, kind, group = s.positions * 1e3, s.kind, s.group
    mine = (group == 2) & (p[:, 0] > -3.7) & (p[:, 0] < -1.7) & (p[:, 1] > 4.0) & (p[:, 1] < 5.5)
    fl, wl = mine & (kind == KIND_CODES["fluid"]), mine & (kind == KIND_CODES["wall"])
    ax.scatter(p[fl, 0], p[fl, 1], s=22, c="tab:blue", label="gas")
    ax.scatter(p[wl, 0], p[wl, 1], s=22, c="grey", label="wall")
    x_b = duct.x_stop * 1e3
    y_out = (duct.origin[1] + duct.width) * 1e3
    ax.plot([-3.7, x_b, -1.7], [y_out, y_out, y_out - (-1.7 - x_b) * np.tan(np.radians(30))], "k-", lw=1,
            label="outer wall")
    # The largest empty circle of the wall body near the corner, on a grid of dx / 20, centred
    # within 2 dx of the gas (the band a gas particle must cross; beyond it the body's edge).
    g = np.stack(np.meshgrid(np.linspace(x_b - 0.4, x_b + 0.4, 161), np.linspace(y_out, y_out + 0.4, 81)), -1).reshape(-1, 2)
    to_gas = cKDTree(p[(group == 2) & (kind == KIND_CODES["fluid"])]).query(g)[0]
    g = g[~duct.contains(g * 1e-3, eps=1e-9 * DX) & (to_gas >= 0.5 * DX * 1e3) & (to_gas <= 2 * DX * 1e3)]
    seen = p[(group == 2) & np.isin(kind, [KIND_CODES["fluid"], KIND_CODES["wall"]])]
    gap = cKDTree(seen).query(g)[0]
    i = int(np.argmax(gap))
    # The kernel sum over the particles the slot's gas sees, where particle 549 crossed.
    support = s.numerics.support_over_dx * DX
    near = cKDTree(seen * 1e-3).query_ball_point(CROSSING, support)
    r = np.linalg.norm(seen[near] * 1e-3 - CROSSING, axis=1)
    shepard = _core.kernel_values(_core.KernelKind.QUINTIC, support, r, False).sum() * DX**2
    print(f"{title}: largest empty circle {gap[i] / (DX * 1e3):.3f} dx at ({g[i, 0]:.3f}, {g[i, 1]:.3f}) mm; "
          f"kernel sum at the crossing point {shepard:.3f}")
    ax.add_patch(plt.Circle(g[i], gap[i], fill=False, color="tab:red", lw=1.2))
    ax.text(g[i, 0] + 0.05, g[i, 1] + gap[i] + 0.03, f"{gap[i] / (DX * 1e3):.2f} dx", color="tab:red")
    if path is not None and not (scheme == "quiet_aligned" and filled) and scheme != "quiet":
        m = path[:, 0] > 0.44e-3
        ax.plot(path[m, 1] * 1e3, path[m, 2] * 1e3, "m.-", ms=3, lw=0.8, label="particle 549, 0.44-0.50 ms")
    ax.set_xlim(-3.7, -1.7)
    ax.set_ylim(4.0, 5.5)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x [mm]")
axes[0].set_ylabel("y [mm]")
axes[0].legend(loc="lower left", fontsize=8)
if path is not None:
    axes[1].legend(loc="lower left", fontsize=8)
fig.suptitle(f"{CASE} at {DX * 1e3:.4g} mm, t = 0: the upper gas slot's bend (red: the largest empty circle beside the outer wall)")
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
