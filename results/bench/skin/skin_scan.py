"""Particle-steps/s against the Verlet skin (issue 13's retune): Taylor-Green N = 200 (the bench
scene) and PL6 at dx = 0.2 mm (quiet scheme), 2 threads, all skins stepped in interleaved rounds.

    OMP_WAIT_POLICY=PASSIVE python results/bench/skin/skin_scan.py > results/bench/skin/skin_scan.json
"""
import dataclasses, json, statistics, time

from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.atomizer.schemes import scheme
from sphstudy.cases import taylor_green
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

SKINS = (0.1, 0.2, 0.3, 0.4, 0.6)
ROUNDS, THREADS = 5, 2
quiet = scheme("quiet")
sims = {}
for skin in SKINS:
    sims[("taylor_green", skin)] = Simulation(taylor_green.build_scene(200, Numerics(neighbor_skin=skin)), threads=THREADS)
    num = dataclasses.replace(quiet.numerics, neighbor_skin=skin)
    sims[("PL6", skin)] = Simulation(build_atomizer_scene("PL6", 0.2e-3, numerics=num, scheme=quiet).scene, threads=THREADS)
for sim in sims.values():
    sim.step(200)
rates = {k: [] for k in sims}
shares = {}
for _ in range(ROUNDS):
    for key, sim in sims.items():
        steps = 50 if key[0] == "taylor_green" else 100
        sim.reset_timers()
        n0 = sim.n_particles
        t0 = time.perf_counter()
        sim.step(steps)
        rates[key].append(0.5 * (n0 + sim.n_particles) * steps / (time.perf_counter() - t0))
        t = sim.timers()
        shares[key] = {k: v / sum(t.values()) for k, v in t.items()}
out = []
for (case, skin), r in rates.items():
    sim = sims[(case, skin)]
    out.append({"case": case, "skin_dx": skin, "particle_steps_per_s_median": statistics.median(r), "all": r,
                "neighbours_mean": sim.mean_neighbors, "bytes_per_particle": sim.bytes_per_particle,
                "time_share_last_round": shares[(case, skin)]})
print(json.dumps({"threads": THREADS, "rounds": ROUNDS, "runs": out}, indent=1))
