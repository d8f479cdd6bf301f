"""The snakemake campaign (workflow/): its DAG, its config checks, and a real smoke campaign.

Every run happens in a temporary folder with a copy of the workflow, so that a test can edit an
analysis script without touching the repository.  The end-to-end campaign runs the real
`sphstudy run --preset smoke` on two cases (one per nozzle) and is shared by the tests after it.
"""

import csv
import importlib.util
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from sphstudy.campaign import child_environment, job_command
from sphstudy.cases.table import CASES

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / "workflow"
# One case per nozzle, both with liquid: they make Table 3 and both panels of Fig. 8.
SMOKE_CASES = ("PL4", "AL2M4")


def campaign(*argv, cwd: Path, workflow: Path = WORKFLOW) -> subprocess.CompletedProcess:
    """`sphstudy campaign ...` (through the module, so the test does not depend on PATH)."""
    return subprocess.run([sys.executable, "-P", "-m", "sphstudy.campaign", "--workflow-dir", str(workflow), *argv],
                          cwd=cwd, env=child_environment(), capture_output=True, text=True, timeout=900)


def snakemake(*argv, cwd: Path, workflow: Path = WORKFLOW) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-P", "-m", "snakemake", "--snakefile", str(workflow / "Snakefile"),
                           "--cores", "1", *argv], cwd=cwd, env=child_environment(), capture_output=True,
                          text=True, timeout=300)


def test_job_command_imports_the_installed_package_from_the_repository_root():
    # `sphstudy campaign` runs its jobs in the folder it was started from, which for the README's
    # quickstart is the root of a clone.  That folder's sphstudy/ is the source, with no compiled
    # _core: a job command that lets the working directory onto sys.path (plain `python -m`)
    # imports it and stops with "cannot import name '_core'".  `validate` needs the core.  The
    # command must hold by itself, without the PYTHONSAFEPATH that child_environment adds too.
    environment = {k: v for k, v in child_environment().items() if k != "PYTHONSAFEPATH"}
    out = subprocess.run([*shlex.split(job_command()), "validate", "poiseuille", "--n", "8", "--json"],
                         cwd=ROOT, env=environment, capture_output=True, text=True, timeout=120)
    assert "ImportError" not in out.stderr, out.stderr[-2000:]
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads(out.stdout)["name"] == "poiseuille"


def job_counts(output: str) -> dict[str, int]:
    """The "Job stats" table of a snakemake dry run, as {rule: count}."""
    counts = {}
    if "Job stats:" not in output:  # "Nothing to be done"
        assert "Nothing to be done" in output, output
        return counts
    table = output.split("Job stats:", 1)[1]
    for line in table.splitlines()[3:]:
        fields = line.split()
        if len(fields) != 2 or not fields[1].isdigit():
            break
        counts[fields[0]] = int(fields[1])
    return counts


def load_script(name: str):
    """A workflow script as a module (its snakemake entry point runs only under snakemake)."""
    spec = importlib.util.spec_from_file_location(name, WORKFLOW / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def default_sweep() -> list[tuple[str, str, int]]:
    config = yaml.safe_load((WORKFLOW / "config" / "config.yaml").read_text())["accuracy"]
    sweep = config["sweeps"][config["sweep"]]
    return [(name, kernel, n) for name, spec in sweep.items() for kernel in spec["kernels"] for n in spec["n"]]


def test_dry_run_has_one_simulation_per_table2_case_and_the_aggregates(tmp_path):
    result = campaign("--dry-run", "--preset", "demo", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    counts = job_counts(result.stdout + result.stderr)
    simulated = set(re.findall(r"rule simulate:.*?wildcards: case=(\w+)", result.stdout + result.stderr, re.S))
    assert simulated == set(CASES)
    assert counts["simulate"] == counts["analyse_case"] == len(CASES)
    for aggregate in ("table3_csv", "cases_csv", "fig6_profiles", "fig8_frequency", "campaign_record",
                      "accuracy_csv", "all"):
        assert counts[aggregate] == 1, aggregate
    sweep = default_sweep()
    assert counts["validate_case"] == len(sweep)
    assert counts["pareto_plot"] == len({name for name, _, _ in sweep})
    assert not (tmp_path / "results").exists(), "a dry run must not write results"


@pytest.mark.parametrize("argv, key, allowed", [
    (["--config", "preset=bogus"], "'preset'", "smoke, demo, study, quick, paper"),
    (["--config", "cases=PL4,NOPE"], "'cases'", "PG6, PG8, PL4"),
    (["--config", "dx_m=-1e-4"], "'dx_m'", "a number > 0"),
    (["--config", "spectrum_segments=0"], "'spectrum_segments'", "a whole number > 0"),
    (["--configfile", "negative_n.yaml"], "'accuracy.sweeps.default.couette.n'", "whole numbers >= 4"),
])
def test_bad_config_fails_before_any_job(tmp_path, argv, key, allowed):
    (tmp_path / "negative_n.yaml").write_text("accuracy:\n  sweeps:\n    default:\n      couette: {n: [10, -5]}\n")
    result = snakemake(*argv, cwd=tmp_path)
    assert result.returncode != 0
    message = next(line for line in result.stderr.splitlines() if line.startswith("bad campaign config"))
    assert key in message and allowed in message, message
    assert not (tmp_path / "results").exists(), "no job may run on a bad config"


@pytest.mark.parametrize("argv, message", [
    (["--preset", "bogus"], "--preset: unknown preset 'bogus'; allowed: smoke, demo, study, quick, paper"),
    (["--cases", "PL4,XX"], "--cases: unknown case 'XX'; allowed: all, or any of PG6"),
    (["--cores", "-2"], "--cores: must be a whole number > 0"),
    (["--profile", "no_such_profile"], "--profile: no profile 'no_such_profile'; allowed: a folder, or one of slurm"),
])
def test_campaign_rejects_bad_arguments_before_snakemake(tmp_path, argv, message):
    result = campaign(*argv, cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert not (tmp_path / ".snakemake").exists(), "snakemake must not have started"


def test_pareto_front_is_the_set_of_non_dominated_runs():
    pareto_front = load_script("pareto_plot").pareto_front
    rng = np.random.default_rng(7)
    for _ in range(50):
        points = [tuple(p) for p in rng.integers(0, 6, size=(8, 2)).astype(float)]  # ties on purpose
        dominated = {i for i, p in enumerate(points) for q in points
                     if q[0] <= p[0] and q[1] <= p[1] and q != p}
        # Among exact duplicates the front keeps one representative.
        expected = {points[i] for i in range(len(points)) if i not in dominated}
        front = pareto_front(points)
        assert {points[i] for i in front} == expected
        assert len(front) == len(expected)


def test_fig8_says_how_far_each_peak_stands_out():
    # A broadband spectrum's highest top (AL2M6 at the study preset: 1.05x the next) must not be
    # drawn as the same kind of point as a clear peak (AL2M5: 3.2x); a case without one, no ratio.
    fig8 = load_script("fig8_frequency")
    summaries = {
        case: {"mdot_gas_kg_h": mdot, "f_peak_hz": f, "f_resolution_hz": 54.0, "f_peak_over_next": ratio,
               "mode_table3": None}
        for case, mdot, f, ratio in (("AL2M4", 4, None, None), ("AL2M5", 5, 219.0, 3.2), ("AL2M6", 6, 914.0, 1.0525))
    }
    rows = fig8.panel_rows({"ANG, L2": ["AL2M4", "AL2M5", "AL2M6"]}, summaries)
    assert [row["f_peak_over_next"] for row in rows] == [None, 3.2, 1.0525]
    assert [fig8.point_label(row) for row in rows] == [
        "AL2M4", "AL2M5 (3.20x)", "AL2M6 (1.05x)"]
    assert set(fig8.COLUMNS) >= set(rows[0]), "every row key is a CSV column"


@pytest.mark.parametrize("observed, reference, verdict", [
    ("Puls.", "Puls.", "yes"), ("Flap.", "Puls.", "no"), ("Puls./Flap.", "Flap.", "partial"),
    ("Flap.", "Puls./Flap.", "partial"), (None, "Puls.", "n/a"),
])
def test_table3_agreement(observed, reference, verdict):
    assert load_script("table3").agreement(observed, reference) == verdict


def synthetic_probes(path: Path, case: str, *, fs_hz: float, n: int, arrival_s: float, f_hz: float = 437.0) -> Path:
    """A probe file as `sphstudy run` writes one for ``case``: a pair 1 mm above and below the axis
    at 2 D_l, dry until the jet arrives at ``arrival_s``, then flapping at ``f_hz`` with noise."""
    import xarray as xr

    rng = np.random.default_rng(5)
    t = np.arange(n) / fs_hz
    wave = 0.3 * np.sin(2 * np.pi * f_hz * t)[:, None] * np.array([1.0, -1.0])
    liquid = np.clip(0.5 + wave + 0.05 * rng.standard_normal((n, 2)), 0, 1)
    liquid[t < arrival_s] = 0.0
    info = CASES[case]
    xr.Dataset({"liquid": (("time", "probe"), liquid)},
               coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", [4e-3, 4e-3]),
                       "probe_y": ("probe", [1e-3, -1e-3])},
               attrs={"case": case, "U_gas_m_s": info.U_gas, "preset": "synthetic"}).to_netcdf(path)
    return path


@pytest.mark.parametrize("fs_hz, n, mode, agreement_experiment, agreement_paper", [
    (50e3, 50, None, "n/a", "n/a"),  # the demo's 1 ms: all start-up (1.47 ms for PL6)
    (20e3, 4000, "Flap.", "no", "partial"),  # 0.2 ms: 87 periods after the start-up
])
def test_table3_gives_an_agreement_only_from_a_record_that_supports_it(
        tmp_path, fs_hz, n, mode, agreement_experiment, agreement_paper):
    # PL6: the demo's Table 3 called it pulsating ("yes" against the experiment) from the
    # symmetric step of a jet that had just left the nozzle.
    probes = synthetic_probes(tmp_path / "PL6.nc", "PL6", fs_hz=fs_hz, n=n, arrival_s=0.3e-3)
    record = tmp_path / "record.json"
    record.write_text("{}")
    summary = load_script("analyse_case").summarise(str(probes), str(record), "PL6")
    assert summary["mode_table3"] == mode
    assert summary["start_up_s"] == pytest.approx(3 * 0.04 / CASES["PL6"].U_gas)
    if mode is None:
        assert summary["mode"] == summary["symmetry"] == "undetermined"
        assert "start-up" in summary["undetermined_reason"]
        assert summary["f_peak_hz"] is None
    else:
        assert summary["undetermined_reason"] is None and summary["f_peak_hz"] == pytest.approx(437, abs=10)
    table3 = load_script("table3")
    [row] = table3.table3_rows([summary])
    assert row["mode_this_run"] == (mode or "undetermined")
    assert (row["agreement_experiment"], row["agreement_paper_simulation"]) == (agreement_experiment, agreement_paper)
    table3.write_csv([row], tmp_path / "table3.csv")
    with open(tmp_path / "table3.csv", newline="") as handle:
        assert next(csv.DictReader(handle))["agreement_experiment"] == agreement_experiment


@pytest.fixture(scope="module")
def smoke_campaign(tmp_path_factory):
    """A smoke campaign of two cases through `sphstudy campaign`, with its report."""
    root = tmp_path_factory.mktemp("campaign")
    workflow = root / "workflow"
    shutil.copytree(WORKFLOW, workflow)
    result = campaign("--preset", "smoke", "--cases", ",".join(SMOKE_CASES), "--cores", "2", "--target", "report",
                      cwd=root, workflow=workflow)
    logs = "\n".join(f"--- {p}\n{p.read_text()[-2000:]}" for p in sorted(root.glob("results/smoke/logs/**/*.log")))
    assert result.returncode == 0, result.stderr[-4000:] + logs
    return root, workflow


def test_smoke_campaign_writes_table3_summaries_and_report(smoke_campaign):
    root, _ = smoke_campaign
    run = root / "results" / "smoke"
    with open(run / "table3.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [row["case"] for row in rows] == list(SMOKE_CASES)
    agreement = load_script("table3").agreement
    for row in rows:
        case = CASES[row["case"]]
        summary = json.loads((run / row["case"] / "summary.json").read_text())
        assert row["mode_experiment"] == case.mode_experiment
        assert row["mode_paper_simulation"] == case.mode_paper_simulation
        assert row["mode_this_run"] == load_script("table3").mode_shown(summary)
        assert row["agreement_experiment"] == agreement(summary["mode_table3"], case.mode_experiment)
        # 0.2 ms lies inside the start-up (3 x 40 mm / U_g = 2.2 ms for PL4): no verdict, no agreement.
        assert summary["start_up_s"] > summary["record_length_s"]
        assert row["mode_this_run"] == "undetermined" and row["agreement_experiment"] == "n/a"
        assert summary["mode_table3"] in (None, "Puls.", "Flap.", "Puls./Flap.")
        # A quantity is either given or explained: a smoke record is too short for some of them.
        if summary["f_peak_hz"] is None or summary["mode_table3"] is None:
            assert summary["notes"], summary
        else:
            assert summary["f_resolution_hz"] > 0
        assert summary["run"]["steps"] > 0 and summary["run"]["n_particles"] > 0
    assert (run / "fig8_frequency.png").stat().st_size > 0
    assert not (run / "fig6_profiles.png").exists(), "no gas-only case was asked for"
    report = (run / "report.html").read_text()
    for shown in ("table3.csv", "fig8_frequency.png", "cases.csv", "PL4.png"):
        assert shown in report, shown


def test_analysis_change_reruns_only_the_analysis(smoke_campaign):
    root, workflow = smoke_campaign
    script = workflow / "scripts" / "analyse_case.py"
    original, stat = script.read_text(), script.stat()
    script.write_text(original + "\n# an edit to the analysis\n")
    try:
        result = campaign("--preset", "smoke", "--cases", ",".join(SMOKE_CASES), "--target", "report", "--dry-run",
                          cwd=root, workflow=workflow)
    finally:  # the tests after this one start from an up-to-date campaign: snakemake reads the time too
        script.write_text(original)
        os.utime(script, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert result.returncode == 0, result.stderr
    counts = job_counts(result.stdout + result.stderr)
    assert "simulate" not in counts, counts
    assert counts["analyse_case"] == len(SMOKE_CASES)


def test_spectrum_segments_change_reruns_only_the_analysis(smoke_campaign):
    root, workflow = smoke_campaign
    unchanged = campaign("--preset", "smoke", "--cases", ",".join(SMOKE_CASES), "--target", "report", "--dry-run",
                         cwd=root, workflow=workflow)
    assert unchanged.returncode == 0, unchanged.stderr
    assert "analyse_case" not in job_counts(unchanged.stdout + unchanged.stderr)  # up to date before the change
    result = campaign("--preset", "smoke", "--cases", ",".join(SMOKE_CASES), "--target", "report", "--dry-run",
                      "--set", "spectrum_segments=4", cwd=root, workflow=workflow)
    assert result.returncode == 0, result.stderr
    counts = job_counts(result.stdout + result.stderr)
    assert "simulate" not in counts, counts
    assert counts["analyse_case"] == len(SMOKE_CASES)


def test_lost_output_is_resimulated_with_resume(smoke_campaign):
    """What a killed campaign leaves (a case without its probe file) is simulated again, and the
    simulation is asked to resume from its checkpoint."""
    root, workflow = smoke_campaign
    # A simulation killed before its end has written neither its probe file nor what is built on it
    # (snakemake does not rebuild a missing file whose consumers are all present and up to date).
    run = root / "results" / "smoke"
    for built in (run / "PL4" / "PL4.nc", run / "PL4" / "summary.json", run / "table3.csv"):
        built.unlink()
    result = campaign("--preset", "smoke", "--cases", ",".join(SMOKE_CASES), "--target", "table3", "--dry-run",
                      cwd=root, workflow=workflow)
    assert result.returncode == 0, result.stderr
    output = result.stdout + result.stderr
    assert job_counts(output)["simulate"] == 1
    commands = [line for line in output.splitlines() if " run PL4 " in line]
    assert commands and all("--resume" in line for line in commands), output



def test_accuracy_study_tables_and_plots_a_sweep(tmp_path):
    result = campaign("--target", "accuracy", "--accuracy-sweep", "tiny", "--cores", "2", cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-4000:]
    config = yaml.safe_load((WORKFLOW / "config" / "config.yaml").read_text())
    sweep = config["accuracy"]["sweeps"]["tiny"]
    with open(tmp_path / "results" / "accuracy" / "accuracy.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    expected = {(name, kernel, n) for name, spec in sweep.items() for kernel in spec["kernels"] for n in spec["n"]}
    assert {(r["case"], r["kernel"], int(r["n"])) for r in rows} == expected
    for row in rows:
        assert int(row["particles"]) > 0 and int(row["steps"]) > 0
        # The tiny sweep is Couette at n = 8 and 10: measured 1.9e-3 and 1.6e-3 (quintic), 3.2e-3
        # and 2.6e-3 (Wendland C2); the bound is about twice the largest.
        assert float(row["wall_s"]) > 0 and 0 <= float(row["error"]) < 6.5e-3
    for name in sweep:
        assert (tmp_path / "results" / "accuracy" / f"{name}_pareto.png").stat().st_size > 0


def test_fig6_draws_each_case_beside_its_slot_jet(tmp_path):
    """The reference the jets' peak, width and direction are read against: the slot's 1/7-power
    exit profile carried straight to the LDA line. It must carry each slot's flow: across the
    parallel nozzle's slot the mean u is U_g; the angle nozzle's exit section is H_g cos 30 wide
    across its flow at U_g, so the flux of u through the line, the integral of u dy, must be
    U_g H_g cos 30 (by the trapezoidal rule on 20,001 points: 1e-5 relative at the walls'
    1/7-power cusps), its flow 30 degrees towards the axis (v / u = -tan 30 above the axis) and its
    band shifted by x tan 30 towards the axis; zero outside. The figure is drawn for both
    nozzles from summaries of the committed schema."""
    script = load_script("fig6_profiles")
    from sphstudy.atomizer.nozzle import LDA_LINE_X
    from sphstudy.cases.table import NOZZLES

    for case, nozzle in (("PG6", "PAR"), ("AG6", "ANG")):
        assert CASES[case].nozzle == nozzle
        geometry, x = NOZZLES[nozzle], LDA_LINE_X[nozzle]
        theta = np.radians(geometry["angle_deg"])
        r_i = geometry["D_l"] / 2 + geometry["e_s"]
        y = np.linspace(r_i - x * np.tan(theta), r_i - x * np.tan(theta) + geometry["H_g"], 20001)
        u, v = script.slot_jet(nozzle, 81.9, x, y)
        assert np.trapezoid(u, y) == pytest.approx(81.9 * geometry["H_g"] * np.cos(theta), rel=1e-4)
        assert np.allclose(v[1:-1], -np.tan(theta) * u[1:-1], rtol=1e-12, atol=0.0)
        u_below, v_below = script.slot_jet(nozzle, 81.9, x, -y)
        assert np.array_equal(u_below, u) and np.array_equal(v_below, -v)
        outside = np.array([0.0, y[0] - 0.05e-3, y[-1] + 0.05e-3, -3.5e-3])
        assert script.slot_jet(nozzle, 81.9, x, outside)[0].tolist() == [0.0, 0.0, 0.0, 0.0]

    line = np.linspace(-5e-3, 5e-3, 81)
    summaries = [{"case": name, "nozzle": CASES[name].nozzle, "mdot_gas_kg_h": CASES[name].mdot_gas_kg_h,
                  "U_gas_m_s": CASES[name].U_gas,
                  "profiles": {"line_y_m": line.tolist(),
                               **{f"{q}_m_s": np.cos(line * 1e3).tolist() for q in ("u_mean", "u_rms", "v_mean", "v_rms")}}}
                 for name in ("PG6", "AG6")]
    figure = tmp_path / "fig6.png"
    script.plot(summaries, str(figure), "smoke")
    assert figure.stat().st_size > 10_000
