"""Probes read from the camera images, at offsets from the axis the run's probes do not sit at.

    python -P results/study/image_probes.py PL6 AL2M5 > results/study/image_probes.txt

The runs' probes sit at y = +-D_l / 2, the undisturbed jet's edge.  At the study preset the jets
contract to well under D_l a few millimetres from the exit, and AL2M5's probes at 4 mm see no
liquid at all (`sphstudy analyze` then says so).  This reads the liquid presence of the image
pixels (143 um, 10 kHz) at x = 2, 4, 6 mm and y = +-0.3, +-0.5, +-1 mm after the start-up, and
gives, for each top/bottom pair, the RMS of each side, the peak of their cross-spectrum (one
Hann-windowed FFT over the record, as the analysis does with --segments 1) and its phase (pi:
sinusoidal, 0: varicose); and, per x, the band where the time-mean presence exceeds half its
maximum (the jet's mean width).  The exploration that led to the analysis option
`sphstudy analyze --probes image-edge` (:mod:`sphstudy.analysis.edge_probes`), which places the
pixel probes at the measured mean edge instead of offsets chosen by hand; pixels are not the
kernel-interpolated probes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import signal

from sphstudy.analysis.support import default_start_up_s

STUDY = Path(__file__).resolve().parent
STATIONS_MM = (2.0, 4.0, 6.0)
OFFSETS_MM = (0.3, 0.5, 1.0)


def seconds(values: np.ndarray) -> np.ndarray:
    return values.astype("timedelta64[ns]").astype(float) * 1e-9 if values.dtype.kind == "m" else values.astype(float)


def main(cases: list[str]) -> int:
    for case in cases:
        with xr.open_dataset(STUDY / case / f"{case}.nc") as record:
            frame_time = seconds(record["frame_time"].values)
            keep = frame_time >= frame_time[0] + default_start_up_s(record.attrs)
            image = record["image"].values[keep].astype(float)
            x_m, y_m = record["pixel_x"].values, record["pixel_y"].values
        rate_hz = 1.0 / np.median(np.diff(frame_time))
        print(f"{case}: {keep.sum()} frames at {rate_hz:.0f} Hz after the start-up, bins of {rate_hz / keep.sum():.1f} Hz")
        mean = image.mean(axis=0)
        for x_mm in STATIONS_MM:
            col = int(np.argmin(abs(x_m - x_mm * 1e-3)))
            profile = mean[:, col]
            band = np.flatnonzero(profile > 0.5 * profile.max())
            print(f"  x = {x_mm:g} mm: mean presence peaks at {profile.max():.2f}, above half of it for "
                  f"y = {y_m[band.min()] * 1e3:.2f} to {y_m[band.max()] * 1e3:.2f} mm")
            for y_mm in OFFSETS_MM:
                top = image[:, int(np.argmin(abs(y_m - y_mm * 1e-3))), col]
                bottom = image[:, int(np.argmin(abs(y_m + y_mm * 1e-3))), col]
                f, cross = signal.csd(top - top.mean(), bottom - bottom.mean(), fs=rate_hz, nperseg=top.size, window="hann")
                k = 1 + int(np.argmax(abs(cross[1:])))
                print(f"    y = +-{y_mm:g} mm: presence RMS {top.std():.3f} / {bottom.std():.3f}, cross-spectrum peak "
                      f"{f[k]:.0f} Hz, phase {np.angle(cross[k]):+.2f} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["PL6", "AL2M5"]))
