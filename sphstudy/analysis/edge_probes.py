"""Probes at the jet's measured mean edge, read from the camera images' pixels.

Why.  A run's probes sit where the paper put them, at ``y = +-D_l / 2``: the edge of the jet as
it leaves the nozzle.  A jet that contracts downstream (the angle nozzle squeezes L2 to a thread
under half a millimetre wide by x = 4 mm) leaves them in gas, and their record says nothing
(:func:`sphstudy.analysis.support.silent_probes_because`).  Where the jet actually is can be
measured from the images, and the images' pixels are liquid-presence probes themselves.

Method.  At each station ``x`` (by default the ``probe_x`` of the record's top/bottom pairs) take
the image column nearest it and its time-mean liquid fraction ``m(y)`` over the frames given.
The jet's mean edge on each side is the outermost ``y`` at which ``m`` crosses half its largest
value, linearly interpolated between pixel centres (the half-width at half maximum of the mean
jet).  For a jet of half-width ``w`` whose centre or width oscillates with an amplitude below
``w``, the liquid is at ``y = w`` exactly half the time, so the crossing is ``w`` whatever the
motion.  The probes sit at ``y = +-offset``, the mean of the two sides' ``|y|``: mirror images
(:mod:`sphstudy.analysis.pairing`), since a pair off by a pixel row would see the two sides of
the motion unequally and bias the symmetric and antisymmetric shares; each probe's signal is
interpolated linearly between the two pixel rows around it (pixel rows need not be symmetric
about the axis; a run's are not).  A probe at the mean edge sees the most of either motion,
a flapping jet wetting one side while it dries the other, a pulsating one both together.

The edge probes' signal is the pixel's liquid fraction at the camera's frame rate, so the
frequency resolution is the same as the probes' over the same time (``1 / length``) and the
highest frequency is half the frame rate.  Pixels are area-sampled, not kernel-interpolated:
the signal is that of a probe one pixel across.  Only images of liquid fraction (values in
``[0, 1]``) can be read this way; a camera's intensities cannot be turned into presence here.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .core_length import camera_image, liquid_fraction_frames, pixel_centres
from .pairing import top_bottom_pairs
from .schema import sampling_interval_s
from .spectra import segment_for_share

#: The mean edge is where the time-mean liquid fraction falls to this share of its maximum.
EDGE_LEVEL = 0.5
#: A station whose time-mean liquid fraction stays below this everywhere has no jet to probe.
MIN_MEAN_PRESENCE = 0.01

PROBE_SOURCE = "image-edge"


def mean_edges(mean_presence: np.ndarray, y_m: np.ndarray, level: float = EDGE_LEVEL) -> tuple[float, float]:
    """``(bottom, top)``: the outermost ``y`` (m) on each side where ``mean_presence(y)`` crosses
    ``level`` times its maximum, interpolated between the samples; ``y_m`` increasing."""
    m = np.asarray(mean_presence, dtype=float)
    y = np.asarray(y_m, dtype=float)
    threshold = level * m.max()
    above = np.flatnonzero(m >= threshold)
    low, high = above.min(), above.max()

    def crossing(inside: int, outside: int) -> float:
        if outside < 0 or outside >= m.size:  # the jet fills the image to its border
            return float(y[inside])
        share = (m[inside] - threshold) / (m[inside] - m[outside])
        return float(y[inside] + share * (y[outside] - y[inside]))

    return crossing(low, low - 1), crossing(high, high + 1)


def image_edge_probes(
    dataset: xr.Dataset,
    stations_x_m: list[float] | None = None,
    *,
    level: float = EDGE_LEVEL,
) -> xr.Dataset:
    """A probe Dataset whose top/bottom pairs sit at the jet's mean edge, from ``dataset``'s images.

    ``dataset`` holds ``image(frame, row, col)`` of liquid fraction (0-1) with ``frame_time``
    (validated, as :func:`sphstudy.analysis.schema.load_probes` returns it); pass the record
    after the start-up, since the mean edge is that of what is analysed.  ``stations_x_m``
    (metres downstream) default to the ``probe_x`` of the dataset's top/bottom pairs.

    Returns ``liquid(time, probe)`` with ``time`` the frame times (s), ``probe_x`` (m, the pixel
    column nearest the station) and ``probe_y`` (m; pairs at ``+-offset``, see the module's note), and per probe ``edge_bottom_y``,
    ``edge_top_y`` (m, the measured edges of its station) and ``station_peak_presence`` (the
    time-mean fraction's maximum there); attribute ``probe_source = "image-edge"``.  Stations
    where the mean fraction stays below ``MIN_MEAN_PRESENCE`` are left out.

    Raises ValueError without images, with images that are not liquid fractions, with a bad
    ``level`` or station, or when no station holds liquid.
    """
    if not (math.isfinite(level) and 0 < level < 1):
        raise ValueError(f"level must be a share of the maximum in (0, 1), got {level!r}")
    image = camera_image(dataset)
    if "frame_time" not in image.coords:
        raise ValueError("image edge probes need the images' frame_time(frame), seconds")
    values = liquid_fraction_frames(image, "image edge probes")
    x_m, y_m, _ = pixel_centres(image)
    order = np.argsort(y_m)
    values, y_m = values[:, order, :], y_m[order]
    if stations_x_m is None:
        x_probe = dataset["probe_x"].values if "probe_x" in dataset.coords else np.array([])
        stations_x_m = sorted({float(x_probe[top]) for top, _ in top_bottom_pairs(dataset)}) if x_probe.size else []
        if not stations_x_m:
            raise ValueError("no station: the dataset has no top/bottom probe pair; give stations_x_m")
    half_pixel = 0.5 * float(np.median(np.diff(x_m))) if x_m.size > 1 else float(image.attrs["pixel_size_x_m"]) / 2
    columns, rows, meta = [], [], []
    for station in stations_x_m:
        station = float(station)
        if not (math.isfinite(station) and x_m.min() - half_pixel <= station <= x_m.max() + half_pixel):
            raise ValueError(
                f"station x = {station!r} m lies outside the images (pixel centres {x_m.min():g} to {x_m.max():g} m)"
            )
        col = int(np.argmin(np.abs(x_m - station)))
        mean = values[:, :, col].mean(axis=0)
        if mean.max() < MIN_MEAN_PRESENCE:
            continue
        bottom, top = mean_edges(mean, y_m, level)
        offset = 0.5 * (abs(bottom) + abs(top))
        if not y_m[0] <= -offset < offset <= y_m[-1]:
            continue  # a jet wider than the images, or of no width: no pair can straddle it
        for y in (offset, -offset):
            columns.append(_between_rows(values[:, :, col], y_m, y))
            rows.append((float(x_m[col]), float(y)))
            meta.append((bottom, top, float(mean.max())))
    if not columns:
        raise ValueError(
            f"no station holds liquid in the images: the time-mean liquid fraction stays below "
            f"{MIN_MEAN_PRESENCE:g} (or the jet is wider than the images) at x = "
            f"{', '.join(f'{float(s) * 1e3:.3g}' for s in stations_x_m)} mm"
        )
    x, y = np.array(rows).T
    bottoms, tops, peaks = np.array(meta).T
    return xr.Dataset(
        {
            "liquid": (("time", "probe"), np.clip(np.array(columns).T, 0.0, 1.0),
                       {"units": "1", "long_name": "liquid fraction of the image pixels, interpolated to the probe"}),
        },
        coords={
            "time": ("time", np.asarray(image["frame_time"].values, dtype=float), {"units": "s"}),
            "probe_x": ("probe", x, {"units": "m", "long_name": "pixel column centre, downstream of the exit"}),
            "probe_y": ("probe", y, {"units": "m", "long_name": "the station's mean edge, mirrored"}),
            "edge_bottom_y": ("probe", bottoms, {"units": "m", "long_name": "measured mean edge, bottom side"}),
            "edge_top_y": ("probe", tops, {"units": "m", "long_name": "measured mean edge, top side"}),
            "station_peak_presence": ("probe", peaks, {"units": "1", "long_name": "largest time-mean liquid fraction"}),
        },
        attrs={"probe_source": PROBE_SOURCE, "edge_level": float(level)},
    )


def _between_rows(column: np.ndarray, y_m: np.ndarray, y: float) -> np.ndarray:
    """``column(frame, row)`` interpolated linearly in ``y`` (``y_m`` increasing) to ``y``."""
    upper = int(np.clip(np.searchsorted(y_m, y), 1, y_m.size - 1))
    share = (y - y_m[upper - 1]) / (y_m[upper] - y_m[upper - 1])
    return (1 - share) * column[:, upper - 1] + share * column[:, upper]


def segment_in_frames(probe_set: xr.Dataset, record: xr.Dataset, nperseg: int | None,
                      segments_per_record: int | None) -> int | None:
    """The Welch segment, in frames, for the edge probes ``probe_set``: the share of the record
    ``segments_per_record`` gives, or the time ``nperseg`` samples of ``record`` span; else None."""
    if segments_per_record is not None:
        return segment_for_share(probe_set.sizes["time"], segments_per_record)
    if nperseg is None:
        return None
    ratio = sampling_interval_s(record["time"].values) / sampling_interval_s(probe_set["time"].values)
    return min(max(round(nperseg * ratio), 2), probe_set.sizes["time"])
