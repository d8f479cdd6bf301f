"""Where the 2D-1 drag's sensitivity to a uniform pressure (G, pressure_level.py) comes from.

G per half of the body, on the initial lattice and after T seconds of the `cylinder` run (the
same ramp and 0.06 s samples as `cylinder.run`), and the fluid next to each half: how many
fluid particles lie within 2 dx of the surface, their mean gap to it and their density. A
uniform pressure on one half of the continuum's cylinder gives +-D p, +-50 per pascal in the
coefficient's units (0.5 rho U_mean^2 D = 0.002 N/m).

    python -P results/open_flow/cylinder_level/where_g.py [N [T]]     # 15 4: about 2 min
"""

from __future__ import annotations

import sys

import numpy as np

from sphstudy.cases import cylinder
from sphstudy.simulation import Simulation

SCALE = 0.5 * cylinder.RHO0 * cylinder.U_MEAN**2 * cylinder.D


def g_of(sim: Simulation, flags: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(G, force) in C_D units: the force's change per pascal added to every pressure, and the force."""
    f0 = sim.force_on_walls(flags)["total"] / SCALE
    p = sim.pressure
    p += 1.0
    f1 = sim.force_on_walls(flags)["total"] / SCALE
    p -= 1.0
    return f1 - f0, f0


def report(sim: Simulation, label: str) -> None:
    body = cylinder.cylinder_particles(sim)
    x = sim.positions[:, 0] - cylinder.CENTRE[0]
    y = sim.positions[:, 1] - cylinder.CENTRE[1]
    r, radius = np.hypot(x, y), 0.5 * cylinder.D
    near = sim.fluid & (r < radius + 2.0 * sim.scene.dx)
    print(f"{label}:")
    for name, half, side in (("whole", body, near), ("front half", body & (x < 0), near & (x < 0)),
                             ("rear half", body & (x >= 0), near & (x >= 0))):
        g, f = g_of(sim, half)
        line = f"  {name}: G_x {g[0]:+.3f}, G_y {g[1]:+.3f} per Pa; C_D part {f[0]:+.4f}"
        if name != "whole" and side.any():
            line += (f"; {side.sum()} fluid particles within 2 dx of the surface, mean gap"
                     f" {(r[side] - radius).mean() / sim.scene.dx:.3f} dx, density {sim.density[side].mean():.5f}")
        print(line)


def main(n: int, t_end: float) -> None:
    sim = Simulation(cylinder.build_scene(n, None, cylinder.C, cylinder.P_BACK), threads=1)
    report(sim, f"N = {n}, the initial lattice")
    ramped, k = False, 0
    while sim.time < t_end - 1e-12:
        k += 1
        t_next = k * 0.06
        if not ramped:  # the ramp exactly as cylinder.run applies it
            ramped = cylinder.apply_inflow_ramp(sim, t_next)
        sim.advance_to(t_next)
    report(sim, f"N = {n}, t = {sim.time:g} s")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15, float(sys.argv[2]) if len(sys.argv) > 2 else 4.0)
