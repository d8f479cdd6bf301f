"""Faults (issue 14): a torn or corrupt checkpoint given to `sphstudy run --resume`, a corrupt or
foreign probe file given to `sphstudy analyze`, and runs killed with SIGKILL at random moments.

The runs are the smoke scene of AL2M5 for 30 us (4 samples, about 3 s on 1 core): long enough
to write checkpoints, snapshots and every output, short enough to repeat.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphstudy.analysis.cli import main as analyze_main
from sphstudy.atomizer import AtomizerRun, preset
from sphstudy.atomizer.kill_test import compare_outputs, kill_test, run_command
from sphstudy.campaign import child_environment

CASE = "AL2M5"
T_END = 30e-6  # [s]: 4 samples at the smoke preset's 100 kHz


def _preset():
    return preset("smoke").replace(t_end=T_END, threads=1, snapshot_rate=2.0 / T_END)


def _run(out: Path, resume: bool = False) -> dict:
    return AtomizerRun(CASE, _preset(), out, progress=False).run(resume=resume)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted run, its final checkpoint and outputs."""
    out = tmp_path_factory.mktemp("reference")
    _run(out)
    return out


# --- a checkpoint that cannot be read ---------------------------------------------------------
def _truncated(data: bytes) -> bytes:
    return data[: len(data) // 2]


def _truncated_to_header(data: bytes) -> bytes:
    return data[:100]


def _flipped_byte(data: bytes) -> bytes:
    # A byte inside the particle positions: the zip member's CRC no longer matches.
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        info = z.getinfo("sim_pos.npy")
    at = info.header_offset + 30 + len(info.filename) + info.compress_size // 2
    return data[:at] + bytes([data[at] ^ 0xFF]) + data[at + 1:]


def _empty(data: bytes) -> bytes:
    return b""


def _foreign_npz(data: bytes) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, weights=np.arange(10.0))
    return buf.getvalue()


def _missing_record(data: bytes) -> bytes:
    # A readable checkpoint of this very run (same fingerprint) that lacks the probe record.
    with np.load(io.BytesIO(data)) as z:
        arrays = {k: z[k] for k in z.files if k != "rec_time"}
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


@pytest.mark.parametrize("damage", [_truncated, _truncated_to_header, _flipped_byte, _empty, _foreign_npz,
                                    _missing_record])
def test_unreadable_checkpoint_is_set_aside_and_the_run_starts_afresh(reference, tmp_path, capsys, damage):
    good = (reference / f"{CASE}.checkpoint.npz").read_bytes()
    bad = damage(good)
    assert bad != good
    (tmp_path / f"{CASE}.checkpoint.npz").write_bytes(bad)
    other = tmp_path / "PL6.nc"  # another run's completed output in the same folder
    other.write_bytes(b"completed output of another run")
    _run(tmp_path, resume=True)
    err = capsys.readouterr().err
    assert f"{CASE}.checkpoint.npz cannot be read" in err and "starting from t = 0" in err, err
    assert "Traceback" not in err
    # Kept for inspection, byte for byte; the other output untouched; this run's outputs those of
    # the uninterrupted run (a fresh start, not a continuation of half-read state).
    assert (tmp_path / f"{CASE}.corrupt-checkpoint.npz").read_bytes() == bad
    assert other.read_bytes() == b"completed output of another run"
    assert compare_outputs(CASE, reference, tmp_path) == []


def test_unreadable_checkpoint_through_the_command_line(reference, tmp_path):
    (tmp_path / f"{CASE}.checkpoint.npz").write_bytes((reference / f"{CASE}.checkpoint.npz").read_bytes()[:4096])
    cmd = run_command(CASE, tmp_path, T_END, 1)
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=tempfile.gettempdir(), env=child_environment(),
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "cannot be read" in r.stderr and "Traceback" not in r.stderr
    assert (tmp_path / f"{CASE}.nc").is_file() and (tmp_path / f"{CASE}.corrupt-checkpoint.npz").is_file()


def test_a_completed_runs_checkpoint_resumes_to_the_same_outputs(reference, tmp_path):
    # Control for the tests above: an intact checkpoint is continued, not set aside.
    for name in (f"{CASE}.checkpoint.npz",):
        (tmp_path / name).write_bytes((reference / name).read_bytes())
    record = _run(tmp_path, resume=True)
    assert not (tmp_path / f"{CASE}.corrupt-checkpoint.npz").exists()
    assert record["steps"] == json.loads((reference / f"{CASE}.json").read_text())["steps"]
    assert compare_outputs(CASE, reference, tmp_path) == []


# --- a probe file that is not one -------------------------------------------------------------
def _probe_dataset() -> xr.Dataset:
    t = np.arange(256) * 1e-5
    return xr.Dataset({"liquid": (("time", "probe"), 0.5 + 0.5 * np.sin(2 * np.pi * 2e3 * t)[:, None] * [1, -1])},
                      coords={"time": ("time", t, {"units": "s"}), "probe_x": ("probe", [0.01, 0.01]),
                              "probe_y": ("probe", [1e-3, -1e-3])})


def _valid_probe_file(path: Path) -> Path:
    from sphstudy.atomizer.run import checksummed

    ds = _probe_dataset()
    ds.to_netcdf(path, format="NETCDF4", encoding=checksummed(ds))  # as `sphstudy run` writes it
    return path


def _probe_truncated(tmp: Path) -> Path:
    data = _valid_probe_file(tmp / "full.nc").read_bytes()
    (tmp / "cut.nc").write_bytes(data[: len(data) // 2])
    return tmp / "cut.nc"


def _flip_a_data_byte(path: Path) -> Path:
    data = bytearray(path.read_bytes())
    at = bytes(data).find(_probe_dataset()["liquid"].values.tobytes()[:64])
    assert at > 0
    data[at + 100] ^= 0xFF
    path.write_bytes(bytes(data))
    return path


def _probe_altered_byte(tmp: Path) -> Path:
    # One byte of the liquid record altered on disk: the variable's checksum fails.
    return _flip_a_data_byte(_valid_probe_file(tmp / "altered.nc"))


def _probe_foreign(tmp: Path) -> Path:
    # A valid netCDF file of something else (a weather station's record).
    ds = xr.Dataset({"temperature": ("hour", np.linspace(10, 20, 24), {"units": "degC"})},
                    coords={"hour": np.arange(24)})
    ds.to_netcdf(tmp / "weather.nc")
    return tmp / "weather.nc"


def _probe_empty(tmp: Path) -> Path:
    (tmp / "empty.nc").write_bytes(b"")
    return tmp / "empty.nc"


def _probe_checkpoint(tmp: Path) -> Path:
    buf = io.BytesIO()
    np.savez(buf, sim_pos=np.zeros((4, 2)))
    (tmp / "run.checkpoint.npz").write_bytes(buf.getvalue())
    return tmp / "run.checkpoint.npz"


def _probe_wrong_dims(tmp: Path) -> Path:
    ds = xr.open_dataset(_valid_probe_file(tmp / "full.nc")).load()
    ds["liquid"] = ds["liquid"].transpose().rename({"probe": "sensor"})
    ds.to_netcdf(tmp / "dims.nc")
    return tmp / "dims.nc"


@pytest.mark.parametrize("make, names", [
    (_probe_truncated, "'file'"), (_probe_altered_byte, "'file'"), (_probe_foreign, "'time'"),
    (_probe_empty, "'file'"), (_probe_checkpoint, "'file'"), (_probe_wrong_dims, "'liquid'"),
])
def test_analyze_refuses_a_corrupt_or_foreign_probe_file_with_status_2(tmp_path, capsys, make, names):
    path = make(tmp_path)
    assert analyze_main([str(path), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "Traceback" not in captured.err
    (line,) = captured.err.strip().splitlines()
    assert line.startswith("sphstudy analyze: error: probe schema: ") and names in line, line


def test_analyze_valid_probe_file_control(tmp_path, capsys):
    # The same file, undamaged, is accepted: the refusals above come from the damage.
    assert analyze_main([str(_valid_probe_file(tmp_path / "ok.nc")), "--json", "--start-up", "0"]) == 0
    assert json.loads(capsys.readouterr().out)["n_probes"] == 2


def test_an_altered_byte_without_checksums_goes_unseen(tmp_path):
    # The limit of the check above, and the reason `sphstudy run` writes checksums: the same byte
    # altered in a file written without them reads back as a slightly different liquid presence.
    from sphstudy.analysis.schema import load_probes

    path = tmp_path / "plain.nc"
    _probe_dataset().to_netcdf(path, format="NETCDF4")
    changed = load_probes(_flip_a_data_byte(path))["liquid"].values - _probe_dataset()["liquid"].values
    assert 0 < np.abs(changed).max() < 1e-2


def test_run_outputs_carry_checksums(reference):
    with xr.open_dataset(reference / f"{CASE}.nc", decode_times=False) as ds:
        assert all(ds[v].encoding.get("fletcher32") for v in ds.data_vars if ds[v].dtype.kind in "iuf")


def test_analyze_corrupt_file_through_the_console_script(tmp_path):
    script = Path(sys.executable).with_name("sphstudy")
    r = subprocess.run([str(script), "analyze", str(_probe_truncated(tmp_path))], capture_output=True, text=True,
                       timeout=120, cwd=tempfile.gettempdir())
    assert r.returncode == 2 and "probe schema: 'file'" in r.stderr and "Traceback" not in r.stderr


# --- SIGKILL at random moments ----------------------------------------------------------------
def test_kill_during_a_checkpoint_write_then_resume(reference, tmp_path):
    # Watch for the checkpoint's temporary file and kill the run while it is being written (a
    # write takes milliseconds; up to 3 tries, each in a fresh folder).
    for attempt in range(3):
        out = tmp_path / f"try{attempt}"
        out.mkdir()
        tmp_checkpoint = out / f".{CASE}.checkpoint.npz.tmp"
        proc = subprocess.Popen(run_command(CASE, out, T_END, 1), stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, cwd=tempfile.gettempdir(), env=child_environment())
        deadline = time.monotonic() + 120
        while not tmp_checkpoint.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.0002)
        caught = proc.poll() is None and tmp_checkpoint.exists()
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        if caught:
            break
    assert caught, "no kill landed inside a checkpoint write in 3 tries"
    assert tmp_checkpoint.exists()  # the torn write is left behind, under its temporary name only
    r = subprocess.run(run_command(CASE, out, T_END, 1), capture_output=True, text=True,
                       cwd=tempfile.gettempdir(), env=child_environment(), timeout=300)
    assert r.returncode == 0 and "cannot be read" not in r.stderr, r.stderr[-2000:]
    assert compare_outputs(CASE, reference, out) == []


def test_seeded_random_kills_then_resume_give_the_uninterrupted_outputs(reference, tmp_path):
    # 6 kills at seeded random moments; `sphstudy kill-test` runs many more (README). Compared
    # with the run left alone, in a subprocess and in this process (the fixture).
    result = kill_test(CASE, kills=6, seed=14, t_end=T_END, threads=1, workdir=tmp_path, reference=reference)
    assert result["problems"] == [] and result["identical"]
    # Most starts are killed, and past the start-up: the moments are inside the run.
    assert result["kills"] >= 4 and result["kills"] - result["kills_landed_in"]["start-up"] >= 2, result


def test_a_run_resumed_mid_way_records_the_particle_count_at_t0(tmp_path):
    # Found by `sphstudy kill-test`: a resumed run's record gave the particle count at the
    # checkpoint as particles_start (9418 against 9414 at 0.1 ms). Over 0.1 ms the inlets add
    # particles; resume from the checkpoint of sample 5 of 11 and compare the records.
    p = preset("smoke").replace(t_end=0.1e-3, threads=1, checkpoint_interval=1e-6)
    whole, part = tmp_path / "whole", tmp_path / "part"
    run = AtomizerRun(CASE, p, whole, progress=False)
    save = run.save_checkpoint

    def save_and_keep(sim, next_sample):
        save(sim, next_sample)
        if next_sample == 5:
            part.mkdir()
            (part / f"{CASE}.checkpoint.npz").write_bytes((whole / f"{CASE}.checkpoint.npz").read_bytes())

    run.save_checkpoint = save_and_keep
    first = run.run()
    second = AtomizerRun(CASE, p, part, progress=False).run(resume=True)
    assert first["particles_end"] != first["particles_start"]  # the count does change: the test can fail
    assert second["particles_start"] == first["particles_start"]
    assert compare_outputs(CASE, whole, part) == []
