"""The atomizer scenes (issue 6): geometry, open boundaries, outputs, resume, errors.

Runs use the smoke resolution (dx = 0.4 mm, about 9,400 particles) and a fraction of a
millisecond, so each takes a few seconds on 2 cores.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphstudy import Numerics, Simulation
from sphstudy.analysis.schema import load_probes
from sphstudy.atomizer import AtomizerRun, build_atomizer_scene, max_dx, preset
from sphstudy.atomizer.scene import ATOMIZER_NUMERICS
from sphstudy.campaign import child_environment
from sphstudy.cases.table import CASES
from sphstudy.config import KIND_CODES

DX = 0.4e-3
SHORT = 0.1e-3  # [s] simulated time of the short runs


def _cli(*args, check=True, **kw):
    # From a neutral folder, with the package this test imported: a checkout's own sphstudy/
    # folder (no compiled core in a fresh clone) must not shadow the installed package.
    return subprocess.run([sys.executable, "-P", "-m", "sphstudy.cli", *args], capture_output=True, text=True,
                          check=check, cwd=tempfile.gettempdir(), env=child_environment(), **kw)


@pytest.mark.parametrize("name", ["PL6", "AL2M5"])
def test_scene_is_mirror_symmetric(name):
    # The full slice is built symmetric about the axis, so any asymmetry of a run (flapping)
    # comes from the flow, not from the particles.
    s = build_atomizer_scene(name, DX).scene
    key = lambda p: set(map(tuple, np.round(p * 1e8).astype(np.int64)))  # noqa: E731
    assert key(s.positions) == key(s.positions * [1.0, -1.0])


def test_ducts_do_not_see_each_other_through_the_separator():
    # The parallel nozzle's 0.1 mm separator is thinner than dx: liquid (group 1) and gas
    # (groups 2, 3) particles inside the nozzle must have no pair.
    sim = Simulation(build_atomizer_scene("PL6", DX).scene, threads=2)
    group = sim.group
    liquid_duct = np.flatnonzero(group == 1)
    assert liquid_duct.size > 0
    for i in liquid_duct:
        nb = np.asarray(sim._solver.neighbors_of(int(i)))
        assert not np.any(np.isin(group[nb], (2, 3))), f"liquid-duct particle {i} sees a gas duct"


@pytest.mark.parametrize("name", ["PG6", "AG6"])
def test_gas_at_rest_stays_at_rest(name):
    # Every region shares one lattice, so a quiescent scene has no seam where
    # sum_b V_b grad W != 0 (p_back would turn one into a force on the light gas). Before the
    # common lattice the duct exits reached 65 m/s in 0.05 ms; round-off level now: measured
    # 5.5e-12 m/s (PG6) and 5.4e-12 m/s (AG6) after 20 us.  The bound leaves round-off 20x room
    # (another compiler's rounding), and lies 11 orders of magnitude below the old seam's speeds.
    s = build_atomizer_scene(name, DX).scene
    s = dataclasses.replace(s, velocities=np.zeros_like(s.velocities), wall_velocity=np.zeros_like(s.wall_velocity))
    sim = Simulation(s, threads=2)
    sim.advance_to(20e-6)
    fluid = sim.kind == KIND_CODES["fluid"]
    assert np.abs(sim.velocities[fluid]).max() < 1e-10


def test_gas_only_cases_take_the_single_phase_path():
    for name, c in CASES.items():
        s = build_atomizer_scene(name, DX).scene
        if c.liquid is None:
            assert len(s.phases) == 1 and s.surface_tension_phase == -1 and s.slice_terms.hoop == "off"
        else:
            assert len(s.phases) == 2 and s.surface_tension_phase == 1 and s.slice_terms.hoop == "paper"


def test_resolution_limit_is_checked():
    with pytest.raises(ValueError, match=r"dx = .* out of range for the ANG nozzle: allowed \(0, "):
        build_atomizer_scene("AG6", 1.01 * max_dx("ANG"))


def test_inflow_delivers_the_prescribed_mass_flow():
    # Gas enters through the two slots (flux U_g x slot width, set exactly on the lattice) and
    # the two entrainment slits (u_e x rows x dx). Particles convert a column at a time, at
    # list rebuilds, so the count may lag by one column per inlet: that is the tolerance.
    built = build_atomizer_scene("PG6", DX)
    sim = Simulation(built.scene, threads=2)
    t_end = 0.1e-3
    sim.advance_to(t_end)
    rho = built.scene.phases[0].rho0
    expected, column = 0.0, 0.0
    for g, duct in built.duct_of_group.items():
        if duct.length > 0:  # a gas slot
            expected += rho * duct.bulk_velocity * duct.width * t_end
            column += rho * DX * duct.width
        else:  # a slit: its rows carry u_e
            rows = int(np.sum((built.scene.group == g) & (built.scene.kind == KIND_CODES["inflow"]))) // 4
            expected += rho * duct.bulk_velocity * rows * DX * t_end
            column += rho * DX * rows * DX
    entered = sim.mass_in[0]
    assert abs(entered - expected) <= column, (entered, expected, column)


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("atomizer")
    records = {}
    for name in ("PL6", "AL2M5"):
        r = _cli("run", name, "--preset", "smoke", "--t-end", str(SHORT), "--out", str(out), "--no-progress", "--json",
                 "--snapshot-rate", "20000")
        records[name] = json.loads(r.stdout)
    return out, records


@pytest.mark.parametrize("name", ["PL6", "AL2M5"])
def test_run_outputs(short_runs, name):
    out, records = short_runs
    for suffix in (".nc", ".json", ".png", ".checkpoint.npz"):
        assert (out / f"{name}{suffix}").is_file()
    with xr.open_dataset(out / f"{name}.nc", decode_times=False) as ds:
        for v in list(ds.data_vars) + [c for c in ds.coords if c != "phase"]:
            assert ds[v].attrs.get("units"), f"{v} has no units"
            assert ds[v].attrs.get("long_name"), f"{v} has no long_name"
        assert ds.attrs["case"] == name and ds.attrs["status"] == "complete"
        assert ds.sizes["time"] == int(round(SHORT * preset("smoke").sample_rate)) + 1
        assert ds.sizes["probe"] == 8 and "image" in ds
        # Mass balance closes: inside(t) - inside(0) = in - out, per phase, to round-off.
        m, i, o = ds["mass_inside"].values, ds["mass_in"].values, ds["mass_out"].values
        lost = ds["mass_lost"].values
        residual = np.abs(m - m[0] - (i - i[0]) + (o - o[0]) + (lost - lost[0])) / m[0]
        assert lost[-1].sum() == 0.0  # no particle broke through a wall in this short run
        assert residual.max() < 1e-12
        assert i[-1, 0] - i[0, 0] > 0  # gas entered (the 0.7 m/s liquid needs 0.6 ms per column)
    probes = load_probes(out / f"{name}.nc")  # the analysis schema accepts the file
    assert float(probes["liquid"].max()) <= 1.0
    assert records[name]["mass_balance_residual"] < 1e-12


def test_particle_snapshots(short_runs):
    out, _ = short_runs
    with xr.open_dataset(out / "PL6_particles.nc") as ds:
        # 20 kHz over 0.1 ms: snapshots at 0, 50 and 100 us.
        np.testing.assert_allclose(ds["snapshot_time"].values, [0.0, 5e-5, 1e-4], atol=1e-12)
        assert int(ds["count"].sum()) == ds.sizes["record"]
        for v in ("x", "y", "u", "v", "p", "rho"):
            assert ds[v].attrs["units"] and ds[v].attrs["long_name"]
        assert np.isfinite(ds["p"].values).all()


def test_resume_equals_uninterrupted(tmp_path, short_runs):
    # Kill a run (SIGKILL, no clean-up) after its first checkpoint, resume it, and compare
    # with the uninterrupted run of the fixture: every sample equal, none lost or repeated.
    out, _ = short_runs
    cmd = [sys.executable, "-P", "-m", "sphstudy.cli", "run", "AL2M5", "--preset", "smoke", "--t-end", str(SHORT),
           "--out", str(tmp_path), "--no-progress", "--checkpoint-every", "0.3", "--snapshot-rate", "20000"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir(),
                            env=child_environment())
    checkpoint = tmp_path / "AL2M5.checkpoint.npz"
    deadline = time.monotonic() + 120
    while not checkpoint.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    killed = proc.poll() is None
    if killed:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert killed, "the run finished before it could be killed: make it longer"
    assert not (tmp_path / "AL2M5.nc").exists()
    r = _cli("run", "AL2M5", "--preset", "smoke", "--t-end", str(SHORT), "--out", str(tmp_path), "--no-progress",
             "--resume", "--snapshot-rate", "20000")
    assert "resuming AL2M5" in r.stderr
    for name in ("AL2M5.nc", "AL2M5_particles.nc"):
        with xr.open_dataset(out / name) as a, xr.open_dataset(tmp_path / name) as b:
            assert a.sizes == b.sizes
            for v in a.data_vars:
                np.testing.assert_array_equal(a[v].values, b[v].values, err_msg=f"{name}: {v}")
            for c in a.coords:
                np.testing.assert_array_equal(a[c].values, b[c].values, err_msg=f"{name}: {c}")


def test_resume_sets_another_runs_checkpoint_aside(tmp_path, short_runs):
    # The campaign always passes --resume; a checkpoint of other parameters (here a shorter
    # run) must not be continued: it is moved aside and the run starts from t = 0.
    out, _ = short_runs
    (tmp_path / "PL6.checkpoint.npz").write_bytes((out / "PL6.checkpoint.npz").read_bytes())
    r = _cli("run", "PL6", "--preset", "smoke", "--t-end", str(0.5 * SHORT), "--out", str(tmp_path), "--resume",
             "--no-progress")
    assert "written with other parameters" in r.stderr
    assert (tmp_path / "PL6.stale-checkpoint.npz").is_file()
    with xr.open_dataset(tmp_path / "PL6.nc") as ds:
        assert float(ds["time"][0]) == 0.0 and ds.sizes["time"] == int(round(0.5 * SHORT * 1e5)) + 1


@pytest.mark.parametrize("args, message", [
    (["run", "PX9"], "unknown case 'PX9'"),
    (["run", "PL6", "--preset", "huge"], "invalid choice: 'huge'"),
    (["run", "PL6", "--dx", "0.002"], "dx = 0.002"),
    (["run", "PL6", "--dx", "-1"], "must be > 0"),
    (["run", "PL6", "--inflow-turbulence", "2"], "inflow_turbulence = 2.0 is out of range"),
    (["run", "PL6", "--out", "/proc/sphstudy-cannot-write"], "cannot write there"),
])
def test_bad_input_exits_2_before_running(args, message):
    t0 = time.monotonic()
    r = _cli(*args, check=False)
    assert r.returncode == 2
    assert message in r.stderr
    assert time.monotonic() - t0 < 30


def test_blow_up_stops_with_step_particle_field_and_keeps_samples(tmp_path):
    from sphstudy.simulation import NumericalBlowUp

    # Provoked on purpose: time-step factors of 8, 32 times the defaults and far beyond the
    # explicit scheme's stability limit, with the paper's impulsive start (the quiet scheme's
    # inflow ramp would cap the step at its update interval) and the sample clock at 20 kHz, so
    # that dt reaches about 9 us: a gas particle exceeds 10 U_g within a few steps (step 3 at
    # 15 us, measured). The blow-up limit is lowered to 10 U_g from its default of 10 c.
    numerics = dataclasses.replace(ATOMIZER_NUMERICS, cfl_acoustic=8.0, cfl_force=8.0, cfl_viscous=8.0,
                                   max_speed=10 * CASES["PG6"].U_gas)
    run = AtomizerRun("PG6", preset("smoke").replace(sample_rate=20e3, frame_rate=20e3), tmp_path, progress=False,
                      numerics=numerics, scheme="paper")
    with pytest.raises(NumericalBlowUp, match=r"step \d+, t = .* particle \d+ .* field 'velocity'"):
        run.run()
    with xr.open_dataset(tmp_path / "PG6.partial.nc") as ds:
        assert ds.attrs["status"].startswith("numerical blow-up") and ds.sizes["time"] >= 1
