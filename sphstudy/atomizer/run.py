"""``sphstudy run``: one Table 2 case from start (or its last checkpoint) to its outputs.

Outputs in the output folder:
  CASE.nc              probes, LDA line, images, mass balance, metadata (probe schema)
  CASE.json            the run record: wall time, steps, particles, mass balance, rates
  CASE.png             the final state (liquid red, gas coloured by speed)
  CASE_particles.nc    full particle snapshots, when the preset's snapshot_rate > 0
  CASE.checkpoint.npz  the last checkpoint (kept after the run; --resume continues from it)
Every file is written to a temporary name and renamed, so a killed run never leaves a torn file;
the netCDF files carry a Fletcher-32 checksum per variable, so one altered afterwards fails its
read (``sphstudy analyze`` exits 2) instead of giving altered values. A checkpoint that cannot be
read whole (torn, altered: each member's CRC, or not a checkpoint) is moved to
CASE.corrupt-checkpoint.npz and the run starts from t = 0.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import resource
import sys
import time
from pathlib import Path

import numpy as np

from .. import __version__
from ..cases.table import CASES, FLUIDS, NOZZLES
from ..config import KIND_CODES
from .duct_widths import duct_widths, width_warning
from .inflow_turbulence import InflowTurbulence
from .presets import Preset
from .recorder import Recorder
from .scene import AtomizerScene, build_atomizer_scene, inflow_velocity
from .schemes import DEFAULT_SCHEME, Scheme, ramp_factor, scheme as named_scheme
from .snapshot import write_snapshot_png

#: Least number of inflow updates over the ramp (see AtomizerRun.__init__).
RAMP_UPDATES = 200


SNAPSHOT_FIELDS = ("pos", "vel", "p", "rho", "phase", "kind")


class RunError(ValueError):
    """Bad input to a run, found before it starts."""


class CheckpointError(Exception):
    """A checkpoint that cannot be read whole (truncated, corrupt, or not a checkpoint)."""


#: Numerics options added after long runs had started, with their default: left out of the
#: fingerprint at that value, so that a checkpoint written before the option existed still
#: resumes (riemann_dissipation = 0 is the former physics, and the switch then does nothing),
#: and counted once set.
OPTIONS_ADDED_OFF = {"riemann_dissipation": 0.0, "riemann_switch": True}
#: The same for the scheme's options.
SCHEME_OPTIONS_ADDED_OFF = {"inflow_profile_on_lattice": False, "aligned_inclined_walls": False,
                            "return_to_ducts": False}


def _atomic_write(path: Path, write) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    write(tmp)
    os.replace(tmp, path)


def checksummed(ds) -> dict:
    """netCDF encoding with a Fletcher-32 checksum on every numeric variable: a byte altered on
    disk then fails the read (HDF error) instead of changing a value silently."""
    return {v: {"fletcher32": True} for v in list(ds.data_vars) + list(ds.coords) if ds[v].dtype.kind in "iufb"}


def check_output_dir(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".sphstudy-write-test"
        probe.write_text("ok")
        probe.unlink()
    except OSError as exc:
        raise RunError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None


class AtomizerRun:
    """One case at one preset, with its recorder, clock and checkpoints."""

    def __init__(self, case: str, preset: Preset, out: Path, progress: bool = True, numerics=None,
                 scheme: "str | Scheme" = DEFAULT_SCHEME):
        if case not in CASES:
            raise RunError(f"unknown case {case!r}: allowed {', '.join(CASES)}")
        preset.validate()
        self.case, self.preset, self.out = case, preset, Path(out)
        self.progress = progress
        try:
            sch = scheme if isinstance(scheme, Scheme) else named_scheme(scheme)
        except ValueError as exc:
            raise RunError(f"--scheme: {exc}") from None
        self.built: AtomizerScene = build_atomizer_scene(case, preset.dx, numerics=numerics, scheme=sch)
        self.ramp_time = self.built.ramp_time
        self.duct_widths = duct_widths(self.built)
        c = self.built.case
        self.is_liquid_case = c.liquid is not None
        nz = NOZZLES[c.nozzle]
        self.recorder = Recorder(nz["D_l"], self.built.geometry.lda_line_x, self.built.liquid_phase,
                                 len(self.built.scene.phases), images=self.is_liquid_case)
        self.n_samples = int(math.floor(preset.t_end * preset.sample_rate + 1e-9)) + 1
        self.frame_every = max(1, int(round(preset.sample_rate / preset.frame_rate)))
        self.snapshot_every = (max(1, int(round(preset.sample_rate / preset.snapshot_rate)))
                               if preset.snapshot_rate > 0 else 0)
        self.turbulence = {}
        if preset.inflow_turbulence > 0:
            for g, duct in self.built.duct_of_group.items():
                if duct.phase == "gas" and duct.length > 0:
                    self.turbulence[g] = InflowTurbulence(g, preset.inflow_turbulence, duct.width,
                                                          self.built.centre_velocity[g])
        f_max = max((t.f_max for t in self.turbulence.values()), default=0.0)
        # Inflow updates at least 8 times per period of the fastest inflow mode, and during the
        # ramp at least RAMP_UPDATES times over it: each update is a small impulsive change of the
        # inflow speed, 1 / RAMP_UPDATES of it at most, with a pulse of rho c dU / 2.
        self.substeps = max(1, int(math.ceil(8 * f_max / preset.sample_rate))) if f_max else 1
        self.ramp_substeps = (max(self.substeps, int(math.ceil(RAMP_UPDATES / (self.ramp_time * preset.sample_rate))))
                              if self.ramp_time > 0 else self.substeps)
        self.snapshots = []
        self.paths = {k: self.out / f"{case}{suffix}" for k, suffix in (
            ("nc", ".nc"), ("json", ".json"), ("png", ".png"), ("particles", "_particles.nc"),
            ("checkpoint", ".checkpoint.npz"), ("partial", ".partial.nc"))}

    # --- identity of a run, to refuse a checkpoint of another one -------------------------
    def fingerprint(self) -> str:
        def without_added_off(numerics) -> dict:
            fields = dataclasses.asdict(numerics)
            return {k: v for k, v in fields.items() if not (k in OPTIONS_ADDED_OFF and v == OPTIONS_ADDED_OFF[k])}

        scheme = {k: v for k, v in dataclasses.asdict(self.built.scheme).items()
                  if not (k in SCHEME_OPTIONS_ADDED_OFF and v == SCHEME_OPTIONS_ADDED_OFF[k])}
        scheme["numerics"] = without_added_off(self.built.scheme.numerics)
        params = {"case": self.case, "preset": dataclasses.asdict(self.preset), "version": __version__,
                  "numerics": without_added_off(self.built.scene.numerics), "scheme": scheme}
        params["preset"].pop("threads")
        params["preset"].pop("checkpoint_interval")
        return hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:16]

    def attrs(self) -> dict:
        c = self.built.case
        s = self.built.scene
        return {
            "title": f"sphstudy atomizer run {c.name}",
            "case": c.name, "preset": self.preset.name, "nozzle": c.nozzle, "liquid": c.liquid or "none (gas only)",
            "U_gas_m_s": c.U_gas, "mdot_gas_kg_h": c.mdot_gas_kg_h,
            "U_liquid_m_s": FLUIDS[c.liquid]["U"] if c.liquid else 0.0,
            "dx_m": s.dx, "t_end_s": self.preset.t_end, "sample_rate_hz": self.preset.sample_rate,
            "frame_rate_hz": self.preset.sample_rate / self.frame_every,
            "p_back_pa": s.p_back, "inflow_turbulence": self.preset.inflow_turbulence,
            "scheme": self.built.scheme.name, "inflow_ramp_s": self.ramp_time,
            "mode_experiment": c.mode_experiment or "", "mode_paper_simulation": c.mode_paper_simulation or "",
            "parameters_json": json.dumps({"preset": dataclasses.asdict(self.preset),
                                           "numerics": dataclasses.asdict(s.numerics),
                                           "slice_terms": dataclasses.asdict(s.slice_terms),
                                           "scheme": dataclasses.asdict(self.built.scheme)}),
            "code_version": f"sphstudy {__version__}", "fingerprint": self.fingerprint(),
            "Conventions": "CF-1.8 (units and long names on every variable)",
        }

    # --- inflow ---------------------------------------------------------------------------
    def set_inflow(self, sim, t: float) -> None:
        """The buffers' velocity at time t: the profile, times the ramp, plus the turbulence."""
        ramping = self.ramp_time > 0 and t <= self.ramp_time
        if not self.turbulence and not ramping:
            return
        ramp = ramp_factor(t, self.ramp_time)
        kind, group = sim.kind, sim.group
        wall_vel, pos = sim.wall_velocity, sim.positions
        groups = self.built.duct_of_group if ramping else self.turbulence
        for g in groups:
            sel = np.flatnonzero((kind == KIND_CODES["inflow"]) & (group == g))
            if sel.size == 0:
                continue
            duct = self.built.duct_of_group[g]
            _, n = duct.local(pos[sel])
            u = inflow_velocity(duct, n, self.built.centre_velocity[g])
            turb = self.turbulence.get(g)
            if turb is not None:
                along, across = turb.factors(t, n)
                u_c = self.built.centre_velocity[g] * duct.velocity_shape(n)
                u = u + np.outer(u_c * along, duct.direction) + np.outer(u_c * across, duct.normal)
            wall_vel[sel] = ramp * u

    # --- checkpoints ----------------------------------------------------------------------
    def save_checkpoint(self, sim, next_sample: int) -> None:
        arrays = {f"sim_{k}": np.asarray(v) for k, v in sim.state().items()}
        arrays.update(self.recorder.arrays())
        if self.snapshots:  # the particle snapshots taken so far survive a kill too
            arrays["snap_time"] = np.array([snap["time"] for snap in self.snapshots])
            arrays["snap_count"] = np.array([len(snap["pos"]) for snap in self.snapshots])
            for k in SNAPSHOT_FIELDS:
                arrays[f"snap_{k}"] = np.concatenate([snap[k] for snap in self.snapshots])
        arrays["next_sample"] = np.array(next_sample)
        arrays["fingerprint"] = np.array(self.fingerprint())
        arrays["wall_s_before"] = np.array(self.wall_before + time.perf_counter() - self.t0)
        arrays["particles_start"] = np.array(self.n_particles_start)  # the count at t = 0, for the record

        def write(tmp):
            with open(tmp, "wb") as f:
                np.savez(f, **arrays)
        _atomic_write(self.paths["checkpoint"], write)

    def load_checkpoint(self):
        """(Simulation, next sample) from the checkpoint; (None, 0) for another run's checkpoint.

        Raises CheckpointError when the file cannot be read whole (truncated, corrupt, not a
        checkpoint): every part is read and checked before any of it is used, so the recorder and
        the snapshots are untouched then and the run can start afresh.
        """
        import zipfile

        from ..simulation import Simulation

        path = self.paths["checkpoint"]
        try:
            with open(path, "rb") as f, np.load(f, allow_pickle=False) as z:
                files = set(z.files)
                missing = {"fingerprint", "next_sample", "wall_s_before"} - files
                if missing:
                    raise CheckpointError(f"not a checkpoint of sphstudy run: no {', '.join(sorted(missing))}")
                if str(z["fingerprint"]) != self.fingerprint():
                    return None, 0
                # Every member is read here: a torn or altered file fails its CRC now.
                contents = {k: z[k] for k in files}
        except CheckpointError:
            raise
        except (OSError, ValueError, EOFError, KeyError, TypeError, AttributeError, zipfile.BadZipFile) as exc:
            raise CheckpointError(f"{type(exc).__name__}: {exc}") from None
        state = {k[4:]: v for k, v in contents.items() if k.startswith("sim_")}
        rec = {k: v for k, v in contents.items() if k.startswith("rec_")}
        next_sample = int(contents["next_sample"])
        if not 0 < next_sample <= self.n_samples:
            raise CheckpointError(f"next sample {next_sample} outside 1..{self.n_samples}")
        needed = {f"rec_{k}" for k in self.recorder.data} | {"sim_pos", "sim_time"}
        if needed - contents.keys():
            raise CheckpointError(f"missing {', '.join(sorted(needed - contents.keys()))}")
        if len(rec["rec_time"]) != next_sample:
            raise CheckpointError(f"{len(rec['rec_time'])} samples recorded against next sample {next_sample}")
        snapshots = []
        if "snap_time" in contents:
            bounds = np.concatenate([[0], np.cumsum(contents["snap_count"])])
            fields = {k: contents[f"snap_{k}"] for k in SNAPSHOT_FIELDS}
            if any(len(v) != bounds[-1] for v in fields.values()):
                raise CheckpointError("snapshot fields of unequal length")
            snapshots = [{"time": float(t), **{k: v[a:b] for k, v in fields.items()}}
                         for t, a, b in zip(contents["snap_time"], bounds[:-1], bounds[1:])]
        try:
            sim = Simulation(self.built.scene, threads=self.preset.threads, state=state)
        except Exception as exc:  # noqa: BLE001 -- any failure to rebuild the state: start afresh
            raise CheckpointError(f"state cannot be restored ({type(exc).__name__}: {exc})") from None
        self.recorder.load(rec)
        self.snapshots = snapshots
        self.wall_before = float(contents["wall_s_before"])
        self.n_particles_start = int(contents["particles_start"]) if "particles_start" in contents else None
        return sim, next_sample

    # --- the run --------------------------------------------------------------------------
    def _set_checkpoint_aside(self, label: str, reason: str) -> None:
        aside = self.paths["checkpoint"].with_name(f"{self.case}.{label}-checkpoint.npz")
        os.replace(self.paths["checkpoint"], aside)
        print(f"sphstudy run: {self.paths['checkpoint']} {reason}; moved to {aside.name}, starting from t = 0",
              file=sys.stderr)

    def run(self, resume: bool = False) -> dict:
        from ..simulation import NumericalBlowUp, Simulation

        check_output_dir(self.out)
        warning = width_warning(self.duct_widths, self.built.dx)
        if warning:
            print(f"sphstudy run: warning: {warning}", file=sys.stderr)
        self.t0 = time.perf_counter()
        self.wall_before = 0.0
        sim, k0 = None, 0
        if resume and self.paths["checkpoint"].exists():
            try:
                sim, k0 = self.load_checkpoint()
            except CheckpointError as exc:
                # Set aside for inspection, not deleted; completed outputs are left as they are
                # (each is replaced only when this run writes its own, atomically, at the end).
                self._set_checkpoint_aside("corrupt", f"cannot be read ({exc})")
            else:
                if sim is None:
                    # Another run's checkpoint (other case, preset, resolution, duration or code):
                    # set aside, not deleted, and this run starts from t = 0.
                    self._set_checkpoint_aside("stale", "was written with other parameters")
                else:
                    print(f"sphstudy run: resuming {self.case} from {self.paths['checkpoint']} at sample {k0} "
                          f"(t = {sim.time * 1e3:.4g} ms, step {sim.steps})", file=sys.stderr)
        if sim is None:
            sim, k0 = Simulation(self.built.scene, threads=self.preset.threads), 0
        if getattr(self, "n_particles_start", None) is None or k0 == 0:
            self.n_particles_start = sim.n_particles  # at t = 0 (a checkpoint carries it over)
        rate = self.preset.sample_rate
        last_checkpoint = time.perf_counter()
        bar = None
        if self.progress:
            from tqdm import tqdm

            bar = tqdm(total=self.n_samples, initial=k0, unit="sample", file=sys.stderr, mininterval=1.0,
                       desc=f"{self.case} {self.preset.name}", dynamic_ncols=True)
        steps_mark, wall_mark = sim.steps, time.perf_counter()
        try:
            for k in range(k0, self.n_samples):
                if k > 0:
                    t_prev = (k - 1) / rate
                    substeps = self.ramp_substeps if t_prev < self.ramp_time else self.substeps
                    for j in range(1, substeps + 1):
                        self.set_inflow(sim, sim.time)
                        sim.advance_to(t_prev + j / (rate * substeps))
                self.recorder.sample(sim, frame=(k % self.frame_every == 0))
                if self.snapshot_every and k % self.snapshot_every == 0:
                    self.snapshots.append(self._snapshot(sim))
                if time.perf_counter() - last_checkpoint > self.preset.checkpoint_interval and k + 1 < self.n_samples:
                    self.save_checkpoint(sim, k + 1)
                    last_checkpoint = time.perf_counter()
                if bar is not None:
                    now = time.perf_counter()
                    sps = (sim.steps - steps_mark) / max(now - wall_mark, 1e-9)
                    bar.set_postfix_str(f"t={sim.time * 1e3:.4g} ms, {sps:.0f} steps/s, n={sim.n_particles}",
                                        refresh=False)
                    bar.update(1)
        except NumericalBlowUp as exc:
            if bar is not None:
                bar.close()
            self._write_dataset(self.paths["partial"], status=f"numerical blow-up: {exc}")
            raise
        if bar is not None:
            bar.close()
        wall = self.wall_before + time.perf_counter() - self.t0
        self.save_checkpoint(sim, self.n_samples)
        record = self._record(sim, wall)
        self._write_dataset(self.paths["nc"], status="complete", extra={"wall_time_s": wall, "steps": sim.steps,
                                                                        "n_particles": sim.n_particles})
        if self.snapshots:
            self._write_snapshots()
        self._write_png(sim)
        _atomic_write(self.paths["json"], lambda tmp: tmp.write_text(json.dumps(record, indent=1) + "\n"))
        return record

    def _record(self, sim, wall: float) -> dict:
        balance = self.recorder.mass_balance()
        times = np.array(self.recorder.data["time"])
        inflow = np.array(self.recorder.data["mass_in"])
        span = times[-1] - times[0]
        rates = ((inflow[-1] - inflow[0]) / span).tolist() if span > 0 else None
        return {"case": self.case, "preset": self.preset.name, "dx_m": self.built.dx, "t_end_s": sim.time,
                "wall_s": wall, "steps": sim.steps, "threads": sim.threads,
                # Of this process (after a --resume: the resumed part's), in MiB.
                "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                "particles_start": self.n_particles_start, "particles_end": sim.n_particles,
                "particle_steps_per_s": sim.steps * 0.5 * (self.n_particles_start + sim.n_particles) / max(wall, 1e-9),
                "samples": len(times), "frames": len(self.recorder.data["frame_time"]),
                "mass_balance": balance, "inflow_rate_kg_per_m_s": rates,
                "phases": [p.name for p in self.built.scene.phases],
                "duct_widths": [w.as_dict() for w in self.duct_widths], "fingerprint": self.fingerprint()}

    def _write_dataset(self, path: Path, status: str, extra: dict | None = None) -> None:
        if len(self.recorder.data["time"]) < 1:
            return
        attrs = self.attrs()
        attrs["status"] = status
        attrs.update(extra or {})
        ds = self.recorder.dataset(attrs, [p.name for p in self.built.scene.phases])
        _atomic_write(path, lambda tmp: ds.to_netcdf(tmp, format="NETCDF4", encoding=checksummed(ds)))

    def _snapshot(self, sim) -> dict:
        return {"time": sim.time, "pos": np.array(sim.positions), "vel": np.array(sim.velocities),
                "p": np.array(sim.pressure), "rho": np.array(sim.density), "phase": np.array(sim.phase),
                "kind": np.array(sim.kind)}

    def _write_snapshots(self) -> None:
        import xarray as xr

        counts = np.array([len(s["pos"]) for s in self.snapshots])
        cat = {k: np.concatenate([s[k] for s in self.snapshots]) for k in SNAPSHOT_FIELDS}
        ds = xr.Dataset(
            {"x": ("record", cat["pos"][:, 0], {"units": "m", "long_name": "particle x"}),
             "y": ("record", cat["pos"][:, 1], {"units": "m", "long_name": "particle y"}),
             "u": ("record", cat["vel"][:, 0], {"units": "m/s", "long_name": "particle axial velocity"}),
             "v": ("record", cat["vel"][:, 1], {"units": "m/s", "long_name": "particle radial velocity"}),
             "p": ("record", cat["p"], {"units": "Pa", "long_name": "particle pressure"}),
             "rho": ("record", cat["rho"], {"units": "kg/m^3", "long_name": "particle density"}),
             "phase": ("record", cat["phase"].astype(np.int8), {"units": "1", "long_name": "phase index"}),
             "kind": ("record", cat["kind"].astype(np.int8), {"units": "1", "long_name": "kind (0 fluid, 1 wall, "
                                                                          "2 slip wall, 3 inflow, 4 outflow)"}),
             "count": ("snapshot", counts, {"units": "1", "long_name": "particles in the snapshot (records "
                                                                       "are consecutive)"})},
            coords={"snapshot_time": ("snapshot", np.array([s["time"] for s in self.snapshots]),
                                      {"units": "s", "long_name": "simulated time"})},
            attrs=self.attrs())
        _atomic_write(self.paths["particles"],
                      lambda tmp: ds.to_netcdf(tmp, format="NETCDF4", encoding=checksummed(ds)))

    def _write_png(self, sim) -> None:
        c = self.built.case
        write_snapshot_png(self.paths["png"], sim.positions, sim.velocities, sim.phase, sim.kind,
                           f"{c.name} ({self.preset.name}): t = {sim.time * 1e3:.3g} ms, dx = {sim.scene.dx * 1e3:.3g} mm",
                           sim.scene.dx, self.built.liquid_phase, xlim=(-4.0, 20.0), ylim=(-7.0, 7.0),
                           speed_max=1.3 * c.U_gas)
