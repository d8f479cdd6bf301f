"""How agitated the gas is along the upper gas duct and the jet it makes: one snapshot.

    python -P results/study/duct_agitation/duct_agitation.py RUN_DIR [RUN_DIR ...]

RUN_DIR holds a run's record CASE.json and its particle snapshots CASE_particles.nc, all those
from 1 ms on, or else its last checkpoint CASE.checkpoint.npz (neither committed; the study's
results/study/CASE/ keeps the checkpoint once the case has run). For each fluid particle the
velocity's deviation from the mean of its neighbours within 2 dx (of its own visibility group),
over U_g. A smooth flow gives it too, where the neighbours lie on one side (beside a wall a
gradient enters it at first order), so it is read as a comparison between stretches of one
duct, the straight section that the lattice's rows follow being the reference. And the gap to
the nearest neighbour over dx, whose spread measures the disorder of the arrangement without
the flow. Printed in stretches of x along the duct's centre line (the angle nozzle's
straight section, its inclined exit section from x = -2.77 mm, then the jet at 22.8 degrees
towards the axis, as the study runs measured it), within 0.6 mm of it.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.spatial import cKDTree

from sphstudy.atomizer.nozzle import nozzle_geometry
from sphstudy.cases.table import case as table_case
from sphstudy.config import KIND_CODES

STRETCHES_MM = ((-12, -8), (-8, -4), (-4, -2.77), (-2.77, -1.5), (-1.5, 0), (0, 0.8), (0.8, 1.6), (1.6, 2.4),
                (2.4, 3.2))
JET_ANGLE_DEG = 22.8  # the angle jets' direction on the LDA line (docs/study.md, AG4 and AG6)
HALF_WIDTH_MM = 0.6
T_FROM_S = 1e-3  # snapshots after the start-up's ramp (0.47 ms) and first transit


def centre_line_mm(case: str, x_mm: np.ndarray) -> np.ndarray:
    """y [mm] of the upper gas duct's centre line, and beyond the face the jet's."""
    c = table_case(case)
    duct = next(d for d in nozzle_geometry(c.nozzle, c.U_gas, None).ducts if d.name == "gas_top")
    if duct.exit_section is None:
        return np.full_like(x_mm, (duct.origin[1] + 0.5 * duct.width) * 1e3)
    e = duct.exit_section
    y_face = (e.origin[1] + 0.5 * e.width / math.cos(math.radians(30.0))) * 1e3  # mid-slot on the face
    slope = -e.direction[1] / e.direction[0]
    y = np.where(x_mm < duct.x_stop * 1e3, (duct.origin[1] + 0.5 * duct.width) * 1e3, y_face + slope * (-x_mm))
    return np.where(x_mm > 0, y_face - x_mm * math.tan(math.radians(JET_ANGLE_DEG)), y)


def agitation(pos: np.ndarray, vel: np.ndarray, fluid: np.ndarray, group: np.ndarray, dx: float,
              U_g: float) -> tuple[np.ndarray, np.ndarray]:
    """Per particle: |u - its 2 dx neighbours' mean| / U_g and the nearest-neighbour gap / dx
    (NaN where not a fluid particle, or with fewer than 6 neighbours of its group)."""
    deviation = np.full(len(pos), np.nan)
    gap = np.full(len(pos), np.nan)
    for g in np.unique(group[fluid]):
        idx = np.flatnonzero(fluid & (group == g))
        tree = cKDTree(pos[idx])
        gap[idx] = tree.query(pos[idx], k=2)[0][:, 1] / dx
        for j, near in enumerate(tree.query_ball_point(pos[idx], 2.0 * dx)):
            others = [k for k in near if k != j]
            if len(others) >= 6:
                deviation[idx[j]] = np.linalg.norm(vel[idx[j]] - vel[idx[others]].mean(axis=0)) / U_g
    return deviation, gap


def group_by_geometry(case: str, pos: np.ndarray) -> np.ndarray:
    """The visibility group of points (Scene.group), from the nozzle: 0 beyond the face, else
    the duct or slit whose band holds the point (half a spacing's tolerance: -1 if none)."""
    c = table_case(case)
    geo = nozzle_geometry(c.nozzle, c.U_gas, None)
    group = np.where(pos[:, 0] >= 0.0, 0, -1)
    for duct in geo.ducts + geo.slits:
        group[(group < 0) & duct.contains(pos)] = duct.group
    return group


def snapshots(run: Path, case: str, t_from: float):
    """(t, pos, vel, fluid, group) of the particle snapshots at t >= t_from in CASE_particles.nc,
    or else of the last checkpoint."""
    path = run / f"{case}_particles.nc"
    if path.exists():
        with xr.open_dataset(path) as ds:
            counts, times = ds["count"].values, ds["snapshot_time"].values
            start = np.concatenate([[0], np.cumsum(counts)])
            for k, t in enumerate(times):
                if t < t_from:
                    continue
                r = slice(start[k], start[k + 1])
                pos = np.column_stack([ds["x"].values[r], ds["y"].values[r]])
                vel = np.column_stack([ds["u"].values[r], ds["v"].values[r]])
                yield float(t), pos, vel, ds["kind"].values[r] == KIND_CODES["fluid"], group_by_geometry(case, pos)
        return
    z = np.load(run / f"{case}.checkpoint.npz")
    yield float(z["sim_time"]), z["sim_pos"], z["sim_vel"], z["sim_kind"] == KIND_CODES["fluid"], z["sim_group"]


def describe(run: Path, t_from: float = T_FROM_S) -> list[str]:
    meta = next(m for m in (json.loads(p.read_text()) for p in sorted(run.glob("*.json"))) if "dx_m" in m)
    case, dx = meta["case"], float(meta["dx_m"])
    U_g = table_case(case).U_gas
    dev_sq = {stretch: [] for stretch in STRETCHES_MM}
    gaps = {stretch: [] for stretch in STRETCHES_MM}
    times = []
    for t, pos, vel, fluid, group in snapshots(run, case, t_from):
        times.append(t)
        deviation, gap = agitation(pos, vel, fluid, group, dx, U_g)
        x, y = pos[:, 0] * 1e3, pos[:, 1] * 1e3
        on_line = fluid & (np.abs(y - centre_line_mm(case, x)) < HALF_WIDTH_MM) & np.isfinite(deviation)
        for lo, hi in STRETCHES_MM:
            sel = on_line & (x >= lo) & (x < hi)
            dev_sq[(lo, hi)] += list(deviation[sel] ** 2)
            gaps[(lo, hi)] += list(gap[sel])
    lines = [f"{run}: {case}, dx = {dx * 1e3:g} mm, {len(times)} snapshot(s) at {times[0] * 1e3:.2f}-{times[-1] * 1e3:.2f} ms;"
             " per stretch of x: particle records, RMS of the velocity's deviation from its 2 dx"
             " neighbours' mean / U_g, nearest-neighbour gap / dx (mean +- std)"]
    for stretch in STRETCHES_MM:
        if len(gaps[stretch]) < 10:
            continue
        g = np.asarray(gaps[stretch])
        lines.append(f"  x {stretch[0]:+6.2f} .. {stretch[1]:+5.2f} mm: {g.size:5d}, {math.sqrt(np.mean(dev_sq[stretch])):.3f},"
                     f" {g.mean():.3f} +- {g.std():.3f}")
    return lines


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    for run in sys.argv[1:]:
        print("\n".join(describe(Path(run))))
