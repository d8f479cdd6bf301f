"""Does the 2D-1 drag depend on the pressure level?  C_D with and without the level's share.

The force on a closed body from a uniform pressure is zero in the continuum. The wall-pair sum
of the symmetric pressure gradient, sum (p_a + p_b) V_a V_b grad W, gives it a share G p_level
wherever the fluid next to the wall is not spread alike all round the body. This runs the
`cylinder` case as `cylinder.run` does (the same ramp and samples, so the same trajectory), and at
each sample also measures

* G, the change of C_D per pascal of a uniform pressure added to every particle (the force is
  linear in the pressures, so one evaluation with p + 1 Pa gives it exactly);
* p_w, the mean pressure of the cylinder's wall particles (the pressure the fluid puts on the
  body, as the wall condition extrapolates it);
* C_D - G p_w, the drag with the mean surface pressure taken off, which a uniform level leaves alone.

    python -P results/open_flow/cylinder_level/pressure_level.py N T_END SAMPLES_OVER_T_END [T_FROM [T_STOP]]

T_STOP stops the run early: the samples are still spaced T_END / SAMPLES, as `cylinder.run` spaces
them, so the first T_STOP seconds of a T_END run are followed (the sample times' rounding alone
changes the trajectory: 12 s in 200 samples is not 36 s in 600).

One JSON line on stdout (append it to results/open_flow/cylinder_level/runs.jsonl).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from sphstudy.cases import cylinder
from sphstudy.simulation import Simulation


def main(argv: list[str]) -> dict:
    n, t_end, samples = int(argv[0]), float(argv[1]), int(argv[2])
    t_from = float(argv[3]) if len(argv) > 3 else min(cylinder.SETTLE_TIME, 0.5 * t_end)
    t_stop = float(argv[4]) if len(argv) > 4 else t_end
    t0 = time.perf_counter()
    sim = Simulation(cylinder.build_scene(n, None, cylinder.C, cylinder.P_BACK), threads=1)
    scale = 0.5 * cylinder.RHO0 * cylinder.U_MEAN**2 * cylinder.D
    rows, ramped = [], False
    for k in range(1, samples + 1):
        t_next = k * t_end / samples
        if not ramped:  # the ramp exactly as cylinder.run applies it
            ramped = cylinder.apply_inflow_ramp(sim, t_next)
        if t_next > t_stop + 1e-9:
            break
        sim.advance_to(t_next)
        body = cylinder.cylinder_particles(sim)
        c_d = sim.force_on_walls(body)["total"][0] / scale
        p = sim.pressure
        p += 1.0
        g = sim.force_on_walls(body)["total"][0] / scale - c_d
        p -= 1.0
        p_w = float(p[body].mean())
        rows.append((sim.time, c_d, g, p_w, int(sim.fluid.sum())))
    r = np.array(rows)
    after = r[:, 0] > t_from
    windows = []
    for a in np.arange(np.floor(t_from), r[-1, 0] - 1e-9, 1.0):
        w = (r[:, 0] > a) & (r[:, 0] <= a + 1.0)
        windows.append({"t_from_s": float(a), "c_d": float(r[w, 1].mean()), "g_per_pa": float(r[w, 2].mean()),
                        "p_wall_pa": float(r[w, 3].mean()), "c_d_level_free": float((r[w, 1] - r[w, 2] * r[w, 3]).mean()),
                        "fluid_particles": float(r[w, 4].mean())})
    return {"n": n, "t_end_s": t_end, "samples": samples, "t_from_s": t_from, "t_stop_s": float(r[-1, 0]),
            "c_d": float(r[after, 1].mean()), "g_per_pa": float(r[after, 2].mean()), "p_wall_pa": float(r[after, 3].mean()),
            "c_d_level_free": float((r[after, 1] - r[after, 2] * r[after, 3]).mean()),
            "windows": windows, "steps": sim.steps, "wall_s": time.perf_counter() - t0,
            "command": "python -P results/open_flow/cylinder_level/pressure_level.py " + " ".join(argv)}


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5, 6):
        raise SystemExit(__doc__)
    print(json.dumps(main(sys.argv[1:])))
