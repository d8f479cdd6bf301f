"""Run presets: resolution, physical time and sampling of an atomizer run.

smoke   a pipeline check: runs in well under 2 minutes on 2 cores (CI).
demo    the campaign's default: the 13 cases of Table 2, 6-30 minutes on 2 cores (README, Quickstart).
study   10 particles across D_l and 20 ms (50 Hz resolved): about an hour per case on 2 cores.
quick   20 particles across D_l and 40 ms (a few hundred Hz resolved): hours on a workstation.
paper   40 particles across D_l and 100 ms: a cluster job (see the README for its cost).

Every field can be overridden from the command line (``sphstudy run --dx ... --t-end ...``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Preset:
    name: str
    dx: float  # particle spacing [m]
    t_end: float  # simulated time [s]
    sample_rate: float  # probes and LDA line [Hz]
    frame_rate: float  # liquid-presence images [Hz] (the camera ran at 1200 Hz)
    snapshot_rate: float = 0.0  # full particle snapshots [Hz]; 0: none
    checkpoint_interval: float = 600.0  # wall-clock seconds between checkpoints
    threads: int = 2
    inflow_turbulence: float = 0.0  # synthetic gas-inflow fluctuation intensity u'/U [-]

    def validate(self) -> None:
        def check(name, lo, hi=math.inf, lo_open=True, whole=False):
            v = getattr(self, name)
            number = isinstance(v, int if whole else (int, float)) and not isinstance(v, bool)
            ok = number and math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi
            if not ok:
                left = "(" if lo_open else "["
                kind = "whole numbers in " if whole else ""
                raise ValueError(f"preset {self.name}: {name} = {v!r} is out of range: allowed "
                                 f"{kind}{left}{lo:g}, {hi:g}]")
        check("dx", 0.0, 1e-3)
        check("t_end", 0.0, 10.0)
        check("sample_rate", 0.0, 1e8)
        check("frame_rate", 0.0, 1e8)
        check("snapshot_rate", 0.0, 1e8, lo_open=False)
        check("checkpoint_interval", 0.0, 1e6)
        check("threads", 1, 4096, lo_open=False, whole=True)
        check("inflow_turbulence", 0.0, 0.5, lo_open=False)
        if self.frame_rate > self.sample_rate:
            raise ValueError(f"preset {self.name}: frame_rate = {self.frame_rate:g} Hz must not exceed "
                             f"sample_rate = {self.sample_rate:g} Hz (frames are taken on the sample clock)")
        if self.t_end * self.sample_rate < 2:
            raise ValueError(f"preset {self.name}: t_end x sample_rate = {self.t_end * self.sample_rate:g} "
                             "gives fewer than 2 samples")

    def replace(self, **changes) -> "Preset":
        p = dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})
        p.validate()
        return p


PRESETS = {p.name: p for p in (
    Preset("smoke", dx=0.4e-3, t_end=0.2e-3, sample_rate=100e3, frame_rate=20e3, checkpoint_interval=60.0),
    Preset("demo", dx=0.3e-3, t_end=1e-3, sample_rate=50e3, frame_rate=5e3, checkpoint_interval=120.0),
    # The finest spacing at which one liquid case's 20 ms fit in 90 minutes on 2 cores with the
    # default scheme: PL6 at 0.2 mm ran the whole 20 ms (200,133 steps of 32,400 particles) in
    # 64.6 min at 1.67 M particle-steps/s with its sampling (2026-12-22). At 0.15 mm it is
    # 1.65e10 particle-steps, about 2.7 h at that rate (the 0.15 mm preset of before was sized
    # from 0.4 ms of the scheme without the Riemann dissipation on a faster day: 4.5 M/s). Images
    # at 10 kHz give POD 200 frames in 20 ms (the camera's 1200 Hz would give 24).
    # 0.2025 mm, not 0.2: every region sits on one lattice, so a duct holds a whole number of
    # rows and its walls act half a spacing beyond them. At 0.2 mm the gas slots' walls (1.1
    # and 2.7 mm from the axis) fall on lattice rows and the 1.6 mm slot holds 7 rows, 1.4 mm:
    # the inflow keeps the flow rate, so the gas left 14 % faster. At 0.2025 mm every duct of
    # both nozzles is within 1.3 % of its width (results/open_flow/exit_peak/slot_widths.py).
    Preset("study", dx=0.2025e-3, t_end=20e-3, sample_rate=20e3, frame_rate=10e3, checkpoint_interval=600.0),
    Preset("quick", dx=0.1e-3, t_end=40e-3, sample_rate=20e3, frame_rate=1200.0, checkpoint_interval=900.0,
           threads=8, inflow_turbulence=0.05),
    Preset("paper", dx=0.05e-3, t_end=100e-3, sample_rate=20e3, frame_rate=1200.0, checkpoint_interval=1800.0,
           threads=32, inflow_turbulence=0.05),
)}


def preset(name: str) -> Preset:
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}: allowed {', '.join(PRESETS)}")
    return PRESETS[name]
