"""The SLURM profile, for real: a one-node SLURM (munge, slurmctld, slurmd) started in a temporary
folder, and two smoke cases (one per nozzle) run through snakemake-executor-plugin-slurm with the
profile shipped in workflow/profiles/slurm.

Skipped, with the reason, where SLURM cannot start here (binaries missing, a daemon that dies or
a node that never comes up) -- except in CI (CI=true, as GitHub Actions and .ci/run set it), where
the same reason fails the run: CI installs SLURM, so a skip there means the test never ran.  Every
daemon the fixture starts is stopped by its pid at teardown.
"""

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sphstudy.campaign import child_environment

WORKFLOW = Path(__file__).resolve().parents[1] / "workflow"
SLURM_CASES = ("PL4", "AL2M4")
BINARIES = ("munged", "mungekey", "slurmctld", "slurmd", "sinfo", "sbatch", "squeue", "scancel", "srun")
#: Seconds to wait for the node to report idle; Debian's slurm-wlm is up in a few seconds.
NODE_UP_TIMEOUT_S = 60


def cannot_start(reason: str) -> None:
    """Skip with ``reason``; fail instead when CI is "true": there a skipped SLURM test would let
    CI pass without the SLURM profile ever being run (issue 14)."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI=true, so this must not skip: {reason}", pytrace=False)
    pytest.skip(reason)


def test_a_skip_fails_under_ci(monkeypatch):
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="must not skip: no slurmd"):
        cannot_start("no slurmd")
    monkeypatch.setenv("CI", "false")
    with pytest.raises(pytest.skip.Exception, match="no slurmd"):
        cannot_start("no slurmd")


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    raise RuntimeError("no MemTotal in /proc/meminfo")


def slurm_conf(folder: Path, munge_socket: Path, cpus: int) -> str:
    """The smallest slurm.conf for one node on localhost, every file inside ``folder``: no
    accounting daemon (so job status comes from squeue), no cgroups (containers often lack them)."""
    user = os.environ.get("USER") or __import__("getpass").getuser()
    return f"""\
ClusterName=sphstudytest
SlurmctldHost=localhost
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
AuthInfo=socket={munge_socket}
StateSaveLocation={folder}/state
SlurmdSpoolDir={folder}/spool
SlurmctldPidFile={folder}/slurmctld.pid
SlurmdPidFile={folder}/slurmd.pid
SlurmctldLogFile={folder}/slurmctld.log
SlurmdLogFile={folder}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=localhost CPUs={cpus} RealMemory={memory_mb() - 512} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""


def stop(process: subprocess.Popen) -> None:
    """Stop a daemon this fixture started, by its pid: SIGTERM, then SIGKILL if it lingers."""
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=15)


@pytest.fixture(scope="module")
def slurm_cluster(tmp_path_factory):
    """A running one-node SLURM; yields the environment (SLURM_CONF) its clients need."""
    missing = [name for name in BINARIES if shutil.which(name) is None]
    if missing:
        cannot_start(f"SLURM cannot start: missing {', '.join(missing)} (apt-get install slurm-wlm munge)")
    folder = tmp_path_factory.mktemp("slurm")
    for sub in ("state", "spool", "munge"):
        (folder / sub).mkdir()
    munge = folder / "munge"
    munge.chmod(0o700)
    key, munge_socket = munge / "munge.key", munge / "munge.socket"
    subprocess.run(["mungekey", "--create", "--keyfile", str(key)], check=True, capture_output=True)
    key.chmod(0o600)
    conf = folder / "slurm.conf"
    conf.write_text(slurm_conf(folder, munge_socket, os.cpu_count() or 1))
    # snakemake-executor-plugin-slurm-jobstep (0.6.1) drops every SLURM_* variable but a few from the
    # environment of the srun it starts inside a job, SLURM_CONF included; a real cluster's srun
    # reads /etc/slurm/slurm.conf instead.  This cluster's config lives here, so put an srun first
    # on PATH (which the job keeps) that names it.
    shim = folder / "bin"
    shim.mkdir()
    (shim / "srun").write_text(f'#!/bin/sh\nSLURM_CONF={conf} exec {shutil.which("srun")} "$@"\n')
    (shim / "srun").chmod(0o755)
    environment = {**child_environment(), "SLURM_CONF": str(conf), "PATH": f"{shim}{os.pathsep}{os.environ['PATH']}"}

    daemons: list[tuple[str, subprocess.Popen]] = []

    def start(name, argv):
        log = open(folder / f"{name}.stdout", "w")
        daemons.append((name, subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=environment)))
        log.close()

    def why_down() -> str:
        tails = []
        for name in ("munged.log", "slurmctld.log", "slurmd.log", "munged.stdout", "slurmctld.stdout",
                     "slurmd.stdout"):
            path = (munge if name.startswith("munged") else folder) / name
            if path.exists():
                tails.append(f"{name}: {path.read_text()[-600:]}")
        return "\n".join(tails)

    try:
        # --force: munged refuses a socket folder under a world-writable /tmp otherwise.
        start("munged", ["munged", "--foreground", "--force", f"--key-file={key}", f"--socket={munge_socket}",
                         f"--pid-file={munge}/munged.pid", f"--log-file={munge}/munged.log",
                         f"--seed-file={munge}/munged.seed"])
        for _ in range(50):
            if munge_socket.exists():
                break
            time.sleep(0.1)
        start("slurmctld", ["slurmctld", "-D", "-i", "-f", str(conf)])
        start("slurmd", ["slurmd", "-D", "-N", "localhost", "-f", str(conf)])
        deadline = time.monotonic() + NODE_UP_TIMEOUT_S
        state = ""
        while time.monotonic() < deadline:
            dead = [name for name, process in daemons if process.poll() is not None]
            if dead:
                cannot_start(f"SLURM cannot start here: {', '.join(dead)} exited\n{why_down()}")
            query = subprocess.run(["sinfo", "--noheader", "--format=%t"], env=environment, capture_output=True,
                                   text=True)
            state = query.stdout.strip()
            if state == "idle":
                break
            time.sleep(0.5)
        else:
            cannot_start(f"SLURM cannot start here: node state {state!r} after {NODE_UP_TIMEOUT_S} s\n{why_down()}")
        yield environment
    finally:
        queued = subprocess.run(["squeue", "--noheader", "--format=%i"], env=environment, capture_output=True,
                                text=True)
        job_ids = queued.stdout.split()
        if job_ids:  # jobs of a failed test must not outlive the cluster
            subprocess.run(["scancel", *job_ids], env=environment, capture_output=True)
        for _, process in reversed(daemons):
            stop(process)


def test_two_smoke_cases_run_through_the_slurm_executor(slurm_cluster, tmp_path):
    environment = slurm_cluster
    command = [sys.executable, "-P", "-m", "sphstudy.campaign", "--workflow-dir", str(WORKFLOW), "--profile", "slurm",
               "--preset", "smoke", "--cases", ",".join(SLURM_CASES), "--target", "table3",
               # the test cluster has no accounts: say so rather than let the plugin guess one
               "--snakemake-arg=--slurm-no-account"]
    result = subprocess.run(command, cwd=tmp_path, env=environment, capture_output=True, text=True, timeout=900)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output[-6000:]
    assert "slurm" in output.lower() and "Job" in output
    run = tmp_path / "results" / "smoke"
    for case in SLURM_CASES:
        summary = json.loads((run / case / "summary.json").read_text())
        assert summary["case"] == case and summary["run"]["steps"] > 0
        assert (run / case / f"{case}.nc").stat().st_size > 0
    rows = (run / "table3.csv").read_text().splitlines()
    assert [row.split(",")[0] for row in rows[1:]] == list(SLURM_CASES)
    # Each simulation and analysis was a SLURM job (the aggregates are local rules).
    submitted = re.findall(r"rule_(\w+?)/(\w+)/\d+\.log", output)
    assert sorted(submitted) == sorted((rule, case) for rule in ("simulate", "analyse_case") for case in SLURM_CASES)
