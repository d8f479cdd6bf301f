"""Mean and RMS velocity profiles along the LDA line."""

from __future__ import annotations

import numpy as np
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


def profile_statistics(profiles) -> dict:
    """Headline numbers of the LDA-line profiles (from :func:`velocity_profiles`): the extrema
    Fig. 6 is read for, in m/s at y in m, and each gas jet's peak, width and direction
    (:func:`jet_half_maximum`, :func:`jet_direction`; keys ``jet_upper_*`` and ``jet_lower_*``)."""
    y_m = profiles["line_y"].values

    def extreme(name, pick):
        values = profiles[name].values
        index = int(pick(values))
        return float(values[index]), float(y_m[index])

    stats = {}
    for name, pick in (("u_mean", np.argmax), ("u_rms", np.argmax), ("v_mean", np.argmax), ("v_rms", np.argmax)):
        stats[f"{name}_max_m_s"], stats[f"{name}_max_at_y_m"] = extreme(name, pick)
    stats["v_mean_min_m_s"], stats["v_mean_min_at_y_m"] = extreme("v_mean", np.argmin)
    for side, sign in (("upper", 1.0), ("lower", -1.0)):
        stats.update({f"jet_{side}_{key}": value
                      for key, value in jet_half_maximum(y_m, profiles["u_mean"].values, sign).items()})
        stats.update({f"jet_{side}_{key}": value for key, value in
                      jet_direction(y_m, profiles["u_mean"].values, profiles["v_mean"].values, sign).items()})
    return stats


def jet_direction(y_m: np.ndarray, u_mean: np.ndarray, v_mean: np.ndarray, sign: float) -> dict:
    """One gas jet's fastest point on the LDA line (y > 0 for sign +1, y < 0 for -1): the peak of
    the mean speed |(u, v)| in m/s, where it is, and the mean flow's angle there in degrees,
    positive towards the axis (the angle nozzle's slots point 30 degrees towards it; a jet
    turned parallel to the axis reads 0). The angle nozzle's jets cross the line obliquely, so
    there the speed, not u, is what sets them beside the slot's 8/7 U_g. None where that side
    has no point or no forward flow."""
    side = sign * y_m > 0
    if not side.any() or not np.nanmax(u_mean[side]) > 0:
        return dict.fromkeys(("speed_peak_m_s", "speed_peak_at_y_m", "angle_towards_axis_deg"))
    y, u, v = y_m[side], u_mean[side], v_mean[side]
    peak = int(np.nanargmax(np.hypot(u, v)))
    return {
        "speed_peak_m_s": float(np.hypot(u[peak], v[peak])),
        "speed_peak_at_y_m": float(y[peak]),
        "angle_towards_axis_deg": float(np.degrees(np.arctan2(-sign * v[peak], u[peak]))),
    }


def jet_half_maximum(y_m: np.ndarray, u_mean: np.ndarray, sign: float) -> dict:
    """One gas jet on the LDA line (y > 0 for sign +1, y < 0 for -1): its peak mean u, where it
    is, and where the mean u has fallen to half the peak on its inner (axis) and outer side,
    interpolated linearly between the line's points; the width between them is the jet's full
    width at half maximum, to set beside the slot's H_g (a 1/7-power slot profile's is 0.99 H_g).
    An edge the side of the line does not reach (the jets merged on the axis) is None; every
    value is None where that side has no point or no forward flow (a line on one side only)."""
    side = sign * y_m > 0
    distance, u = sign * y_m[side], u_mean[side]
    if not side.any() or not np.nanmax(u) > 0:
        return dict.fromkeys(("u_peak_m_s", "u_peak_at_y_m", "half_max_inner_y_m", "half_max_outer_y_m", "fwhm_m"))
    order = np.argsort(distance)
    distance, u = distance[order], u[order]
    peak = int(np.argmax(u))
    half = 0.5 * u[peak]

    def crossing(step: int) -> float | None:
        index = peak
        while 0 <= index + step < len(u):
            if u[index + step] < half:
                a, b = index, index + step
                return float(distance[a] + (half - u[a]) * (distance[b] - distance[a]) / (u[b] - u[a]))
            index += step
        return None

    inner, outer = crossing(-1), crossing(+1)
    return {
        "u_peak_m_s": float(u[peak]),
        "u_peak_at_y_m": float(sign * distance[peak]),
        "half_max_inner_y_m": None if inner is None else sign * inner,
        "half_max_outer_y_m": None if outer is None else sign * outer,
        "fwhm_m": None if inner is None or outer is None else outer - inner,
    }
