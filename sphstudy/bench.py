"""`sphstudy bench`: throughput of the step loop on the periodic Taylor-Green scene.

Times a fixed number of steps after a warm-up (neighbour-list growth, first reordering and
page faults happen there), repeats, and reports the median. Also splits one step into its
phases (neighbour search, density, walls, forces, integration) from the solver's own timers.
"""

from __future__ import annotations

import statistics
import time

from .cases import taylor_green
from .config import Numerics
from .simulation import Simulation


def run_bench(n: int = 200, steps: int = 50, repeats: int = 3, threads: int | None = None,
              kernel: str = "quintic", warmup: int = 5) -> dict:
    if n < 10 or n > 5000:
        raise ValueError(f"n = {n} is out of range: allowed [10, 5000]")
    if steps < 1:
        raise ValueError(f"steps = {steps} must be >= 1")
    if repeats < 1:
        raise ValueError(f"repeats = {repeats} must be >= 1")
    scene = taylor_green.build_scene(n, Numerics(kernel=kernel), name="bench_taylor_green")
    sim = Simulation(scene, threads=threads)
    sim.step(warmup)
    times = []
    for _ in range(repeats):
        sim.reset_timers()
        t0 = time.perf_counter()
        sim.step(steps)
        times.append(time.perf_counter() - t0)
    wall = statistics.median(times)
    timers = sim.timers()
    total = sum(timers.values()) or 1.0
    from . import _core

    return {
        "scene": "taylor_green (periodic, Re = 100)",
        "kernel": kernel,
        "n": n,
        "particles": sim.n_particles,
        "steps": steps,
        "repeats": repeats,
        "wall_s": wall,
        "wall_s_all": times,
        "particle_steps_per_s": sim.n_particles * steps / wall,
        "neighbours_mean": sim.mean_neighbors,
        "threads": threads or _core.get_max_threads(),
        "bytes_per_particle": sim.bytes_per_particle,
        "time_share": {k: v / total for k, v in timers.items()},
    }


def run_atomizer_bench(cases: tuple[str, ...] = ("PG6", "PL6"), dx: float = 0.3e-3, steps: int = 200,
                       repeats: int = 3, threads: int | None = None, warmup: int = 20) -> dict:
    """Particle-steps per second of atomizer scenes at one resolution, timed in turn
    (interleaved repeats, so that a noisy machine affects every case alike). The default pair
    compares a gas-only case (one phase: no surface tension, no hoop term, the single-phase
    force pass) with the same nozzle and flow carrying the liquid and every term."""
    import resource

    from .atomizer.scene import build_atomizer_scene

    if steps < 1 or repeats < 1:
        raise ValueError("steps and repeats must be >= 1")
    sims = {c: Simulation(build_atomizer_scene(c, dx).scene, threads=threads) for c in cases}
    for sim in sims.values():
        sim.step(warmup)
    times = {c: [] for c in cases}
    particles = {c: [] for c in cases}
    for _ in range(repeats):
        for c, sim in sims.items():
            n0 = sim.n_particles
            t0 = time.perf_counter()
            sim.step(steps)
            times[c].append(time.perf_counter() - t0)
            particles[c].append(0.5 * (n0 + sim.n_particles))
    from . import _core

    out = {"dx_m": dx, "steps": steps, "repeats": repeats, "threads": threads or _core.get_max_threads(),
           "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "cases": {}}
    for c, sim in sims.items():
        rates = [p * steps / t for p, t in zip(particles[c], times[c])]
        out["cases"][c] = {"particles": int(statistics.median(particles[c])),
                           "particle_steps_per_s": statistics.median(rates),
                           "particle_steps_per_s_all": rates, "dt_s": sim.dt,
                           "time_share": {k: v / (sum(sim.timers().values()) or 1) for k, v in sim.timers().items()}}
    return out
