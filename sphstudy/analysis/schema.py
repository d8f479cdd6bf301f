"""The probe schema: the interface between simulation, experiment and analysis.

A probe file is a netCDF file (or an in-memory ``xarray.Dataset``) holding

required
    ``time(time)``            coordinate, seconds, strictly increasing, uniform step
    ``probe_x(probe)``        coordinate, metres downstream of the nozzle exit
    ``probe_y(probe)``        coordinate, metres from the axis (> 0 top, < 0 bottom)
    ``liquid(time, probe)``   liquid presence at each probe, 0 (gas) to 1 (liquid)

optional, LDA line (both or neither)
    ``line_y(line_point)``    coordinate, metres from the axis
    ``u(time, line_point)``   axial velocity, m/s
    ``v(time, line_point)``   radial velocity, m/s

optional, camera images
    ``frame_time(frame)``     coordinate, seconds, uniform step
    ``image(frame, row, col)`` intensity (any unit); ``col`` runs downstream (x),
                              ``row`` across the jet (y); attributes
                              ``pixel_size_x_m`` and ``pixel_size_y_m`` (metres)

Every variable must be finite (no NaN/inf).  Violations raise
:class:`ProbeSchemaError`, which names the variable at fault; a file that cannot be read
(torn, not netCDF, or a variable failing its Fletcher-32 checksum, which ``sphstudy run``
writes on every variable) names ``'file'``.  A byte altered in a file without checksums
cannot be told from data, unless it breaks a rule above.
"""

from __future__ import annotations

import math
from os import PathLike
from pathlib import Path

import numpy as np
import xarray as xr

#: Largest allowed deviation of a time step from the mean step, as a fraction
#: of the mean step.  1 % tolerates times stored as float32 (whose rounding is
#: ~1e-7 of the absolute time, i.e. up to a few 1e-3 of a 10 us step at t ~ 1 s)
#: while still catching a dropped or duplicated sample (a 100 % deviation).
SAMPLING_RTOL = 1e-2

#: Liquid presence may exceed [0, 1] by this much (interpolation round-off).
LIQUID_RANGE_TOL = 1e-6

_SECOND_UNITS = {"s", "sec", "secs", "second", "seconds"}


class ProbeSchemaError(ValueError):
    """A probe file or Dataset violates the probe schema.

    Attributes
    ----------
    variable : str
        The variable, coordinate, dimension or attribute at fault
        (``"file"`` when the file itself cannot be read).
    problem : str
        What is wrong with it, in words.
    """

    def __init__(self, variable: str, problem: str):
        self.variable = variable
        self.problem = problem
        super().__init__(f"probe schema: {variable!r}: {problem}")


def load_probes(
    source: str | PathLike | xr.Dataset,
    *,
    min_frequency_hz: float | None = None,
    sampling_rtol: float = SAMPLING_RTOL,
) -> xr.Dataset:
    """Read a probe file (netCDF path or Dataset) into memory and validate it.

    Times are read as plain numbers (no CF date decoding), so ``time`` must be
    stored in seconds.  See :func:`validate_probes` for the checks and the
    returned normalised Dataset.
    """
    if isinstance(source, xr.Dataset):
        return validate_probes(source, min_frequency_hz=min_frequency_hz, sampling_rtol=sampling_rtol)
    path = Path(source)
    if not path.is_file():
        raise FileNotFoundError(f"probe file not found: {path}")
    try:
        # decode_* = False: keep seconds as numbers; CF decoding would turn
        # "seconds since ..." into dates and plain "seconds" into timedeltas.
        with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as opened:
            dataset = opened.load()
    except (OSError, ValueError, RuntimeError) as exc:  # not netCDF / no engine / HDF error (checksum)
        reason = " ".join(str(exc).split())  # one line: some readers' messages span several
        raise ProbeSchemaError("file", f"cannot read {path} as netCDF ({reason})") from exc
    return validate_probes(dataset, min_frequency_hz=min_frequency_hz, sampling_rtol=sampling_rtol)


def validate_probes(
    dataset: xr.Dataset,
    *,
    min_frequency_hz: float | None = None,
    sampling_rtol: float = SAMPLING_RTOL,
) -> xr.Dataset:
    """Check ``dataset`` against the probe schema and return a normalised copy.

    Parameters
    ----------
    dataset : xarray.Dataset
        Probe data following the schema in this module's docstring.
    min_frequency_hz : float, optional
        Lowest frequency the analysis will ask for, Hz.  The record (and the
        image record, if any) must then last at least one period, i.e.
        ``n_samples * dt >= 1 / min_frequency_hz``.
    sampling_rtol : float
        Allowed deviation of any time step from the mean step (fraction).

    Returns
    -------
    xarray.Dataset
        A copy with ``time`` (and ``frame_time``) as float64 seconds and the
        arrays transposed to the schema's dimension order.

    Raises
    ------
    ProbeSchemaError
        Naming the first variable that violates the schema.
    """
    if not isinstance(dataset, xr.Dataset):
        raise ProbeSchemaError("file", f"expected an xarray.Dataset, got {type(dataset).__name__}")
    if min_frequency_hz is not None and not (min_frequency_hz > 0 and math.isfinite(min_frequency_hz)):
        raise ValueError(f"min_frequency_hz must be a positive number, got {min_frequency_hz!r}")

    # Coordinates may arrive as data variables (e.g. written by other tools);
    # drop them so they can be re-attached as coordinates below.
    out = dataset.drop_vars([n for n in ("probe_x", "probe_y", "line_y", "frame_time") if n in dataset.data_vars])
    time_s = _uniform_time_axis(dataset, "time", "time", sampling_rtol, min_frequency_hz)
    out = out.assign_coords(time=("time", time_s, {"units": "s"}))

    for name, what in (("probe_x", "metres downstream of the nozzle exit"), ("probe_y", "metres from the axis")):
        values = _finite_variable(dataset, name, ("probe",), f"coordinate {name}(probe), {what}")
        out = out.assign_coords({name: ("probe", values.astype(float), {"units": "m"})})

    liquid = _finite_variable(dataset, "liquid", ("time", "probe"), "liquid(time, probe), liquid presence 0..1")
    low, high = float(liquid.min()), float(liquid.max())
    if low < -LIQUID_RANGE_TOL or high > 1 + LIQUID_RANGE_TOL:
        raise ProbeSchemaError("liquid", f"liquid presence must lie in [0, 1], found values in [{low:g}, {high:g}]")
    out["liquid"] = (("time", "probe"), liquid.astype(float), dataset["liquid"].attrs)

    if "u" in dataset.variables or "v" in dataset.variables:
        line_y = _finite_variable(dataset, "line_y", ("line_point",), "coordinate line_y(line_point) in metres")
        out = out.assign_coords(line_y=("line_point", line_y.astype(float), {"units": "m"}))
        for name in ("u", "v"):
            velocity = _finite_variable(dataset, name, ("time", "line_point"), f"{name}(time, line_point) in m/s")
            out[name] = (("time", "line_point"), velocity.astype(float), {**dataset[name].attrs, "units": "m/s"})

    if "image" in dataset.variables:
        frame_time_s = _uniform_time_axis(dataset, "frame_time", "frame", sampling_rtol, min_frequency_hz)
        out = out.assign_coords(frame_time=("frame", frame_time_s, {"units": "s"}))
        image = _finite_variable(dataset, "image", ("frame", "row", "col"), "image(frame, row, col)")
        attrs = dict(dataset["image"].attrs)
        for attr in ("pixel_size_x_m", "pixel_size_y_m"):
            try:
                size = float(attrs[attr])
            except (KeyError, TypeError, ValueError):
                raise ProbeSchemaError(
                    f"image.{attr}", "missing or not a number; give the pixel size in metres as an attribute of image"
                ) from None
            if not (size > 0 and math.isfinite(size)):
                raise ProbeSchemaError(f"image.{attr}", f"pixel size must be a positive length in metres, got {size!r}")
            attrs[attr] = size
        out["image"] = (("frame", "row", "col"), image.astype(float), attrs)
    return out


def sampling_interval_s(time_s: np.ndarray) -> float:
    """Mean time step of a validated (uniform) time axis, seconds."""
    time_s = np.asarray(time_s, dtype=float)
    return float((time_s[-1] - time_s[0]) / (time_s.size - 1))


def _finite_variable(dataset: xr.Dataset, name: str, dims: tuple[str, ...], expected: str) -> np.ndarray:
    """Values of ``name`` in ``dims`` order, after checking dims, dtype and finiteness."""
    if name not in dataset.variables:
        raise ProbeSchemaError(name, f"missing; expected {expected}")
    variable = dataset[name]
    if set(variable.dims) != set(dims) or len(variable.dims) != len(dims):
        raise ProbeSchemaError(name, f"has dimensions {tuple(variable.dims)}, expected {dims}")
    if 0 in variable.shape:
        raise ProbeSchemaError(name, f"is empty (shape {variable.shape})")
    values = variable.transpose(*dims).values
    real = np.issubdtype(values.dtype, np.number) and not np.issubdtype(values.dtype, np.complexfloating)
    if not (real or values.dtype == np.bool_):  # booleans: presence recorded as True/False
        raise ProbeSchemaError(name, f"must be real numbers, got dtype {values.dtype}")
    bad = ~np.isfinite(values)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        where = ", ".join(f"{d}={i}" for d, i in zip(dims, first))
        raise ProbeSchemaError(name, f"{int(bad.sum())} NaN/inf value(s), first at {where}")
    return values


def _uniform_time_axis(
    dataset: xr.Dataset, name: str, dim: str, rtol: float, min_frequency_hz: float | None
) -> np.ndarray:
    """The coordinate ``name(dim)`` as float64 seconds, checked to be uniform and long enough."""
    if dim not in dataset.dims:
        raise ProbeSchemaError(dim, f"missing dimension {dim!r}")
    if name not in dataset.variables:
        raise ProbeSchemaError(name, f"missing coordinate {name}({dim}) in seconds")
    coordinate = dataset[name]
    if coordinate.dims != (dim,):
        raise ProbeSchemaError(name, f"has dimensions {tuple(coordinate.dims)}, expected ({dim!r},)")
    values = coordinate.values
    if np.issubdtype(values.dtype, np.timedelta64):
        seconds = values / np.timedelta64(1, "s")
    elif np.issubdtype(values.dtype, np.datetime64):
        seconds = (values - values[0]) / np.timedelta64(1, "s")
    elif np.issubdtype(values.dtype, np.number):
        units = str(coordinate.attrs.get("units", coordinate.encoding.get("units", "s"))).strip().lower()
        if units not in _SECOND_UNITS and not units.split(" since ")[0] in _SECOND_UNITS:
            raise ProbeSchemaError(name, f"units are {units!r}; store times in seconds (units 's')")
        seconds = values.astype(float)
    else:
        raise ProbeSchemaError(name, f"must hold times in seconds, got dtype {values.dtype}")
    if not np.all(np.isfinite(seconds)):
        raise ProbeSchemaError(name, f"{int((~np.isfinite(seconds)).sum())} NaN/inf time value(s)")
    if seconds.size < 2:
        raise ProbeSchemaError(name, f"needs at least 2 samples, got {seconds.size}")
    steps = np.diff(seconds)
    if np.any(steps <= 0):
        index = int(np.argmax(steps <= 0))
        raise ProbeSchemaError(name, f"must be strictly increasing (step {index} -> {index + 1} is {steps[index]:g} s)")
    mean_step = sampling_interval_s(seconds)
    deviation = np.abs(steps - mean_step)
    if deviation.max() > rtol * mean_step:
        index = int(np.argmax(deviation))
        raise ProbeSchemaError(
            name,
            f"non-uniform sampling: step {index} is {steps[index]:.6g} s against a mean step of {mean_step:.6g} s "
            f"(tolerance {rtol:.0%}); resample to a uniform step",
        )
    if min_frequency_hz is not None:
        record_s = seconds.size * mean_step
        if record_s * min_frequency_hz < 1:
            needed = math.ceil(1 / (min_frequency_hz * mean_step))
            raise ProbeSchemaError(
                name,
                f"{seconds.size} samples ({record_s:.6g} s) are fewer than one period of the lowest frequency "
                f"asked for ({min_frequency_hz:g} Hz needs at least {needed} samples)",
            )
    return seconds
