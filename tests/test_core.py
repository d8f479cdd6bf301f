"""The compiled core through its Python wrapper: neighbours, views, determinism, blow-ups."""

import dataclasses

import numpy as np
import pytest

from sphstudy import _core
from sphstudy.cases import poiseuille, taylor_green
from sphstudy.config import KIND_CODES, Numerics
from sphstudy.simulation import NumericalBlowUp, Simulation


def brute_force_pairs(pos, radius, lengths):
    d = pos[:, None, :] - pos[None, :, :]
    for axis, L in enumerate(lengths):
        if L is not None:
            d[..., axis] -= L * np.round(d[..., axis] / L)
    r2 = np.sum(d * d, axis=-1)
    np.fill_diagonal(r2, np.inf)
    return [set(np.nonzero(row < radius * radius)[0]) for row in r2]


def quintic_w(r, support):
    """The 2D quintic spline (Morris, Fox & Zhu 1997) in NumPy, h = support / 3, written from the
    formula, not from the core: W = 7 / (478 pi h^2) [(3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5]_+."""
    h = support / 3.0
    q = np.asarray(r) / h
    term = lambda edge: np.clip(edge - q, 0.0, None) ** 5  # noqa: E731
    return 7.0 / (478.0 * np.pi * h * h) * (term(3.0) - 6.0 * term(2.0) + 15.0 * term(1.0))


def brute_force_density(sim):
    """rho_a = m_a sum_b W(|x_a - x_b|) over every particle b, a itself included (Eq. 5), with
    the minimum image on periodic axes: all n^2 pairs, no neighbour list."""
    pos = np.array(sim.positions)
    lo, hi = np.array(sim.scene.domain_lo), np.array(sim.scene.domain_hi)
    d = pos[:, None, :] - pos[None, :, :]
    for axis in range(2):
        if sim.scene.periodic[axis]:
            length = hi[axis] - lo[axis]
            d[..., axis] -= length * np.round(d[..., axis] / length)
    support = sim.scene.numerics.support_over_dx * sim.scene.dx
    return np.array(sim.mass) * quintic_w(np.hypot(d[..., 0], d[..., 1]), support).sum(axis=1)


def test_summation_density_matches_a_brute_force_sum_over_all_pairs():
    # A jittered lattice, so that the density varies (0.25 % rms) and every pair distance differs;
    # after a few steps (with reordering) as well as at the start.
    scene = taylor_green.build_scene(16, Numerics(reorder_interval=1))
    assert scene.numerics.kernel == "quintic"
    rng = np.random.default_rng(3)
    lo, hi = np.array(scene.domain_lo), np.array(scene.domain_hi)
    pos = lo + np.mod(scene.positions + 0.3 * scene.dx * rng.uniform(-1, 1, scene.positions.shape) - lo, hi - lo)
    sim = Simulation(dataclasses.replace(scene, positions=pos))
    assert np.std(sim.density) / np.mean(sim.density) > 1e-3
    for steps in (0, 3):
        if steps:
            sim.step(steps)
        # Measured 9e-16: sums of ~30 terms in another order; a kernel or support 1e-6 off fails.
        np.testing.assert_allclose(sim.density, brute_force_density(sim), rtol=1e-13, atol=0)


@pytest.mark.parametrize("periodic", [(True, True), (True, False)])
def test_neighbour_lists_match_brute_force(periodic):
    scene = poiseuille.build_scene(8) if periodic == (True, False) else taylor_green.build_scene(16)
    rng = np.random.default_rng(3)
    jitter = 0.3 * scene.dx * rng.uniform(-1, 1, scene.positions.shape)
    lo, hi = np.array(scene.domain_lo), np.array(scene.domain_hi)
    pos = np.clip(scene.positions + jitter, lo, hi - 1e-12)
    sim = Simulation(dataclasses.replace(scene, positions=pos))
    lengths = [hi[d] - lo[d] if scene.periodic[d] else None for d in range(2)]
    expected = brute_force_pairs(np.array(sim.positions), sim._solver.list_radius, lengths)
    # A wall particle lists only its fluid-like neighbours (the walls pass reads no other).
    wall = np.isin(sim.kind, (KIND_CODES["wall"], KIND_CODES["slip_wall"]))
    assert wall.any() == (periodic == (True, False))
    for i in range(sim.n_particles):
        want = {j for j in expected[i] if not wall[j]} if wall[i] else expected[i]
        assert set(sim._solver.neighbors_of(i)) == want, f"particle {i}"


def test_fields_are_views_not_copies():
    sim = Simulation(taylor_green.build_scene(12))
    a, b = sim.positions, sim.positions
    assert np.shares_memory(a, b)
    assert a.base is not None
    before = float(sim.velocities[5, 0])
    sim.velocities[5, 0] = before + 1.0  # a write through the view reaches the solver
    assert sim._solver.vel[5, 0] == before + 1.0


def test_view_keeps_solver_alive():
    view = Simulation(taylor_green.build_scene(12)).density
    assert np.all(view > 0)  # the solver behind it is still there


def test_inputs_are_strict_about_dtype():
    solver = _core.Solver(_core.SolverParams(), [_core.Phase(1000.0, 10.0, 7.0, 1e-3)])
    n = 3
    f64 = lambda *s: np.zeros(s)  # noqa: E731
    i32 = np.zeros(n, np.int32)
    with pytest.raises(TypeError):
        solver.add_particles(np.zeros((n, 2), np.float32), f64(n, 2), f64(n), f64(n), i32, i32, f64(n, 2))
    with pytest.raises(ValueError, match="vel must have shape"):
        solver.add_particles(f64(n, 2), f64(n + 1, 2), f64(n), f64(n), i32, i32, f64(n, 2))


def test_results_do_not_depend_on_thread_count():
    scene = taylor_green.build_scene(20, Numerics(shifting=taylor_green.SHIFTING))
    runs = []
    for threads in (1, 2):
        sim = Simulation(scene, threads=threads)
        sim.step(60)
        order = np.argsort(sim.ids)
        runs.append((np.array(sim.positions)[order], np.array(sim.velocities)[order]))
    # Every pass gathers over a neighbour list built in a fixed order: same sums, same bits.
    np.testing.assert_allclose(runs[0][0], runs[1][0], rtol=0, atol=1e-13)
    np.testing.assert_allclose(runs[0][1], runs[1][1], rtol=0, atol=1e-13)


def test_reordering_keeps_particle_identity():
    scene = taylor_green.build_scene(16, Numerics(reorder_interval=1))
    sim = Simulation(scene)
    sim.step(3)
    ids = np.array(sim.ids)
    assert sorted(ids) == list(range(scene.n_particles))
    # Masses were set from each particle's target density: they follow their particle.
    rho_target = scene.density[ids]
    # Each particle's density from its own (reordered) mass and the reordered positions: a mass
    # left behind by the reordering would put a neighbour's mass into m_a sum_b W_ab.
    np.testing.assert_allclose(sim.density, brute_force_density(sim), rtol=1e-13, atol=0)
    assert np.corrcoef(sim.mass, rho_target)[0, 1] > 0.99


def test_nan_stops_the_run_naming_step_particle_and_field():
    sim = Simulation(taylor_green.build_scene(12))
    sim.velocities[7, 1] = np.nan
    with pytest.raises(NumericalBlowUp, match=r"step 1, .*particle \d+ \(id \d+\).*field '(velocity|acceleration|position)'"):
        sim.step()


def test_exploding_speed_stops_the_run():
    scene = taylor_green.build_scene(12)
    sim = Simulation(dataclasses.replace(scene, numerics=Numerics(max_speed=2.0)))
    sim.velocities[3] = (5.0, 0.0)
    with pytest.raises(NumericalBlowUp, match="exceeds the blow-up limit 2 m/s"):
        sim.step()


def test_particle_leaving_a_closed_domain_is_reported():
    scene = poiseuille.build_scene(8)
    sim = Simulation(scene)
    fluid = np.nonzero(sim.fluid)[0]
    sim.velocities[fluid[0]] = (0.0, 1e3)  # reaches beyond the top wall within one step
    with pytest.raises(NumericalBlowUp, match="left the domain"):
        sim.step()


def test_time_step_limits_are_reported():
    sim = Simulation(poiseuille.build_scene(10))
    limits = sim.dt_limits
    assert limits["binding"] in ("acoustic", "viscous", "force")
    assert sim.dt == pytest.approx(min(limits["acoustic"], limits["viscous"], limits["force"]))


def test_advance_to_lands_on_the_requested_time():
    sim = Simulation(poiseuille.build_scene(8))
    sim.advance_to(0.0123)
    assert sim.time == pytest.approx(0.0123, rel=1e-12)


def test_particles_can_be_added_and_removed_between_steps():
    scene = taylor_green.build_scene(16)
    sim = Simulation(scene)
    n0 = sim.n_particles
    sim.reserve(n0 + 100)
    buffer_before = sim.positions.__array_interface__["data"][0]
    sim.step(2)
    # An inflow adds a row; no reallocation within the reserved capacity.
    row = np.column_stack([np.linspace(0.01, 0.99, 16), np.full(16, 0.5 / 16)])
    sim.add_particles(row, (0.0, 0.0), phase=0, kind=0)
    assert sim.n_particles == n0 + 16
    assert sim.positions.__array_interface__["data"][0] == buffer_before
    assert sorted(sim.ids)[-1] == n0 + 15  # new particles get fresh ids
    sim.step(2)
    # An outflow removes particles; the survivors keep their ids and fields.
    remove = np.asarray(sim.positions[:, 0]) > 0.9
    keep_ids = set(np.asarray(sim.ids)[~remove])
    keep_speed = dict(zip(np.asarray(sim.ids)[~remove], np.hypot(*np.asarray(sim.velocities)[~remove].T)))
    sim.remove_particles(remove)
    assert sim.n_particles == n0 + 16 - int(remove.sum())
    assert set(sim.ids) == keep_ids
    assert all(np.hypot(*v) == keep_speed[i] for i, v in zip(sim.ids, np.asarray(sim.velocities)))
    sim.step(2)  # the solver rebuilds its lists and state for the new set
    assert np.all(np.isfinite(sim.density))


def test_removing_with_a_wrong_mask_is_refused():
    sim = Simulation(taylor_green.build_scene(12))
    with pytest.raises(ValueError, match="mask must have shape"):
        sim.remove_particles(np.zeros(3, bool))
