"""Length of the intact liquid core in camera images (the paper's Fig. 7).

In each frame the liquid region is the set of pixels with ``image >= threshold``.  The *core*
is the part of it that is 4-connected (pixels sharing an edge; corners do not count) to the
liquid leaving the nozzle: the first column (``col = 0``) at the rows inside the liquid
nozzle, ``|y| <= liquid_diameter_m / 2``.  Its length is the ``x`` of the far edge of its
farthest pixel (pixel centre + half a pixel), in metres from the nozzle exit.  A frame
without liquid at the exit has length 0.

Liquid that has broken off (a ligament or a drop downstream) is not part of the core even if
it lies on the axis: what matters is connection, not position.  Touching corners do not join
the core because a single diagonal contact between two pixels is one pixel size wide at
most, the image's own quantisation, and cannot be told from a break.  The length is
quantised to one pixel (143 um for ``sphstudy run``): the image is sampled at pixel centres,
so where the liquid fraction crosses the threshold lies between the centre of the last core
pixel and the centre of the next, within half a pixel of the reported far edge.

The first frames show the liquid plug leaving its duct, not the jet: call this on the image
record after the start-up (:func:`sphstudy.analysis.support.discard_start_up`), as
:func:`sphstudy.analysis.summary.analyze` does.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy import ndimage

from .schema import LIQUID_RANGE_TOL
from .symmetry import LIQUID_DIAMETER_M

#: Liquid volume fraction from which a pixel counts as liquid.
DEFAULT_THRESHOLD = 0.5
#: Percentiles of the per-frame length reported besides the median and the mean.
PERCENTILES = (10, 90)

# In-plane edge neighbours only: no link between frames, none across corners.
_FOUR_CONNECTED = np.zeros((3, 3, 3), dtype=bool)
_FOUR_CONNECTED[1] = ndimage.generate_binary_structure(2, 1)


def liquid_core_length(
    dataset: xr.Dataset | xr.DataArray,
    threshold: float = DEFAULT_THRESHOLD,
    *,
    liquid_diameter_m: float = LIQUID_DIAMETER_M,
) -> xr.Dataset:
    """Per-frame length of the liquid core attached to the nozzle, and its statistics.

    Parameters
    ----------
    dataset : xarray.Dataset or xarray.DataArray
        ``image(frame, row, col)``, the liquid volume fraction at the pixel centres, with
        attributes ``pixel_size_x_m`` / ``pixel_size_y_m`` (m).  Pixel centres are the
        coordinates ``pixel_x(col)`` / ``pixel_y(row)`` (m) when present, otherwise
        ``x = (col + 0.5) * pixel_size_x_m`` and ``y`` centred on the middle row.  Pass the
        record after the start-up.
    threshold : float
        Liquid fraction from which a pixel is liquid (``>=``), in (0, 1].
    liquid_diameter_m : float
        Liquid nozzle diameter D_l (m): the exit is the first column at ``|y| <= D_l / 2``,
        and the lengths are also given in D_l.

    Returns
    -------
    xarray.Dataset
        ``core_length(frame)`` (m) and ``core_length_D_l(frame)`` (in D_l), with
        ``frame_time`` when the input has it; attributes ``median_m``, ``mean_m``,
        ``p10_m``, ``p90_m`` and the same in D_l (``median_D_l``, ...), NaN when there is
        no frame; ``threshold``, ``liquid_diameter_m``, ``n_frames``.

    Raises
    ------
    ValueError
        Bad ``threshold`` or ``liquid_diameter_m``, a missing image or pixel size, or no
        pixel row inside the liquid nozzle.
    """
    if not (math.isfinite(threshold) and 0 < threshold <= 1):
        raise ValueError(f"threshold must be a liquid fraction in (0, 1], got {threshold!r}")
    if not (math.isfinite(liquid_diameter_m) and liquid_diameter_m > 0):
        raise ValueError(f"liquid_diameter_m must be a positive length in metres, got {liquid_diameter_m!r}")
    image = camera_image(dataset)
    x_m, y_m, pixel_x_m = pixel_centres(image)

    exit_rows = np.abs(y_m) <= liquid_diameter_m / 2
    if not exit_rows.any():
        raise ValueError(
            f"no pixel row lies within the liquid nozzle |y| <= {liquid_diameter_m / 2:g} m "
            f"(row centres span {y_m.min():g} to {y_m.max():g} m)"
        )
    liquid = image.transpose("frame", "row", "col").values >= threshold
    labels, _ = ndimage.label(liquid, structure=_FOUR_CONNECTED)
    # Labels never span frames, so the set of all labels at the exit selects each frame's core.
    at_exit = np.unique(labels[:, exit_rows, 0])
    core = np.isin(labels, at_exit[at_exit > 0])
    reached = core.any(axis=1)  # (frame, col)
    far_edge_m = np.where(reached, x_m[None, :] + pixel_x_m / 2, -np.inf).max(axis=1, initial=-np.inf)
    length_m = np.where(np.isfinite(far_edge_m), far_edge_m, 0.0)

    coords = {"frame_time": image["frame_time"]} if "frame_time" in image.coords else {}
    out = xr.Dataset(
        {
            "core_length": ("frame", length_m, {"units": "m", "long_name": "liquid core length"}),
            "core_length_D_l": ("frame", length_m / liquid_diameter_m,
                                {"units": "D_l", "long_name": "liquid core length in liquid diameters"}),
        },
        coords=coords,
    )
    statistics = core_length_statistics(length_m)
    out.attrs.update({f"{name}_m": value for name, value in statistics.items()})
    out.attrs.update({f"{name}_D_l": value / liquid_diameter_m for name, value in statistics.items()})
    out.attrs.update(threshold=float(threshold), liquid_diameter_m=float(liquid_diameter_m), n_frames=length_m.size)
    return out


def core_length_statistics(length_m: np.ndarray) -> dict[str, float]:
    """``median``, ``mean``, ``p10``, ``p90`` of the per-frame lengths; NaN for no frame."""
    length_m = np.asarray(length_m, dtype=float)
    names = ["median", "mean", *(f"p{q}" for q in PERCENTILES)]
    if length_m.size == 0:  # numpy would warn and return NaN; say it without the warning
        return dict.fromkeys(names, math.nan)
    values = [np.median(length_m), np.mean(length_m), *np.percentile(length_m, PERCENTILES)]
    return {name: float(value) for name, value in zip(names, values)}


def pixel_centres(image: xr.DataArray) -> tuple[np.ndarray, np.ndarray, float]:
    """``x(col)``, ``y(row)`` of the pixel centres (m) and the pixel width along x (m)."""
    pixel_x_m = float(image.attrs["pixel_size_x_m"])
    pixel_y_m = float(image.attrs["pixel_size_y_m"])
    n_rows, n_cols = image.sizes["row"], image.sizes["col"]
    # Files from the schema's own tests carry only the pixel sizes: x from the exit, y from the middle.
    if "pixel_x" in image.coords:
        x_m = np.asarray(image["pixel_x"].values, dtype=float)
    else:
        x_m = (np.arange(n_cols) + 0.5) * pixel_x_m
    if "pixel_y" in image.coords:
        y_m = np.asarray(image["pixel_y"].values, dtype=float)
    else:
        y_m = (np.arange(n_rows) + 0.5 - n_rows / 2) * pixel_y_m
    return x_m, y_m, pixel_x_m


def camera_image(dataset: xr.Dataset | xr.DataArray) -> xr.DataArray:
    """The ``image`` DataArray of a Dataset (or the DataArray itself), its pixel sizes checked."""
    if isinstance(dataset, xr.Dataset):
        if "image" not in dataset:
            raise ValueError("no 'image(frame, row, col)' in the dataset")
        image = dataset["image"]
        # Coordinates written as data variables by other tools: attach them to the image.
        extra = {name: dataset[name] for name in ("pixel_x", "pixel_y") if name in dataset.data_vars}
        image = image.assign_coords(extra)
    else:
        image = dataset
    if set(image.dims) != {"frame", "row", "col"}:
        raise ValueError(f"image has dimensions {tuple(image.dims)}, expected ('frame', 'row', 'col')")
    for attr in ("pixel_size_x_m", "pixel_size_y_m"):
        try:
            size = float(image.attrs[attr])
        except (KeyError, TypeError, ValueError):
            raise ValueError(f"image.{attr} missing or not a number: give the pixel size in metres") from None
        if not (math.isfinite(size) and size > 0):
            raise ValueError(f"image.{attr} must be a positive length in metres, got {size!r}")
    return image


def liquid_fraction_frames(image: xr.DataArray, needed_by: str) -> np.ndarray:
    """``image`` as a float array ``(frame, row, col)``, checked to hold liquid fractions in [0, 1]
    (a camera's grey levels cannot be read as presence); ``needed_by`` names the analysis in the error."""
    values = image.transpose("frame", "row", "col").values.astype(float)
    low, high = (float(values.min()), float(values.max())) if values.size else (0.0, 0.0)
    if low < -LIQUID_RANGE_TOL or high > 1 + LIQUID_RANGE_TOL:
        raise ValueError(f"{needed_by} need images of liquid fraction in [0, 1]; these hold values in [{low:g}, {high:g}]")
    return values
