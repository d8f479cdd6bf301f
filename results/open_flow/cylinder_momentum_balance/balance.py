"""The drag of 2D-1 (`sphstudy.cases.cylinder`) measured a second way: from the momentum balance of
a rectangle around the cylinder, away from every wall, instead of from the wall pairs' reaction
(`Simulation.force_on_walls`). Prints one JSON line for runs.jsonl.

    python -P results/open_flow/cylinder_momentum_balance/balance.py N VARIANT [P_BACK]   # e.g. 15 default

VARIANT is `default` (shifting A = 2, the case's default until stop 28) or `tvf1` (the transport velocity, F = 1, in its
place); P_BACK is the background pressure over rho U_m^2 (default 0.25, the case's until stop 30, which
the records without a P_BACK ran at; the case's own is now 0).

For a steady flow the force of the fluid on the body is the flux of momentum through any surface
S that encloses it and no other wall,

    F = oint_S (-p n + tau . n - rho u (u . n)) ds - dM/dt,   tau = mu (grad u + grad u^T),

with n the outward normal and M the momentum inside S. The fields on S are kernel (Shepard)
interpolations of the fluid particles, their gradients central differences of that interpolant
over dx / 2; the integral is the trapezoidal rule at dx / 2. The window and the samples are the
case's own (the second half of the run, every 0.01 s), and dM/dt over the window is the change of
sum m u of the particles inside S. A uniform pressure (p_back) integrates to zero on a closed S.

The wall force's parts are recorded too: with the transport velocity its third part is the stress
term's share of the wall pairs (`Simulation.force_on_walls`, "transport"), which the force left
out before; `c_d_transport_stress_wall_pairs_estimate` is the same share evaluated here in NumPy
with the a_b of the step just taken (the pass read the previous step's), a check of its size.

Two measures of how much flow the channel carries, against the benchmark's U_mean H = 0.082 m^2/s:
the mass that entered through the inflow buffer per second over the window (/ rho0), and the
integral of rho u / rho0 across the channel at x = 0.05 m, 1.5 D upstream of its centre, within 3 dx of
each wall (against the inflow parabola's integral over the same span).
"""

import dataclasses
import json
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

from sphstudy.cases import cylinder
from sphstudy.config import Numerics

VARIANTS = {
    "default": cylinder.SHIFTING_NUMERICS,  # the case's default until stop 28, as the records name it
    "tvf1": Numerics(viscosity="morris1997", transport_velocity=1.0),
}
#: The control surface [m]: 0.05 m (one radius) upstream of the cylinder's front, 0.1 m (one D)
#: behind its rear, 0.07 m above and below it, so 0.08-0.09 m from the channel's walls.
X0, X1 = cylinder.CENTRE[0] - 0.1, cylinder.CENTRE[0] + 0.15
Y0, Y1 = cylinder.CENTRE[1] - 0.12, cylinder.CENTRE[1] + 0.12
X_UPSTREAM = 0.05


def quintic_w(r: np.ndarray, h: float) -> np.ndarray:
    """The 2D quintic spline (Morris, Fox & Zhu 1997), support 3 h, written from the formula."""
    q = r / h
    term = lambda edge: np.clip(edge - q, 0.0, None) ** 5  # noqa: E731
    return 7.0 / (478.0 * math.pi * h * h) * (term(3.0) - 6.0 * term(2.0) + 15.0 * term(1.0))


class Fields:
    """Shepard interpolation of the fluid particles' p, rho, u, v at any points."""

    def __init__(self, sim):
        fluid = sim.fluid
        self.pos = np.array(sim.positions[fluid])
        self.values = np.column_stack([sim.pressure[fluid], sim.density[fluid], sim.velocities[fluid]])
        self.vol = np.array(sim.volume[fluid])
        self.h = sim.scene.dx * sim.scene.numerics.support_over_dx / 3.0
        self.tree = cKDTree(self.pos)

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        dist, idx = self.tree.query(pts, k=64, distance_upper_bound=3.0 * self.h)
        found = np.isfinite(dist)
        idx = np.where(found, idx, 0)
        w = np.where(found, quintic_w(np.where(found, dist, 0.0), self.h), 0.0) * self.vol[idx]
        return np.einsum("pk,pkf->pf", w, self.values[idx]) / w.sum(axis=1, keepdims=True)


def side(a: np.ndarray, b: np.ndarray, normal: tuple[float, float], ds: float):
    """Points from a to b about ds apart, their trapezoidal weights, and the outward normal."""
    m = max(int(math.ceil(np.linalg.norm(b - a) / ds)), 2)
    s = np.linspace(0.0, 1.0, m + 1)
    pts = a + s[:, None] * (b - a)
    wts = np.full(m + 1, np.linalg.norm(b - a) / m)
    wts[[0, -1]] *= 0.5
    return pts, wts, np.array(normal)


def surface_force(fields: Fields, sides, dx: float, mu: float) -> np.ndarray:
    """oint (-p n + tau . n - rho u (u . n)) ds, split: rows pressure, viscous, momentum flux; columns x, y."""
    out = np.zeros((3, 2))
    e = 0.5 * dx
    for pts, wts, n in sides:
        f = fields(pts)
        p, rho, u = f[:, 0], f[:, 1], f[:, 2:4]
        dudx = (fields(pts + [e, 0.0])[:, 2:4] - fields(pts - [e, 0.0])[:, 2:4]) / (2 * e)
        dudy = (fields(pts + [0.0, e])[:, 2:4] - fields(pts - [0.0, e])[:, 2:4]) / (2 * e)
        txx, tyy = 2 * mu * dudx[:, 0], 2 * mu * dudy[:, 1]
        txy = mu * (dudy[:, 0] + dudx[:, 1])
        un = u @ n
        out[0] += [np.sum(-p * n[0] * wts), np.sum(-p * n[1] * wts)]
        out[1] += [np.sum((txx * n[0] + txy * n[1]) * wts), np.sum((txy * n[0] + tyy * n[1]) * wts)]
        out[2] += [np.sum(-rho * u[:, 0] * un * wts), np.sum(-rho * u[:, 1] * un * wts)]
    return out


def transport_stress_on_body(sim, body: np.ndarray) -> np.ndarray:
    """The force [N/m] on the body from the wall pairs of the transport velocity's stress term
    (sphcore/terms/transport_velocity.hpp: fluid a gains (1/2)(V_a^2 + V_b^2) A_a . grad W_ab
    from wall b, A_a = rho_a u_a (x) (dt / 2) a_b,a), which `force_on_walls` leaves out. It reads
    the a_b of the step just taken and the next step's dt, the pass's own (previous a_b, last
    dt) within the step-to-step change."""
    h = sim.scene.dx * sim.scene.numerics.support_over_dx / 3.0
    fluid = np.nonzero(sim.fluid)[0]
    walls = np.nonzero(body)[0]
    pos, vol = sim.positions, sim.volume
    tree = cKDTree(pos[walls])
    pairs = tree.query_ball_point(pos[fluid], 3.0 * h)
    a_idx = np.repeat(fluid, [len(p) for p in pairs])
    b_idx = walls[np.concatenate([np.asarray(p, dtype=int) for p in pairs])]
    d = pos[a_idx] - pos[b_idx]
    r = np.hypot(d[:, 0], d[:, 1])
    q = r / h
    # d W / d r of the quintic, over r
    dw = -5.0 * (np.clip(3 - q, 0, None) ** 4 - 6 * np.clip(2 - q, 0, None) ** 4 + 15 * np.clip(1 - q, 0, None) ** 4)
    dw_r = 7.0 / (478.0 * math.pi * h * h) * dw / h / np.where(r > 0, r, 1.0)
    g = (0.5 * (vol[a_idx] ** 2 + vol[b_idx] ** 2) * dw_r)[:, None] * d
    rho_u = sim.density[a_idx, None] * sim.velocities[a_idx]
    drift = 0.5 * sim.dt * sim._solver.transport_acc[a_idx]
    on_fluid = rho_u * (drift * g).sum(axis=1, keepdims=True)  # (rho u (x) drift) . g
    return -on_fluid.sum(axis=0)


def main():
    n, name = int(sys.argv[1]), sys.argv[2]
    p_back = float(sys.argv[3]) * cylinder.RHO0 * cylinder.U_MAX**2 if len(sys.argv) > 3 else cylinder.P_BACK_BEFORE
    dx = cylinder.D / n
    corners = [np.array(c) for c in ((X0, Y0), (X1, Y0), (X1, Y1), (X0, Y1))]
    normals = [(0.0, -1.0), (1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)]
    sides = [side(corners[k], corners[(k + 1) % 4], normals[k], 0.5 * dx) for k in range(4)]
    ys = np.arange(3 * dx, cylinder.H - 3 * dx + 1e-12, 0.5 * dx)
    upstream = np.column_stack([np.full_like(ys, X_UPSTREAM), ys])
    acc = {"t": [], "surface": [], "momentum": [], "mass_in": [], "flux": [], "transport": []}

    def observe(sim):
        if sim.time <= 0.5 * cylinder.T_END:
            return
        fields = Fields(sim)
        acc["t"].append(sim.time)
        acc["surface"].append(surface_force(fields, sides, dx, cylinder.MU))
        fl = sim.fluid
        pos = sim.positions[fl]
        inside = (pos[:, 0] > X0) & (pos[:, 0] < X1) & (pos[:, 1] > Y0) & (pos[:, 1] < Y1)
        acc["momentum"].append((sim.mass[fl][inside, None] * sim.velocities[fl][inside]).sum(axis=0))
        acc["mass_in"].append(float(sim.mass_in[0]))
        if sim.scene.numerics.transport_velocity > 0:
            acc["transport"].append(transport_stress_on_body(sim, cylinder.cylinder_particles(sim)))
        f = fields(upstream)
        q = f[:, 1] * f[:, 2] / cylinder.RHO0  # the mass flux, which compressibility does not change
        acc["flux"].append(float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(ys))))

    result = cylinder.run(n=n, threads=1, numerics=VARIANTS[name], p_back=p_back, observe=observe).to_dict()
    t = np.array(acc["t"])
    surface = np.mean(acc["surface"], axis=0)
    dmdt = (acc["momentum"][-1] - acc["momentum"][0]) / (t[-1] - t[0])
    scale = 0.5 * cylinder.RHO0 * cylinder.U_MEAN**2 * cylinder.D
    q_nominal = cylinder.U_MEAN * cylinder.H
    parabola = np.sum(0.5 * (cylinder.inflow_profile(ys[1:]) + cylinder.inflow_profile(ys[:-1])) * np.diff(ys))
    record = {
        "n": n, "variant": name, "p_back_pa": p_back, "numerics": dataclasses.asdict(VARIANTS[name]),
        "c_d_wall_force": result["drag_coefficient"],
        "c_d_wall_force_pressure_part": result["drag_coefficient_pressure_part"],
        "c_d_wall_force_transport_part": result["drag_coefficient_transport_part"],
        "c_d_momentum_balance": float((surface[:, 0].sum() - dmdt[0]) / scale),
        "c_d_balance_parts": {"pressure": surface[0, 0] / scale, "viscous": surface[1, 0] / scale,
                              "momentum_flux": surface[2, 0] / scale, "unsteady": float(-dmdt[0] / scale)},
        "c_d_transport_stress_wall_pairs_estimate":
            float(np.mean(acc["transport"], axis=0)[0] / scale) if acc["transport"] else 0.0,
        "c_l_wall_force": result["lift_coefficient"],
        "c_l_momentum_balance": float((surface[:, 1].sum() - dmdt[1]) / scale),
        "flow_rate_from_inflow_over_nominal": (acc["mass_in"][-1] - acc["mass_in"][0]) / (t[-1] - t[0])
        / cylinder.RHO0 / q_nominal,
        "flux_upstream_over_parabola": float(np.mean(acc["flux"]) / parabola),
        "recirculation_length_m": result["recirculation_length_m"], "steps": result["steps"],
        "wall_s": result["wall_s"], "samples": len(t),
        "command": f"python -P results/open_flow/cylinder_momentum_balance/balance.py {' '.join(sys.argv[1:])}",
    }
    print(json.dumps(record))


if __name__ == "__main__":
    main()
