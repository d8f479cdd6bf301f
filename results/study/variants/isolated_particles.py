"""Fluid particles with no fluid neighbour within 1.5 spacings (a particle alone in a wall's body
or far outside the flow), from run checkpoints:

    python results/study/variants/isolated_particles.py results/study/AG6/AG6.checkpoint.npz ...

The spacing is the wall particles' median nearest-neighbour distance.
"""
import sys

import numpy as np
from scipy.spatial import cKDTree

from sphstudy.config import KIND_CODES

FLUID, WALL = KIND_CODES["fluid"], KIND_CODES["wall"]

for path in sys.argv[1:]:
    z = np.load(path)
    pos, kind = z["sim_pos"], z["sim_kind"]
    fluid = np.flatnonzero(kind == FLUID)
    walls = pos[kind == WALL]
    dx = float(np.median(cKDTree(walls).query(walls, k=2)[0][:, 1]))
    nearest = cKDTree(pos[fluid]).query(pos[fluid], k=2)[0][:, 1]
    alone = fluid[nearest > 1.5 * dx]
    print(f"{path}: t = {float(z['sim_time']) * 1e3:.2f} ms, dx = {dx * 1e3:.4f} mm, {len(fluid)} fluid "
          f"particles, {len(alone)} isolated")
    for i in alone:
        print(f"   id {z['sim_id'][i]}, group {z['sim_group'][i]}, at ({pos[i, 0] * 1e3:.3f}, {pos[i, 1] * 1e3:.3f}) mm, "
              f"v = ({z['sim_vel'][i, 0]:.1f}, {z['sim_vel'][i, 1]:.1f}) m/s")
