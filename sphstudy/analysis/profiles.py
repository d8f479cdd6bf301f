"""Mean and RMS velocity profiles along the LDA line."""

from __future__ import annotations

import xarray as xr

from .schema import ProbeSchemaError


def velocity_profiles(dataset: xr.Dataset) -> xr.Dataset:
    """Time-mean and RMS of ``u`` and ``v`` at each point of the LDA line.

    RMS is that of the fluctuation about the mean, ``sqrt(mean((u - mean(u))^2))``
    (the quantity LDA reports as "RMS velocity").

    Returns
    -------
    xarray.Dataset
        ``u_mean``, ``u_rms``, ``v_mean``, ``v_rms`` (m/s) over ``line_point``,
        with coordinate ``line_y`` (m).
    """
    for name in ("u", "v", "line_y"):
        if name not in dataset.variables:
            raise ProbeSchemaError(name, "missing; velocity profiles need u, v (time, line_point) and line_y")
    line_y = dataset["line_y"].assign_attrs(units="m", long_name="distance from the axis")
    profiles = xr.Dataset(coords={"line_y": line_y})
    for name, direction in (("u", "axial"), ("v", "radial")):
        velocity = dataset[name]
        profiles[f"{name}_mean"] = velocity.mean("time").assign_attrs(
            units="m/s", long_name=f"mean {direction} velocity"
        )
        profiles[f"{name}_rms"] = velocity.std("time").assign_attrs(
            units="m/s", long_name=f"RMS of the {direction} velocity fluctuation"
        )
    return profiles
