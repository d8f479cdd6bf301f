"""Which probes are compared with which: the pairing conventions.

Top/bottom pairs
    A probe with ``probe_y > 0`` (top) is paired with a probe with
    ``probe_y < 0`` (bottom) at the same ``probe_x`` (within ``x_tol_m``); among
    several bottom candidates the one whose ``|probe_y|`` is closest to the top
    probe's ``probe_y`` (its mirror image) is taken.  Each probe is used once;
    probes on the axis (``probe_y == 0``) are never paired.

Stations for the wave speed
    The probes on one line parallel to the axis: those with ``probe_y >= 0``
    are grouped by ``probe_y`` (within ``y_tol_m``) and the group with the most
    probes is taken (ties: the one nearest the axis), sorted by ``probe_x``.
    Consecutive stations in that order form the pairs for the time lag.

Probes are referred to by their integer position along the ``probe`` dimension.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

#: Positions closer than this are "the same x" / "the same y", metres.  Far
#: below any probe spacing (SPH particle spacing is ~10 um), far above the
#: round-off of coordinates stored as float32 (~1e-10 m at x ~ 1 cm).
POSITION_TOL_M = 1e-6


def top_bottom_pairs(dataset: xr.Dataset, x_tol_m: float = POSITION_TOL_M) -> list[tuple[int, int]]:
    """All (top, bottom) probe index pairs, sorted by ``probe_x`` (metres)."""
    x = np.asarray(dataset["probe_x"].values, dtype=float)
    y = np.asarray(dataset["probe_y"].values, dtype=float)
    tops = sorted((i for i in range(x.size) if y[i] > 0), key=lambda i: (x[i], y[i]))
    used: set[int] = set()
    pairs = []
    for top in tops:
        candidates = [j for j in range(x.size) if y[j] < 0 and abs(x[j] - x[top]) <= x_tol_m and j not in used]
        if candidates:
            bottom = min(candidates, key=lambda j: abs(-y[j] - y[top]))
            used.add(bottom)
            pairs.append((top, bottom))
    return pairs


def nearest_pair(dataset: xr.Dataset, x_target_m: float, x_tol_m: float = POSITION_TOL_M) -> tuple[int, int]:
    """The top/bottom pair whose ``probe_x`` is closest to ``x_target_m`` (metres)."""
    pairs = top_bottom_pairs(dataset, x_tol_m)
    if not pairs:
        raise ValueError(
            "no top/bottom probe pair: need two probes with the same probe_x and probe_y of opposite sign"
        )
    x = dataset["probe_x"].values
    return min(pairs, key=lambda pair: abs(x[pair[0]] - x_target_m))


def line_stations(
    dataset: xr.Dataset, y_line_m: float | None = None, y_tol_m: float = POSITION_TOL_M
) -> list[int]:
    """Probe indices on one line parallel to the axis, sorted by ``probe_x``.

    ``y_line_m`` (metres) picks the line; by default the most populated line with
    ``probe_y >= 0`` (ties: nearest the axis), see the module docstring.
    """
    x = np.asarray(dataset["probe_x"].values, dtype=float)
    y = np.asarray(dataset["probe_y"].values, dtype=float)
    if y_line_m is None:
        candidates = sorted({float(v) for v in y if v >= 0})
        if not candidates:
            raise ValueError("no probe with probe_y >= 0 to measure a wave speed on")
        # Population of the line through each candidate y; the smallest y wins ties.
        y_line_m = max(candidates, key=lambda c: (int(np.sum(np.abs(y - c) <= y_tol_m)), -c))
    on_line = [i for i in range(x.size) if abs(y[i] - y_line_m) <= y_tol_m]
    on_line.sort(key=lambda i: x[i])
    if np.any(np.diff(x[on_line]) <= POSITION_TOL_M):
        raise ValueError(f"two probes share the same position on the line probe_y = {y_line_m:g} m")
    return on_line
