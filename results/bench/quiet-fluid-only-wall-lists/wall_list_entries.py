"""List entries held by wall particles in PL6 at 0.1 mm (10 steps in), against all entries.

    python results/bench/quiet-fluid-only-wall-lists/wall_list_entries.py > results/bench/quiet-fluid-only-wall-lists/wall_list_entries.json
"""
import json

import numpy as np

from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.simulation import Simulation

sim = Simulation(build_atomizer_scene("PL6", 1e-4).scene, threads=2)
sim.step(10)
wall = (sim.kind == 1) | (sim.kind == 2)
counts = np.array([len(sim._solver.neighbors_of(int(i))) for i in range(sim.n_particles)])
print(json.dumps({"particles": int(sim.n_particles), "wall_particles": int(wall.sum()),
                  "wall_list_entries": int(counts[wall].sum()), "all_list_entries": int(counts.sum()),
                  "entries_per_wall_particle": float(counts[wall].mean()),
                  "entries_per_fluid_like_particle": float(counts[~wall].mean())}))
