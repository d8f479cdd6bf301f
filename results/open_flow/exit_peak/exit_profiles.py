"""Where the gas jets lose their peak: time-mean profiles of u across the gas slots of a gas-only
run, read two ways, at the duct's end and downstream up to the LDA line.

Issue 12 asks the time-mean u on the LDA line (x = 1.6 mm) to peak within 5 % of the slot
profile's 8/7 U_g; the demo spacing's PG6 gives 0.89. The LDA line is read by Shepard
interpolation over the kernel's support (3 dx = 0.9 mm at 0.3 mm, more than half the 1.6 mm
slot), which by itself lowers a peak. This script separates that from the flow:

* ``shepard``: the recorder's interpolation (`Simulation.sample`) on lines x = X, as the LDA line;
* ``binned``: the mean u of the gas particles within dx / 2 of the line, in y bins of dx: no
  kernel, only the particles' own velocities;
* ``ideal_shepard``: the slot's 1/7-power profile itself (the inflow's), read by the same Shepard
  sum on a lattice of spacing dx: what a perfect jet would show on the LDA line;
* the mass flux through each slot inside the duct, sum m u / dx over the band, against the
  inflow's rho_g U_g H_g (a flow-rate check that does not use the kernel).

* ``rows``: the mean u of the gas particles within dx / 2 of the line, binned on the lattice's
  rows ((j + 1/2) dx, the rows the inflow set them on), beside the inflow's own value at each row
  (``inflow_row_u_m_s``): where the flow has moved from its inflow, row by row.

    python -P results/open_flow/exit_peak/exit_profiles.py CASE DX T_END [T_FROM [LINES_MM [OPTIONS_JSON]]]
    python -P results/open_flow/exit_peak/exit_profiles.py PG6 3e-4 3e-3 1e-3
    python -P results/open_flow/exit_peak/exit_profiles.py PG6 2.025e-4 3e-3 1e-3 -20,-10,-5,-1,0,0.8,1.6
    python -P results/open_flow/exit_peak/exit_profiles.py PG6 2.025e-4 3e-3 1e-3 -20,-1,1.6 '{"gas_artificial_viscosity": 0}'

LINES_MM: the lines' x in mm, comma-separated, the last the LDA line's 1.6 (default -1,0,0.8,1.6);
the gas duct runs from its inflow at x = -22.4 mm to the face. OPTIONS_JSON: fields of the
default scheme to change (schemes.py; Numerics fields prefixed num_), recorded as ``options``. One JSON line on stdout (append it
to exit_profiles.jsonl); a PNG of the profiles beside it, exit_profiles_CASE_dxD.png (with
LINES_MM given, exit_profiles_CASE_dxD_lines.png).
"""

from __future__ import annotations

import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from sphstudy.atomizer.gas_quality import SLOT_PEAK_OVER_BULK, gas_quality
from sphstudy.atomizer.presets import preset
from sphstudy.atomizer.run import AtomizerRun
from sphstudy.atomizer.schemes import DEFAULT_SCHEME, scheme

HERE = Path(__file__).resolve().parent

#: Downstream distances of the lines from the nozzle face [m]; the last is the LDA line's
#: (checked against the geometry below). The first lies inside the ducts.
LINE_X = (-1.0e-3, 0.0, 0.8e-3, 1.6e-3)


def quintic_shape(q: np.ndarray) -> np.ndarray:
    """The quintic spline of the core (kernels.hpp) without its constant, q = r / h_s, h_s = dx."""
    q = np.asarray(q, dtype=float)
    return (np.clip(3 - q, 0, None) ** 5 - 6 * np.clip(2 - q, 0, None) ** 5 + 15 * np.clip(1 - q, 0, None) ** 5)


def slot_shape(y: np.ndarray, r_i: float, r_o: float) -> np.ndarray:
    """The inflow's 1/7-power profile over its centre value across the slot r_i < |y| < r_o, 0 elsewhere."""
    xi = (np.abs(y) - r_i) / (r_o - r_i)
    inside = (xi > 0) & (xi < 1)
    return np.where(inside, np.clip(1 - np.abs(2 * xi - 1), 0, 1) ** (1 / 7), 0.0)


def ideal_shepard(y: np.ndarray, dx: float, r_i: float, r_o: float, offsets: int = 8) -> np.ndarray:
    """The slot profile read by the Shepard sum on a square lattice of spacing dx filling the
    plane (the lattice's phase against the line averaged over ``offsets`` shifts in y)."""
    out = np.zeros_like(y)
    cols = np.arange(-3, 4) * dx
    for k in range(offsets):
        rows = np.arange(np.floor((y.min() - 4 * dx) / dx), np.ceil((y.max() + 4 * dx) / dx) + 1) * dx + k * dx / offsets
        X, Y = np.meshgrid(cols, rows)
        u = slot_shape(Y, r_i, r_o).ravel()
        for j, yj in enumerate(y):
            w = quintic_shape(np.hypot(X, Y - yj).ravel() / dx)
            out[j] += (w * u).sum() / w.sum()
    return out / offsets


def main(argv: list[str]) -> dict:
    case, dx, t_end = argv[0], float(argv[1]), float(argv[2])
    t_from = float(argv[3]) if len(argv) > 3 else 1e-3
    line_x = tuple(float(v) * 1e-3 for v in argv[4].split(",")) if len(argv) > 4 else LINE_X
    options = json.loads(argv[5]) if len(argv) > 5 else {}
    sch = scheme(DEFAULT_SCHEME)
    num_options = {k[4:]: v for k, v in options.items() if k.startswith("num_")}
    sch = dataclasses.replace(sch, numerics=dataclasses.replace(sch.numerics, **num_options),
                              **{k: v for k, v in options.items() if not k.startswith("num_")})
    work = Path(tempfile.mkdtemp(prefix=f"exit_{case}_"))
    # Snapshots at 4 kHz, as results/open_flow/shifting/drive.py: gas_quality reads the lowest pressure from them.
    run = AtomizerRun(case, preset("demo").replace(dx=dx, t_end=t_end, snapshot_rate=4000, threads=1), work,
                      progress=False, scheme=sch)
    geo, built = run.built.geometry, run.built
    top = next(d for d in geo.ducts if d.name == "gas_top")
    if top.exit_section is not None:
        raise SystemExit(f"{case}: the angle nozzle's slots are inclined; this script reads parallel slots only")
    r_i, r_o = top.origin[1], top.origin[1] + top.width
    if abs(line_x[-1] - geo.lda_line_x) > 1e-9:
        raise SystemExit(f"the LDA line of {case} is at {geo.lda_line_x} m, not {line_x[-1]} m")
    U_g = built.case.U_gas
    rho_g = built.scene.phases[0].rho0
    ys = np.arange(-r_o - 1.5e-3, r_o + 1.5e-3 + 1e-12, dx / 4)
    edges = np.arange(-r_o - 1.5e-3, r_o + 1.5e-3 + dx, dx)
    centres = 0.5 * (edges[1:] + edges[:-1])
    # Rows of the lattice, (j + 1/2) dx, with their edges at j dx.
    row_edges = np.arange(np.floor(edges[0] / dx), np.ceil(edges[-1] / dx) + 1) * dx
    row_centres = 0.5 * (row_edges[1:] + row_edges[:-1])
    lines = {x: np.column_stack([np.full_like(ys, x), ys]) for x in line_x}
    acc = {"shepard": {x: np.zeros(len(ys)) for x in line_x},
           "binned_sum": {x: np.zeros(len(centres)) for x in line_x},
           "binned_count": {x: np.zeros(len(centres)) for x in line_x},
           "rows_sum": {x: np.zeros(len(row_centres)) for x in line_x},
           "rows_count": {x: np.zeros(len(row_centres)) for x in line_x}}
    flux = {"top": [], "bottom": []}
    samples = [0]
    base_sample = run.recorder.sample

    def sample(sim, frame):
        base_sample(sim, frame)
        if sim.time < t_from - 1e-12:
            return
        samples[0] += 1
        pos, vel = sim.positions, sim.velocities
        gas = sim.fluid & (sim.phase == 0)
        for x in line_x:
            acc["shepard"][x] += sim.sample(lines[x])[:, 2]
            band = gas & (np.abs(pos[:, 0] - x) < 0.5 * dx)
            for name, e, c in (("binned", edges, centres), ("rows", row_edges, row_centres)):
                k = np.digitize(pos[band, 1], e) - 1
                ok = (k >= 0) & (k < len(c))
                np.add.at(acc[f"{name}_sum"][x], k[ok], vel[band, 0][ok])
                np.add.at(acc[f"{name}_count"][x], k[ok], 1)
        band = gas & (np.abs(pos[:, 0] - line_x[0]) < 0.5 * dx)
        m_u = sim.mass[band] * vel[band, 0] / dx
        yb = pos[band, 1]
        flux["top"].append(float(m_u[(yb > r_i) & (yb < r_o)].sum()))
        flux["bottom"].append(float(m_u[(yb < -r_i) & (yb > -r_o)].sum()))

    run.recorder.sample = sample
    t0 = time.perf_counter()
    run.run()
    wall = time.perf_counter() - t0
    quality = gas_quality(work, case, t_from=t_from)
    ideal = ideal_shepard(ys, dx, r_i, r_o) * SLOT_PEAK_OVER_BULK * U_g
    slot = (np.abs(ys) > r_i) & (np.abs(ys) < r_o)
    peak_ref = SLOT_PEAK_OVER_BULK * U_g
    result = {"case": case, "dx_m": dx, "t_end_s": t_end, "t_from_s": t_from, "samples": samples[0],
              "scheme": DEFAULT_SCHEME, "options": options,
              "U_gas_m_s": U_g, "slot_m": [r_i, r_o], "wall_s": wall,
              "gas_quality": {k: v for k, v in quality.items() if isinstance(v, (int, float, str))},
              "ideal_shepard_peak_over_slot_peak": float(ideal[slot].max() / peak_ref),
              "slot_mass_flux_over_inflow": {side: float(np.mean(v) / (rho_g * U_g * (r_o - r_i)))
                                             for side, v in flux.items()},
              "lines": {}}
    # The inflow's value at each row: the same profile and centre value the scene's buffer holds.
    group = next(g for g, d in built.duct_of_group.items() if d.name == "gas_top")
    row_pts = np.column_stack([np.full_like(row_centres, top.x_stop - 0.5 * top.length), row_centres])
    in_top = top.contains(row_pts, eps=1e-9 * dx)
    inflow_rows = np.full(len(row_centres), np.nan)
    inflow_duct = built.duct_of_group[group]  # its profile's walls are the lattice's with inflow_profile_on_lattice
    inflow_rows[in_top] = built.centre_velocity[group] * inflow_duct.velocity_shape(inflow_duct.local(row_pts[in_top])[1])
    result["row_centres_m"] = row_centres.tolist()
    result["inflow_row_u_m_s"] = inflow_rows.tolist()
    result["inflow_row_peak_over_slot_peak"] = float(np.nanmax(inflow_rows) / peak_ref)
    for x in line_x:
        sh = acc["shepard"][x] / samples[0]
        cnt = acc["binned_count"][x]
        bn = np.where(cnt > 0, acc["binned_sum"][x] / np.maximum(cnt, 1), np.nan)
        top_c = (centres > r_i) & (centres < r_o)
        bot_c = (centres < -r_i) & (centres > -r_o)
        rc = acc["rows_count"][x]
        rw = np.where(rc > 0, acc["rows_sum"][x] / np.maximum(rc, 1), np.nan)
        result["lines"][f"{x * 1e3:g} mm"] = {
            "rows_u_m_s": rw.tolist(),
            "rows_peak_over_slot_peak": float(np.nanmax(rw[in_top]) / peak_ref),
            "shepard_peak_over_slot_peak": [float(sh[slot & (ys > 0)].max() / peak_ref),
                                            float(sh[slot & (ys < 0)].max() / peak_ref)],
            "binned_peak_over_slot_peak": [float(np.nanmax(bn[top_c]) / peak_ref),
                                           float(np.nanmax(bn[bot_c]) / peak_ref)],
            "shepard_u_m_s": sh.tolist(), "binned_u_m_s": bn.tolist()}
    result["y_m"] = ys.tolist()
    result["bin_centres_m"] = centres.tolist()
    result["ideal_shepard_u_m_s"] = ideal.tolist()
    suffix = ("_lines" if line_x != LINE_X else "") + ("_" + "_".join(f"{k}{v}" for k, v in options.items()) if options else "")
    _plot(result, HERE / f"exit_profiles_{case}_dx{dx * 1e3:g}mm{suffix}.png")
    return result


def _plot(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    U = result["U_gas_m_s"]
    fig, axes = plt.subplots(1, len(result["lines"]), figsize=(3.2 * len(result["lines"]), 3.6), sharey=True)
    y = np.array(result["y_m"]) * 1e3
    yc = np.array(result["bin_centres_m"]) * 1e3
    for ax, (name, line) in zip(axes, result["lines"].items()):
        ax.plot(np.array(line["shepard_u_m_s"]) / U, y, label="Shepard (as the LDA line)")
        ax.plot(np.array(line["binned_u_m_s"]) / U, yc, "o", ms=3, label="particles in dx bins")
        ax.plot(np.array(result["ideal_shepard_u_m_s"]) / U, y, "k:", label="slot profile, Shepard-read")
        if "rows_u_m_s" in line:
            yr = np.array(result["row_centres_m"]) * 1e3
            ax.plot(np.array(line["rows_u_m_s"]) / U, yr, "s", ms=2.5, mfc="none", label="particles by lattice row")
            ax.plot(np.array(result["inflow_row_u_m_s"]) / U, yr, "r+", ms=5, label="inflow at each row")
        ax.axvline(SLOT_PEAK_OVER_BULK, color="grey", lw=0.6)
        ax.set_title(f"x = {name}")
        ax.set_xlabel("mean u / U_g")
        ax.set_xlim(-0.2, 1.4)
    axes[0].set_ylabel("y [mm]")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"{result['case']} at dx = {result['dx_m'] * 1e3:g} mm, mean over "
                 f"{result['t_from_s'] * 1e3:g}-{result['t_end_s'] * 1e3:g} ms (grey: the slot's 8/7 U_g)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    out = main(sys.argv[1:])
    print(json.dumps(out))
