"""Seconds per 100 steps of AG6 at 0.2025 mm (one thread, after 20 steps of the start-up) under
the staircase and the aligned-wall variants, timed in turn five times (medians), with each
solver's time shares. Run beside other work, so compare the variants with one another only.

    python -P results/open_flow/inclined_walls/cost_variants.py
"""
import dataclasses, time, statistics
from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.atomizer.schemes import scheme
from sphstudy.simulation import Simulation
q = scheme("quiet")
variants = {"quiet": q, "aligned(faceband)": dataclasses.replace(q, aligned_inclined_walls=True),
            "return only": dataclasses.replace(q, return_to_ducts=True), "quiet_aligned": scheme("quiet_aligned")}
sims = {k: Simulation(build_atomizer_scene("AG6", 2.025e-4, scheme=s).scene, threads=1) for k, s in variants.items()}
for s in sims.values(): s.step(20)
t = {k: [] for k in sims}
for _ in range(5):
    for k, s in sims.items():
        t0 = time.perf_counter(); s.step(100); t[k].append(time.perf_counter() - t0)
for k, s in sims.items():
    tm = s.timers(); tot = sum(tm.values())
    print(f"{k:18s} n={s.n_particles} median {statistics.median(t[k]):.3f} s/100 steps; dt {s.dt:.3e}; shares " + ", ".join(f"{a} {b/tot:.3f}" for a, b in tm.items()))
