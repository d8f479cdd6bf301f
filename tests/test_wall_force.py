"""The force of the fluid on a set of wall particles (Simulation.force_on_walls), checked against
forces known without it: the hydrostatic pressure on a tank's floor and lid, the weight of the
fluid, and the body force that a steady channel flow's wall shear must carry; then the drag of
Schaefer & Turek's confined cylinder (the `cylinder` validation case)."""

import dataclasses

import numpy as np
import pytest

from sphstudy import Simulation
from sphstudy.cases import channel, cylinder, hydrostatic, poiseuille
from sphstudy.config import KIND_CODES


@pytest.fixture(scope="module")
def tank():
    sim = Simulation(hydrostatic.build_scene(10), threads=1)
    sim.advance_to(hydrostatic.T_END)
    return sim


def test_the_floor_carries_the_hydrostatic_pressure(tank):
    width = hydrostatic.tank_width(10)
    y = tank.positions[:, 1]
    wall = tank.kind == KIND_CODES["wall"]
    floor = tank.force_on_walls(wall & (y < 0.0))
    p_floor = hydrostatic.exact_pressure(np.array([0.0]))[0]
    # Measured 0.02 % below p(0) W: the settled column is hydrostatic to its RMS error (0.1 %).
    assert floor["total"][1] == pytest.approx(-p_floor * width, rel=2e-3)
    # The lid holds the column at p_back = P_TOP: measured 0.6 % low at n = 10.
    lid = tank.force_on_walls(wall & (y > hydrostatic.H))
    assert lid["total"][1] == pytest.approx(hydrostatic.P_TOP * width, rel=1e-2)
    # At rest the viscous part is the residue of the settled flow: below 1e-6 of the floor's.
    assert np.all(np.abs(floor["viscous"]) < 1e-6 * abs(floor["total"][1]))


def test_all_walls_together_carry_the_weight(tank):
    """At rest the walls hold the fluid up: their force is its weight M g, mass from the particles."""
    walls = tank.force_on_walls(tank.kind == KIND_CODES["wall"])
    weight = tank.fluid_mass_by_phase().sum() * hydrostatic.G
    # Measured to 4e-6, in x and y: the column's residual accelerations after 2 s of settling.
    assert walls["total"][1] == pytest.approx(-weight, rel=3e-5)
    assert abs(walls["total"][0]) < 3e-5 * weight


def test_the_wall_shear_carries_the_body_force_of_a_steady_channel():
    sim = Simulation(poiseuille.build_scene(10), threads=1)
    sim.advance_to(2.0)  # 2 s: the slowest start-up mode has decayed to e^-20 (poiseuille.TIMES)
    f = sim.force_on_walls(sim.kind == KIND_CODES["wall"])
    drive = sim.fluid_mass_by_phase().sum() * channel.F_BODY
    # Measured 0.14 % below M F: the fluid's mean acceleration is not quite zero at n = 10.
    assert f["viscous"][0] == pytest.approx(drive, rel=5e-3)
    assert abs(f["pressure"][0]) < 1e-5 * drive  # a uniform channel: no pressure drag


def test_the_body_is_checked(tank):
    with pytest.raises(ValueError, match="shape"):
        tank.force_on_walls(np.ones(3, dtype=bool))
    with pytest.raises(ValueError, match="not wall particles"):
        tank.force_on_walls(tank.kind == KIND_CODES["fluid"])


def test_the_difference_pair_pressure_is_refused():
    """With p_b - p_a the fluid's own pairs do not cancel: the wall pairs' reaction is no force on a body."""
    scene = hydrostatic.build_scene(10)
    scene = dataclasses.replace(scene, numerics=dataclasses.replace(scene.numerics, pressure_gradient="difference"))
    sim = Simulation(scene, threads=1)
    with pytest.raises(ValueError, match="pressure_gradient"):
        sim.force_on_walls(sim.kind == KIND_CODES["wall"])


def test_the_recirculation_length_is_where_the_wake_turns():
    """On a made-up wake u = (x - x_r)(x + 1), negative up to x_r, the crossing is found between
    samples to the interpolation's accuracy."""
    x_rear = cylinder.CENTRE[0] + 0.5 * cylinder.D
    line = cylinder.axis_points(cylinder.D / 10)
    x = line[:, 0]
    x_r = x_rear + 0.0847
    u = (x - x_r) * (x + 1.0)
    assert cylinder.recirculation_length(x, u) == pytest.approx(0.0847, abs=1e-6)
    assert cylinder.recirculation_length(x, np.abs(u)) == 0.0  # no reversed flow: no bubble


def test_the_bubbles_error_bar_is_the_spread_of_the_bubble_itself():
    """The standard error `cylinder` gives its bubble, checked against the spread it claims to
    be: 2000 made-up runs of a wake u = 0.5 (x - x_r) (1/s, the slope measured at N = 10-20),
    each of five batches whose mean u is offset by its own N(0, 2 mm/s) (the batches' measured
    wander at the crossing) plus 0.5 mm/s of noise at every point. The RMS of the estimated errors
    must match the standard deviation of the bubbles across the runs: each is known to 1.6 % from
    2000 runs, so to 5 % (measured 2.6 % apart, both within 2 % of 2 mm/s / sqrt(5) / 0.5);
    a wake with no reversed flow (the control) has no bubble and no error."""
    rng = np.random.default_rng(2026)
    line = cylinder.axis_points(cylinder.D / 10)
    x = line[:, 0]
    x_r = cylinder.CENTRE[0] + 0.5 * cylinder.D + 0.0847
    true = 0.5 * (x - x_r)
    bubbles, errors = [], []
    for _ in range(2000):
        batches = true + rng.normal(0.0, 2e-3, (5, 1)) + rng.normal(0.0, 5e-4, (5, x.size))
        la, error = cylinder.recirculation_length_with_error(x, batches, cylinder.D / 10)
        bubbles.append(la)
        errors.append(error)
    assert np.mean(bubbles) == pytest.approx(0.0847, abs=2e-4)
    assert np.sqrt(np.mean(np.square(errors))) == pytest.approx(np.std(bubbles), rel=0.05)
    la, error = cylinder.recirculation_length_with_error(x, np.abs(true) + np.zeros((5, 1)), cylinder.D / 10)
    assert la == 0.0 and np.isnan(error)


def test_the_confined_cylinder_drag_at_a_coarse_resolution():
    """Schaefer & Turek's 2D-1 at 8 particles across D, 4 s (the ramp and 3 s of flow)."""
    r = cylinder.run(n=8, threads=1, t_end=4.0)
    cd = r.extra["drag_coefficient"]
    # Measured 5.582 with the case's transport velocity and no background pressure, with a
    # standard error of 0.080 (1.4 %) from the particles' acoustic noise; at N = 10-20 over 6 s
    # C_D is 1.0-1.2 % high (README: the confined cylinder). The tolerance is that offset plus
    # two standard errors. (A quarter of rho U_m^2, the default before: 5.687, +1.9 %.)
    assert cd == pytest.approx(cylinder.CD_REFERENCE, rel=0.04)
    # Most of the drag at Re = 20 is pressure drag (the benchmark's own split is not quoted;
    # measured 65 % here at n = 10-20): both parts must be there.
    assert 0.5 < r.extra["drag_coefficient_pressure_part"] / cd < 0.8


def test_the_transport_velocity_stress_of_the_wall_pairs_is_part_of_the_force():
    """With the transport velocity the wall pairs also carry the stress term's share (fluid a
    gains (1/2)(V_a^2 + V_b^2) A_a . grad W_ab, A_a = rho_a u_a (x) (dt/2) a_b,a): evaluated here
    from the formula, in NumPy over every fluid-wall pair, with the a_b the step's pass read.
    A jittered, moving channel makes the push, and so the term, large."""
    scene = poiseuille.build_scene(10)
    scene = dataclasses.replace(scene, numerics=dataclasses.replace(scene.numerics, transport_velocity=1.0))
    rng = np.random.default_rng(3)
    fluid0 = scene.kind == KIND_CODES["fluid"]
    pos = scene.positions.copy()
    pos[fluid0] += rng.normal(0.0, 0.1 * scene.dx, (fluid0.sum(), 2))
    vel = np.where(fluid0[:, None], rng.normal(0.0, 0.01, pos.shape) + [0.02, 0.0], 0.0)
    sim = Simulation(dataclasses.replace(scene, positions=pos, velocities=vel), threads=1)
    sim.step()
    push = dict(zip(sim.ids, np.array(sim._solver.transport_acc)))
    t_before = sim.time
    sim.step()
    dt = sim.time - t_before  # the drift's step, which the pass's u~ - u = (dt/2) a_b used
    walls = sim.kind == KIND_CODES["wall"]
    f = sim.force_on_walls(walls)

    h = scene.dx * scene.numerics.support_over_dx / 3.0
    a_idx, b_idx = np.nonzero(sim.fluid)[0], np.nonzero(walls)[0]
    d = sim.positions[a_idx, None, :] - sim.positions[None, b_idx, :]
    length = scene.domain_hi[0] - scene.domain_lo[0]
    d[..., 0] -= length * np.round(d[..., 0] / length)  # periodic in x
    r = np.hypot(d[..., 0], d[..., 1])
    q = r / h
    bracket = sum(c * np.maximum(e - q, 0.0) ** 4 for e, c in ((3, 1), (2, -6), (1, 15)))
    dW_r = -5.0 * 7.0 / (478.0 * np.pi * h**3) * bracket / np.where(r > 0, r, 1.0)
    V = sim.volume
    w = 0.5 * (V[a_idx, None] ** 2 + V[None, b_idx] ** 2) * dW_r
    drift = 0.5 * dt * np.array([push[i] for i in sim.ids[a_idx]])
    drift_dot_d = np.einsum("ak,abk->ab", drift, d)
    rho_u = sim.density[a_idx, None] * sim.velocities[a_idx]
    expected = -np.einsum("ab,ab,ak->k", w, drift_dot_d, rho_u)
    # Round-off of a few hundred pair terms of either sign (measured 4e-16 of the largest part).
    # Two steps after the start the term is 2.3e-4 of the viscous force (on the cylinder, after
    # seconds of flow, 10 % of the drag), far above that round-off: the check can fail.
    assert f["transport"] == pytest.approx(expected, rel=1e-9, abs=1e-12 * np.abs(expected).max())
    assert np.abs(expected).max() > 1e-5 * np.abs(f["viscous"]).max()
    assert f["total"] == pytest.approx(f["pressure"] + f["viscous"] + f["transport"])
