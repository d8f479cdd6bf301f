"""Gas that gets through a nozzle wall: runs a case from t = 0 on one thread, with the run's own
sequence of advance_to targets (so the trajectories are the run's), and prints each particle
that, at the end of a 0.05 ms sample, is

- slot gas (a duct's group) outside its duct by more than half a spacing, behind the face: it
  has crossed the duct's wall into the nozzle's body;
- cavity gas (group 0) deeper than one support behind the face: beyond the cavity's own walls.

    PYTHONPATH=... python -P results/study/variants/wall_escapes.py CASE T_END [SCHEME] [PRESET]

e.g. ``AG6 3e-3 quiet_aligned study`` (about 25 min at 0.2025 mm on a shared core). The
particle is printed once, when first seen; the last line counts them.
"""
import sys
from pathlib import Path

import numpy as np

from sphstudy.atomizer.presets import preset
from sphstudy.atomizer.run import AtomizerRun
from sphstudy.config import KIND_CODES
from sphstudy.simulation import Simulation

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_sequence import advance_like_the_run  # noqa: E402

case, t_end = sys.argv[1], float(sys.argv[2])
scheme = sys.argv[3] if len(sys.argv) > 3 else "quiet_aligned"
pre = sys.argv[4] if len(sys.argv) > 4 else "study"
r = AtomizerRun(case, preset(pre).replace(threads=1), f"/tmp/wall_escapes_{case}", progress=False, scheme=scheme)
sim = Simulation(r.built.scene, threads=1)
dx = r.built.dx
support = r.built.scene.numerics.support_over_dx * dx
duct_of = {int(d.group): d for d in r.built.geometry.ducts}
seen = set()
for k, j, subs in advance_like_the_run(r, sim, t_end):
    if j < subs:
        continue  # at the end of each sample only
    pos = sim.positions
    behind = (sim.kind == KIND_CODES["fluid"]) & (pos[:, 0] < -0.5 * dx)
    out = behind & (sim.group == 0) & (pos[:, 0] < -support)
    for g, duct in duct_of.items():
        idx = np.flatnonzero(behind & (sim.group == g))
        out[idx[~duct.contains(pos[idx], eps=-0.5 * dx)]] = True  # eps < 0: the duct widened
    for i in np.flatnonzero(out):
        key = int(sim.ids[i])
        if key not in seen:
            seen.add(key)
            print(f"t = {sim.time * 1e3:.4f} ms, step {sim.steps}: id {key}, group {sim.group[i]}, at "
                  f"({pos[i, 0] * 1e3:.3f}, {pos[i, 1] * 1e3:.3f}) mm, v = ({sim.velocities[i, 0]:.1f}, "
                  f"{sim.velocities[i, 1]:.1f}) m/s, p = {sim.pressure[i]:.0f} Pa", flush=True)
    if k % 20 == 0:
        print(f"  t = {sim.time * 1e3:.3f} ms: {len(seen)} so far", flush=True)
print(f"{case} {scheme} {pre}: {len(seen)} particles through a wall by t = {sim.time * 1e3:.3f} ms")
