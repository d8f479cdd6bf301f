"""`sphstudy bench`: throughput of the step loop on the periodic Taylor-Green scene.

Times a fixed number of steps after a warm-up (neighbour-list growth, first reordering and
page faults happen there), repeats, and reports the median. Also splits one step into its
phases (neighbour search, density, walls, forces, integration) from the solver's own timers.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from .cases import taylor_green
from .config import Numerics
from .simulation import Simulation


def run_bench(n: int = 200, steps: int = 50, repeats: int = 3, threads: int | None = None,
              kernel: str = "quintic", warmup: int = 5, before_repeat=None) -> dict:
    """``before_repeat()``, when given, is called before each timed repeat (the reference loop
    runs there, so that both see the same minute of a noisy machine)."""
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
        if before_repeat is not None:
            before_repeat()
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
                       repeats: int = 3, threads: int | None = None, warmup: int = 20,
                       schemes: tuple[str, ...] = ()) -> dict:
    """Particle-steps per second of atomizer scenes at one resolution, timed in turn
    (interleaved repeats, so that a noisy machine affects every case alike). The default pair
    compares a gas-only case (one phase: no surface tension, no hoop term, the single-phase
    force pass) with the same nozzle and flow carrying the liquid and every term.
    `schemes`: time each case under each named open-flow scheme (keys CASE/SCHEME), so that
    what a scheme's options cost is measured in the same interleaved run; empty: the default."""
    import resource

    from .atomizer.scene import build_atomizer_scene
    from .atomizer.schemes import DEFAULT_SCHEME, SCHEMES

    if steps < 1 or repeats < 1:
        raise ValueError("steps and repeats must be >= 1")
    bad = [s for s in schemes if s not in SCHEMES]
    if bad:
        raise ValueError(f"unknown scheme {bad[0]!r}: allowed {', '.join(SCHEMES)}")
    runs = [(c, s, f"{c}/{s}" if schemes else c) for c in cases for s in (schemes or (DEFAULT_SCHEME,))]
    sims = {key: Simulation(build_atomizer_scene(c, dx, scheme=s).scene, threads=threads) for c, s, key in runs}
    for sim in sims.values():
        sim.step(warmup)
    times = {c: [] for c in sims}
    particles = {c: [] for c in sims}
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


def run_reference(binary: str, n: int, steps: int = 100, threads: int | None = None) -> dict:
    """One run of the fixed reference loop (../shared/bench/fused_loop_reference.cpp, compiled):
    it prints one JSON line with its particle-steps per second."""
    from . import _core

    env = dict(os.environ, OMP_NUM_THREADS=str(threads or _core.get_max_threads()))
    out = subprocess.run([binary, str(n), str(steps)], capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _source_commit() -> dict:
    """The commit of the checkout the command runs in, if any (the build's own is in build)."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                                    text=True, check=True).stdout.strip())
        return {"commit": head, "dirty": dirty}
    except (OSError, subprocess.CalledProcessError):
        return {"commit": None, "dirty": None}


def bench_metadata() -> dict:
    """What a benchmark record needs besides its numbers: the command, the commit the core was
    built from, the CPU, the compiler and its flags, and the date."""
    try:
        from . import _build_info as bi

        from . import _core

        build = {"commit": bi.COMMIT, "dirty": bi.DIRTY, "compiler": bi.COMPILER, "build_type": bi.BUILD_TYPE,
                 "core_flags": bi.CORE_FLAGS, "native": bi.NATIVE,
                 "simd_bits": _core.simd_bits() if hasattr(_core, "simd_bits") else None}
    except ImportError:  # a core built before build facts were recorded
        build = {"commit": None}
    return {
        "command": " ".join(["sphstudy", *sys.argv[1:]]) if Path(sys.argv[0]).name == "sphstudy" else " ".join(sys.argv),
        "build": build,
        "checkout": _source_commit(),
        "cpu_model": _cpu_model(),
        "cpu_count": os.cpu_count(),
        "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "python": platform.python_version(),
    }


def write_record(directory: str | os.PathLike, record: dict, stem: str) -> Path:
    """Writes ``record`` with its metadata as ``DIR/<stem>-<UTC time>.json``; returns the path."""
    meta = bench_metadata()
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    stamp = meta["date"].replace(":", "").replace("+0000", "Z").replace("+00:00", "Z")
    path = out / f"{stem}-{stamp}.json"
    k = 1
    while path.exists():
        path = out / f"{stem}-{stamp}-{k}.json"
        k += 1
    path.write_text(json.dumps({**meta, "result": record}, indent=2, default=lambda o: o.item()) + "\n")
    return path
