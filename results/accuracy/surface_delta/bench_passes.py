"""PL6 at 0.3 mm, quiet scheme: steps/s with 1 and 4 normal-smoothing passes, interleaved."""
import dataclasses, json, statistics, time, sys
from sphstudy.atomizer.scene import build_atomizer_scene
from sphstudy.atomizer.schemes import scheme as named_scheme
from sphstudy.simulation import Simulation
sch = named_scheme("quiet")
sims = {}
for p in (1, 4):
    num = dataclasses.replace(sch.numerics, normal_smoothing_passes=p)
    sims[p] = Simulation(build_atomizer_scene("PL6", 0.3e-3, numerics=num, scheme=sch).scene, threads=1)
    sims[p].step(300)
rates = {p: [] for p in sims}
for _ in range(5):
    for p, s in sims.items():
        n0 = s.n_particles; t0 = time.perf_counter(); s.step(100); dt = time.perf_counter() - t0
        rates[p].append(0.5 * (n0 + s.n_particles) * 100 / dt)
itf = {p: len(s._solver.interface_particles) / s.n_particles for p, s in sims.items()}
out = {p: statistics.median(r) for p, r in rates.items()}
print(json.dumps({"median_particle_steps_per_s": out, "ratio_4_over_1": out[4] / out[1], "interface_fraction": itf, "all": rates}))
