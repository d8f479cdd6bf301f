"""The README's commands and worked example stay true."""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_quickstart_is_what_ci_runs():
    # CI installs exactly as the quickstart does and runs its test command; the main job (the
    # hour-long demo campaign) is exercised by tests/test_workflow.py on smoke cases instead.
    block = re.search(r"## Quickstart.*?```bash\n(.*?)```", README, re.S).group(1).strip().splitlines()
    assert len(block) == 2, "the quickstart is two commands"
    ci = (ROOT / ".ci" / "run").read_text()
    install, run = block[0].split(" && ")
    assert install in ci and block[1] in ci
    assert run == "sphstudy campaign"
    from sphstudy.cli import build_parser

    assert build_parser().parse_args(run.split()[1:]).command == "campaign"


def test_analysis_worked_example(tmp_path, monkeypatch, capsys):
    if "sphstudy analyze probes.nc" not in README:
        pytest.fail("the README lost its worked example")
    code = re.search(r"#### Worked example.*?```python\n(.*?)```", README, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README worked example", "exec"), {})
    from sphstudy.cli import main

    assert main(["analyze", "probes.nc", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    console = re.search(r"\$ sphstudy analyze probes.nc\n(.*?)```", README, re.S).group(1)
    shown = dict(line.split(None, 1) for line in console.strip().splitlines())
    for key in ("f_peak_hz", "phase_rad", "wave_speed_m_s", "wavelength_m", "pod_f_hz"):
        assert got[key] == pytest.approx(float(shown[key]), rel=1e-5), key
    for key in ("symmetry", "mode"):
        assert got[key] == shown[key].strip()
