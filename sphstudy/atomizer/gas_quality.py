"""How physical the gas of an atomizer run is: the measures of issue 12, from a run's files.

From ``CASE.nc`` (the LDA line and mass records) and, where present, ``CASE_particles.nc``
(snapshots): the RMS of u and v in the laminar co-flow on the LDA line (4 to 5 mm from the
axis, where the entrainment gas flows slowly and steadily: fluctuations there are numerical
noise), the peak of the time-mean u on the LDA line against the slot profile's 8/7 U_g (the
1/7-power profile's centre value), the particle count over the window, the cavity's mean and
lowest pressure, and the mean gas speed in the slow far co-flow (|y| > 6 mm, x < 15 mm).

``sphstudy gas-quality OUT CASE [--from S]`` prints them; every figure carries its unit.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

#: The co-flow band of the LDA line [m] and the far co-flow region (|y| > Y, x < X) [m].
COFLOW_BAND = (4e-3, 5e-3)
FAR_COFLOW_Y, FAR_COFLOW_X = 6e-3, 15e-3
#: Peak of the 1/7-power slot profile over its bulk speed: (n + 1) / n with n = 7.
SLOT_PEAK_OVER_BULK = 8.0 / 7.0


def gas_quality(out: str | Path, case: str, t_from: float = 1e-3, t_to: float = float("inf")) -> dict:
    """The measures over t_from <= t <= t_to [s] (see the module docstring)."""
    import xarray as xr

    out = Path(out)
    with xr.open_dataset(out / f"{case}.nc") as ds:
        ds = ds.load()
    U_g = float(ds.attrs["U_gas_m_s"])
    p_back = float(ds.attrs["p_back_pa"])
    t = ds["time"].values
    window = (t >= t_from - 1e-12) & (t <= t_to + 1e-12)
    if window.sum() < 2:
        raise ValueError(f"t_from = {t_from!r} s leaves fewer than 2 samples: the run ends at {t[-1]:.4g} s")
    y = ds["line_y"].values
    band = (np.abs(y) >= COFLOW_BAND[0]) & (np.abs(y) <= COFLOW_BAND[1])
    u = ds["u"].values[window]
    v = ds["v"].values[window]
    rms_u = float(np.sqrt(np.mean(np.var(u[:, band], axis=0))))
    rms_v = float(np.sqrt(np.mean(np.var(v[:, band], axis=0))))
    mean_u = u.mean(axis=0)
    n = ds["n_particles"].values[window]
    m_in = ds["mass_in"].values[window].sum(axis=1)
    m_out = ds["mass_out"].values[window].sum(axis=1)
    m_inside = ds["mass_inside"].values[window].sum(axis=1)
    record = {
        "case": case, "scheme": ds.attrs.get("scheme", "paper"), "t_from_s": t_from, "t_to_s": float(t[window][-1]),
        "U_gas_m_s": U_g,
        "coflow_rms_u_over_Ug": rms_u / U_g, "coflow_rms_v_over_Ug": rms_v / U_g,
        "coflow_rms_uv_over_Ug": float(np.hypot(rms_u, rms_v)) / U_g,
        "lda_mean_u_peak_over_slot_peak": float(mean_u.max()) / (SLOT_PEAK_OVER_BULK * U_g),
        "particles_change_in_window": float(n[-1] - n[0]) / float(n[0]),
        "particles_range_in_window": float(n.max() - n.min()) / float(n.mean()),
        "mass_in_kg_per_m": float(m_in[-1] - m_in[0]), "mass_out_kg_per_m": float(m_out[-1] - m_out[0]),
        "mass_inside_change": float(m_inside[-1] - m_inside[0]) / float(m_inside[0]),
    }
    snapshots = out / f"{case}_particles.nc"
    if snapshots.exists():
        record.update(_snapshot_measures(snapshots, p_back, U_g, t_from, t_to))
    return record


def _snapshot_measures(path: Path, p_back: float, U_g: float, t_from: float, t_to: float) -> dict:
    import xarray as xr

    with xr.open_dataset(path) as ds:
        ds = ds.load()
    bounds = np.concatenate([[0], np.cumsum(ds["count"].values)])
    times = ds["snapshot_time"].values
    mean_dp, min_p, far_speed, n_fluid = [], [], [], []
    for k in range(len(times)):
        sl = slice(int(bounds[k]), int(bounds[k + 1]))
        fluid = (ds["kind"].values[sl] == 0) & (ds["x"].values[sl] > 0)
        gas = fluid & (ds["phase"].values[sl] == 0)
        p = ds["p"].values[sl]
        x, y = ds["x"].values[sl], ds["y"].values[sl]
        speed = np.hypot(ds["u"].values[sl], ds["v"].values[sl])
        far = gas & (np.abs(y) > FAR_COFLOW_Y) & (x < FAR_COFLOW_X)
        mean_dp.append(float(p[gas].mean() - p_back))
        min_p.append(float(p[gas].min()))
        far_speed.append(float(speed[far].mean()) if far.any() else float("nan"))
        n_fluid.append(int(fluid.sum()))
    later = (times >= t_from - 1e-12) & (times <= t_to + 1e-12)
    last = int(np.flatnonzero(later)[-1]) if later.any() else -1
    return {
        "snapshot_time_s": times.tolist(),
        "cavity_mean_p_minus_p_back_pa": mean_dp, "cavity_min_p_pa": min_p,
        "far_coflow_mean_speed_m_s": far_speed, "cavity_fluid_particles": n_fluid,
        "min_p_after_from_pa": float(np.min(np.array(min_p)[later])) if later.any() else float("nan"),
        "far_coflow_speed_end_over_Ug": far_speed[last] / U_g,
    }


def main(argv: list[str] | None = None) -> int:
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="sphstudy gas-quality", description=__doc__.split("\n\n")[0])
    parser.add_argument("out", help="the run's output folder")
    parser.add_argument("case", help="Table 2 case name")
    parser.add_argument("--from", dest="t_from", type=float, default=1e-3, help="window start [s] (default 1e-3)")
    parser.add_argument("--to", dest="t_to", type=float, default=float("inf"), help="window end [s] (default: the end)")
    args = parser.parse_args(argv)
    try:
        record = gas_quality(args.out, args.case, args.t_from, args.t_to)
    except (FileNotFoundError, ValueError, KeyError) as exc:
        print(f"sphstudy gas-quality: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(record, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
