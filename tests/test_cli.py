"""The `sphstudy` command as a user calls it."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from sphstudy.cli import main

REQUIRED = {"name", "n", "particles", "steps", "wall_s", "metric", "error", "reference"}


def test_validate_json(capsys):
    assert main(["validate", "couette", "--n", "8", "--json", "--threads", "1"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert REQUIRED <= record.keys()
    assert record["name"] == "couette" and record["n"] == 8 and record["threads"] == 1
    assert 0 <= record["error"] < 0.05


def test_validate_taylor_green_reports_l1(capsys):
    assert main(["validate", "taylor_green", "--n", "16", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert "l1_velocity" in record and record["shifting"] > 0


def test_bench_json(capsys):
    assert main(["bench", "--n", "30", "--steps", "3", "--repeats", "1", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    for key in ("particles", "steps", "wall_s", "particle_steps_per_s", "neighbours_mean", "threads",
                "bytes_per_particle"):
        assert key in record
    assert record["particles"] == 900 and record["particle_steps_per_s"] > 0
    assert record["bytes_per_particle"] < 400


def test_bench_record_names_command_build_cpu_and_date(capsys, tmp_path):
    argv = ["bench", "--n", "12", "--steps", "1", "--repeats", "1", "--threads", "1", "--json", "--record", str(tmp_path)]
    assert main(argv) == 0
    (path,) = tmp_path.glob("bench-n12-t1-*.json")
    record = json.loads(path.read_text())
    for key in ("command", "build", "checkout", "cpu_model", "date"):
        assert key in record
    assert {"commit", "compiler", "core_flags"} <= record["build"].keys()
    assert record["result"]["threads"] == 1 and record["result"]["particles"] == 144
    assert json.loads(capsys.readouterr().out)["particles"] == 144


@pytest.mark.parametrize("argv, message", [
    (["validate", "nope"], "unknown case 'nope'"),
    (["bench", "--cases", "PG6", "--reference", "x"], "--reference is for the Taylor-Green bench"),
    (["validate", "poiseuille", "--n", "-3"], "must be >= 1"),
    (["validate", "poiseuille", "--n", "2"], "out of range"),
    (["bench", "--n", "5"], "n = 5 is out of range"),
])
def test_bad_input_exits_2_with_a_message(capsys, argv, message):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_console_script_runs_from_the_repository_root():
    # The `sphstudy` script that pip installs beside this interpreter is what users type; run it
    # from the checkout's root, where the source folder sphstudy/ (no compiled core) sits beside it.
    script = Path(sys.executable).with_name("sphstudy")
    assert script.is_file(), f"no console script at {script}: is the package installed in this environment?"
    root = Path(__file__).resolve().parents[1]
    out = subprocess.run([str(script), "validate", "couette", "--n", "8", "--json", "--threads", "1"],
                         capture_output=True, text=True, cwd=root, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads(out.stdout)["name"] == "couette"
    out = subprocess.run([str(script), "--help"], capture_output=True, text=True, cwd=root, timeout=60)
    assert out.returncode == 0 and "validate" in out.stdout and "analyze" in out.stdout


def test_cases_table(capsys):
    assert main(["cases", "--json"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert [r["case"] for r in records][:3] == ["PG6", "PG8", "PL4"] and len(records) == 13
    pl6 = next(r for r in records if r["case"] == "PL6")
    assert round(pl6["We"]) == 393 and pl6["mode_experiment"] == "Puls."
