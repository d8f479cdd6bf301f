"""``sphstudy kill-test``: kill a run with SIGKILL at random moments, resume it each time, and
compare its outputs with those of the same run left alone.

The run is started with ``--resume`` again and again; each start is killed after a random
wall-clock delay (seeded; see :func:`kill_test`), so the kills land anywhere: during the
start-up, the step loop, a checkpoint write (checkpoints every sample with
``--checkpoint-every`` 0.001) or the writing of the final outputs. A kill landed in a checkpoint
write when the write's temporary file is left behind, in the steps when the checkpoint moved on,
in the final outputs when the last checkpoint had been written. After the
last kill, one more ``--resume`` runs to the end, and every variable and coordinate of CASE.nc
and CASE_particles.nc, and the run record less its wall-clock figures, must equal the
uninterrupted run's.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

#: Run-record entries that measure the machine (wall clock, memory), not the simulation.
WALL_CLOCK_KEYS = ("wall_s", "particle_steps_per_s", "peak_rss_mib")


def run_command(case: str, out: Path, t_end: float, threads: int) -> list[str]:
    return [sys.executable, "-P", "-m", "sphstudy.cli", "run", case, "--preset", "smoke", "--t-end", repr(t_end),
            "--out", str(out), "--no-progress", "--threads", str(threads), "--checkpoint-every", "0.001",
            "--snapshot-rate", repr(2.0 / t_end), "--resume"]


def _environment() -> dict:
    from ..campaign import child_environment

    return child_environment()


def _equal(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit for bit (NaN equal to NaN in float arrays)."""
    return np.array_equal(a, b, equal_nan=a.dtype.kind == "f" and b.dtype.kind == "f")


def compare_outputs(case: str, a: Path, b: Path) -> list[str]:
    """The differences between two output folders of a run (empty: identical)."""
    import xarray as xr

    problems = []
    for name in (f"{case}.nc", f"{case}_particles.nc"):
        if not (a / name).is_file() and name.endswith("_particles.nc"):  # a run without snapshots
            if (b / name).is_file():
                problems.append(f"{name}: written, but not by the run compared with")
            continue
        if not (b / name).is_file():
            problems.append(f"{name}: missing")
            continue
        with xr.open_dataset(a / name, decode_times=False) as x, xr.open_dataset(b / name, decode_times=False) as y:
            if dict(x.sizes) != dict(y.sizes):
                problems.append(f"{name}: sizes {dict(x.sizes)} != {dict(y.sizes)}")
                continue
            for v in list(x.data_vars) + list(x.coords):
                if v not in y.variables or not _equal(x[v].values, y[v].values):
                    problems.append(f"{name}: {v} differs")
    ra, rb = (json.loads((d / f"{case}.json").read_text()) for d in (a, b))
    for k in set(ra) | set(rb):
        if k not in WALL_CLOCK_KEYS and ra.get(k) != rb.get(k):
            problems.append(f"{case}.json: {k} differs ({ra.get(k)!r} != {rb.get(k)!r})")
    return problems


def _next_sample(checkpoint: Path) -> int:
    """The checkpoint's next sample (0: none, or unreadable)."""
    try:
        with open(checkpoint, "rb") as f, np.load(f) as z:
            return int(z["next_sample"])
    except Exception:  # noqa: BLE001 -- absent or torn: no progress to count
        return 0


def kill_test(case: str = "AL2M5", kills: int = 6, seed: int = 0, t_end: float = 0.1e-3, threads: int = 1,
              workdir: Path | None = None, reference: Path | None = None, log=None) -> dict:
    """Kill ``kills`` starts of one run, resume to the end, compare with an uninterrupted run.

    The uninterrupted run is made first (a subprocess, timed: its start-up S runs to its first
    checkpoint, imports, scene and one sample; the rest R to its exit). Then episodes: in a fresh
    folder the run is started with --resume, again and again, each start killed after a delay
    drawn uniformly from [0.8 S, S + 1.2 R f + 0.05 s], f the fraction of samples its checkpoint
    has still to do, until a start finishes or a kill lands in the final outputs; the episode
    is then resumed to its end and compared, and the next begins, until ``kills`` kills. ``reference``: another folder of the same run's outputs to compare
    with as well. Returns the counts (kills delivered, by where they landed; starts that finished
    first) and the differences found (``identical``: none).
    """
    import xarray as xr

    env = _environment()
    cleanup = workdir is None
    work = Path(tempfile.mkdtemp(prefix="sphstudy-kill-")) if workdir is None else Path(workdir)
    try:
        uninterrupted = work / "uninterrupted"
        t0 = time.monotonic()
        proc = subprocess.Popen(run_command(case, uninterrupted, t_end, threads), stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir(), env=env)
        first = uninterrupted / f"{case}.checkpoint.npz"
        while proc.poll() is None and not first.exists():
            time.sleep(0.002)
        start_up = time.monotonic() - t0  # to the first checkpoint: imports, scene, one sample
        if proc.wait() != 0:
            raise RuntimeError(f"the uninterrupted run exited {proc.returncode}")
        compute = time.monotonic() - t0 - start_up  # the rest: samples, checkpoints, outputs
        with xr.open_dataset(uninterrupted / f"{case}.nc", decode_times=False) as ds:
            n_samples = ds.sizes["time"]
        rng = random.Random(seed)
        where = {"start-up": 0, "steps": 0, "checkpoint write": 0, "final outputs": 0}
        counts = {"kills": 0, "finished_before_kill": 0, "starts": 0, "episodes": 0}
        delays, problems = [], []

        def finish(folder: Path) -> None:
            """Resume to the end (if not there yet) and compare with the uninterrupted run."""
            final = subprocess.run(run_command(case, folder, t_end, threads), capture_output=True, text=True,
                                   cwd=tempfile.gettempdir(), env=env)
            counts["starts"] += 1
            if final.returncode != 0:
                problems.append(f"{folder.name}: final resume exited {final.returncode}: {final.stderr[-500:]}")
                return
            found = compare_outputs(case, uninterrupted, folder)
            if reference is not None:
                found += [f"against {reference}: {p}" for p in compare_outputs(case, Path(reference), folder)]
            found += [f"checkpoint set aside as unreadable or stale: {p.name}"
                      for p in folder.glob(f"{case}.*-checkpoint.npz")]
            problems.extend(f"{folder.name}: {p}" for p in found)
            shutil.rmtree(folder, ignore_errors=True)

        folder = None
        while counts["kills"] < kills:
            if folder is None:  # a new episode: a fresh folder, the run from t = 0
                counts["episodes"] += 1
                folder = work / f"episode{counts['episodes']}"
                folder.mkdir(parents=True)
            checkpoint = folder / f"{case}.checkpoint.npz"
            tmp_checkpoint = folder / f".{case}.checkpoint.npz.tmp"
            tmp_checkpoint.unlink(missing_ok=True)  # only a file left by this start counts
            before = _next_sample(checkpoint)
            # Uniform over what is left of the run: its start-up, then its remaining samples and outputs.
            delay = rng.uniform(0.8 * start_up, start_up + 1.2 * compute * (1 - before / n_samples) + 0.05)
            proc = subprocess.Popen(run_command(case, folder, t_end, threads), stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir(), env=env)
            counts["starts"] += 1
            try:
                proc.wait(timeout=delay)
                counts["finished_before_kill"] += 1
                landed = "finished"
            except subprocess.TimeoutExpired:
                os.kill(proc.pid, signal.SIGKILL)
                proc.wait()
                counts["kills"] += 1
                after = _next_sample(checkpoint)
                landed = ("checkpoint write" if tmp_checkpoint.exists() else "final outputs" if after == n_samples
                          else "steps" if after > before else "start-up")
                where[landed] += 1
                delays.append(delay)
            if log is not None:
                log(f"episode {counts['episodes']}, start {counts['starts']}: delay {delay:.2f} s: {landed}")
            if landed in ("finished", "final outputs"):
                finish(folder)  # this episode is over: check it, and begin another
                folder = None
        if folder is not None:
            finish(folder)
        return {"case": case, "t_end_s": t_end, "samples": n_samples, "seed": seed, "threads": threads, **counts,
                "kills_landed_in": where, "start_up_s": start_up, "rest_s": compute,
                "kill_delays_s": delays, "identical": not problems, "problems": problems}
    finally:
        if cleanup:
            shutil.rmtree(work, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="sphstudy kill-test", description=__doc__.split("\n\n")[0])
    p.add_argument("--case", default="AL2M5")
    p.add_argument("--kills", type=int, default=50, help="kills to try (default 50)")
    p.add_argument("--rounds", type=int, default=1, help="independent rounds, seeds seed..seed+rounds-1 (default 1)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--t-end", dest="t_end", type=float, default=0.1e-3, help="simulated time [s] (default 1e-4)")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--record", metavar="FILE", help="also write the result as JSON to FILE")
    args = p.parse_args(argv)
    if args.kills < 1 or args.rounds < 1 or args.threads < 1 or not 0 < args.t_end <= 1e-2:
        print("sphstudy kill-test: error: --kills, --rounds and --threads must be >= 1, --t-end in (0, 0.01] s",
              file=sys.stderr)
        return 2
    rounds = []
    with tempfile.TemporaryDirectory(prefix="sphstudy-kill-") as work:
        for r in range(args.rounds):
            res = kill_test(args.case, args.kills, args.seed + r, args.t_end, args.threads,
                            workdir=Path(work) / f"round{r}", log=lambda s: print(s, file=sys.stderr, flush=True))
            rounds.append(res)
            print(f"round {r} (seed {args.seed + r}): {res['kills']} kills over {res['episodes']} episodes, landed in "
                  f"{res['kills_landed_in']}, {res['finished_before_kill']} starts finished first: "
                  f"{'identical' if res['identical'] else 'DIFFERENT: ' + '; '.join(res['problems'])}", flush=True)
            shutil.rmtree(Path(work) / f"round{r}", ignore_errors=True)
    total = {k: sum(r[k] for r in rounds) for k in ("kills", "episodes", "starts", "finished_before_kill")}
    total["kills_landed_in"] = {k: sum(r["kills_landed_in"][k] for r in rounds) for k in rounds[0]["kills_landed_in"]}
    summary = {"command": "sphstudy kill-test " + " ".join(argv if argv is not None else sys.argv[1:]),
               "case": args.case, "t_end_s": args.t_end, "rounds": len(rounds), **total,
               "all_identical": all(r["identical"] for r in rounds), "per_round": rounds}
    print(f"total: {total['kills']} kills (landed in {total['kills_landed_in']}) over {total['episodes']} episodes "
          f"in {len(rounds)} rounds; outputs {'identical every time' if summary['all_identical'] else 'DIFFERENT'}")
    if args.record:
        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
        Path(args.record).write_text(json.dumps(summary, indent=1) + "\n")
    return 0 if summary["all_identical"] else 1


if __name__ == "__main__":
    sys.exit(main())
