"""The paper's Fig. 7 analogue: one cycle of liquid-presence frames for each study case given.

    python -P results/study/fig7_time_series.py PL6 AL2M5 [--start-ms 15] [--frames 8] [--f-hz F]

For each case, reads the probe file ``results/study/CASE/CASE.nc`` (not committed: it is
written by the study run) and the peak frequency f_p of its analysis
(``results/study/CASE/summary.json``), and draws the frames nearest ``--frames`` times evenly
spaced over one period 1/f_p from ``--start-ms`` on, first and last one period apart, so that a
reader sees the jet go through one cycle of its mode, as the paper's Fig. 7 shows the
experiment's and its simulation's.  Writes ``results/study/CASE/plots/fig7_cycle.png``, with
the liquid-core length of each frame marked.  Where the peak is not resolved there is no
period to show, and the case is skipped with a message, unless ``--f-hz`` gives the frequency
(for example one read by ``image_probes.py``), which then replaces f_p for every case given.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from sphstudy.analysis.plots import plot_frame_strip

STUDY = Path(__file__).resolve().parent


def cycle_times_s(start_s: float, f_peak_hz: float, n_frames: int) -> np.ndarray:
    """``n_frames`` times over one period from ``start_s``, the last one period after the first."""
    return start_s + np.arange(n_frames) / (n_frames - 1) / f_peak_hz


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+")
    parser.add_argument("--start-ms", type=float, default=15.0, help="time of the first frame, ms (default 15)")
    parser.add_argument("--frames", type=int, default=8, help="frames over the period, >= 2 (default 8)")
    parser.add_argument("--f-hz", type=float, default=None, help="the cycle's frequency, Hz (default: each case's f_p)")
    args = parser.parse_args(argv)
    if args.frames < 2:
        parser.error(f"--frames must be at least 2 (the first and the last one period apart), got {args.frames}")
    for case in args.cases:
        summary = json.loads((STUDY / case / "summary.json").read_text())
        f_hz = args.f_hz
        if f_hz is None:
            if not summary.get("peak_resolved") or not summary.get("f_peak_hz"):
                print(f"{case}: no resolved peak frequency ({summary.get('undetermined_reason')}), no cycle to draw; give --f-hz")
                continue
            f_hz = summary["f_peak_hz"]
        if not f_hz > 0:
            parser.error(f"--f-hz must be a frequency > 0 Hz, got {f_hz}")
        times = cycle_times_s(args.start_ms * 1e-3, f_hz, args.frames)
        with xr.open_dataset(STUDY / case / f"{case}.nc") as record:
            path = plot_frame_strip(record.load(), STUDY / case / "plots" / "fig7_cycle.png", times_s=times)
        print(f"{case}: f = {f_hz:.0f} Hz, frames at {', '.join(f'{t * 1e3:.2f}' for t in times)} ms -> {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
