"""Two-phase flow at density ratio 1000 with surface tension."""

import dataclasses

import numpy as np
import pytest

from sphstudy.cases import droplet, laplace, layered_couette, shear_layer_stress, taylor_green
from sphstudy.simulation import Simulation


def test_single_phase_scene_builds_no_interface():
    sim = Simulation(taylor_green.build_scene(12))
    sim.step(2)
    assert sim.interface_particles.size == 0
    assert sim.interface_normals.size == 0  # nothing allocated when surface tension is off


def test_interface_is_found_and_normals_point_into_the_liquid():
    sim = Simulation(droplet.droplet_scene("laplace", 10))
    idx = sim.interface_particles
    centre = droplet.centre_of(sim)
    rel = sim.positions[idx] - centre
    r = np.hypot(rel[:, 0], rel[:, 1]) / droplet.RADIUS
    support = sim._solver.support / droplet.RADIUS
    # Every flagged particle lies within one support of the interface, and every particle
    # that close to it (away from lattice corners) is flagged.
    assert np.all(np.abs(r - 1) < support + 0.05)
    n = sim.interface_normals[idx]
    has = np.hypot(n[:, 0], n[:, 1]) > 0
    cosine = -(n[has, 0] * rel[has, 0] + n[has, 1] * rel[has, 1]) / np.hypot(rel[has, 0], rel[has, 1])
    assert np.mean(cosine) > 0.98  # n = -r^: mean angle error under 11 degrees on a lattice circle
    # The surface delta integrates to one across the interface: sum V delta = perimeter.
    # Measured 0.988 at R = 10 dx (1.007 at 20 dx); 0.946 when the second liquid row's share was
    # dropped with its normal (issue 14), which this bound rejects.
    perimeter = 2 * np.pi * droplet.RADIUS
    assert np.sum(sim.volume[idx] * n[:, 2]) / perimeter == pytest.approx(1.0, abs=0.025)


def test_laplace_pressure_jump_two_radii():
    r = laplace.run(10)
    # Measured +3.6 % (R = 10 dx) and +8.2 % (R = 5 dx, same dx): the delta lies on the liquid
    # side, 0.57 dx inside R, where the curvature is 1 / (R - 0.57 dx), an error of first order
    # in dx / R (+1.9 % at 20 dx, +1.6 % at 40 dx: results/accuracy/validate_surface_tension.jsonl).
    # With one smoothing pass of the normals instead of four: +6.1 % and +9.7 %; without surface
    # tension the error is 100 %.
    runs = {run["n"]: run["pressure_jump_pa"] / run["laplace_pa"] - 1 for run in r.extra["runs"]}
    assert 0 < runs[10] < 0.05
    assert 0 < runs[5] < 0.11  # 5 particles across: a coarse check of the 1/R law
    assert r.extra["spurious_velocity_over_sigma_mu"] < 0.08  # measured 0.038


def test_laplace_error_falls_with_resolution():
    # A first-order error (the delta's band inside R) halves when R / dx doubles: measured
    # +3.6 % at R = 10 dx, +1.9 % at 20 dx. With one normal-smoothing pass it did not fall
    # (+6.1 %, +5.7 %): the lattice's normal noise, correlated with the delta, biases the
    # curvature by an amount that grows with resolution.
    coarse, fine = (laplace.run_one(n, droplet.RADIUS, threads=1) for n in (10, 20))
    assert fine["error"] < 0.65 * coarse["error"]


def test_layered_couette():
    r = layered_couette.run(10)
    # Harmonic inter-particle viscosity and Morris's operator: measured 0.79 % (N = 10) and
    # 0.46 % (N = 20); the paper's density-weighted mean gives 7-15 %, which this bound rejects.
    assert r.error < 0.015
    assert r.extra["max_v_over_U"] < 1e-3


def test_shear_layer_survives_20000_steps():
    r = shear_layer_stress.stress(n=4, steps=20_000)
    assert r["stable"], r["reason"]
    assert r["steps"] == 20_000
    assert r["energy_max_over_initial"] <= 1.0 + 1e-3  # unforced and periodic: no energy source
    assert r["trapped_gas_particles"] == 0


def total_momentum(sim) -> np.ndarray:
    """sum m u over the fluid, summed in id order (reordering cannot change the last bit)."""
    order = np.argsort(sim.ids)
    return (np.asarray(sim.mass)[order, None] * np.asarray(sim.velocities)[order]).sum(axis=0)


def test_shear_layer_keeps_its_momentum():
    # Periodic and unforced, without surface tension: the pressure and viscous pair forces are
    # antisymmetric (F_ab = -F_ba), so sum m u cannot change but by round-off.  (This replaces a
    # check that the sum of constant particle masses stays constant, which could not fail.)
    # Measured after 5000 steps: 9.1e-18 of M U_gas in x, 1.2e-19 in y.  A body force of only
    # 1e-3 m/s^2 over these 15 us drifts y by 1.5e-10 and fails the bound.
    scene = shear_layer_stress.build_scene(4)
    liquid, gas = scene.phases
    scene = dataclasses.replace(scene, phases=(dataclasses.replace(liquid, sigma=0.0), gas))
    sim = Simulation(scene, threads=1)
    start = total_momentum(sim)
    scale = float(np.sum(sim.mass)) * shear_layer_stress.U_GAS
    sim.step(5000)
    drift = np.abs(total_momentum(sim) - start) / scale
    assert np.all(drift < 1e-15), drift


def test_shear_layer_with_surface_tension_keeps_its_momentum_nearly():
    # The surface-tension force (Adami's continuum surface force) acts per particle, not per
    # pair, so it conserves momentum only as far as the net force on a closed (here periodic,
    # flat) interface vanishes discretely.  Measured after 5000 steps: 2.6e-8 of M U_gas in x
    # (7.5e-14 while the liquid's second row had no delta; 4.1e-8 with one smoothing pass of
    # the normals), 2e-18 in y, where the two interfaces mirror each other.
    sim = Simulation(shear_layer_stress.build_scene(4), threads=1)
    start = total_momentum(sim)
    scale = float(np.sum(sim.mass)) * shear_layer_stress.U_GAS
    sim.step(5000)
    drift = np.abs(total_momentum(sim) - start) / scale
    assert drift[0] < 5e-8 and drift[1] < 1e-16, drift


def test_stability_map_reports_each_run():
    rows = shear_layer_stress.stability_map(multipliers=(1.0,), ratios=(10.0,), n=4, steps=50)
    assert len(rows) == 1 and rows[0]["stable"] and rows[0]["density_ratio"] == pytest.approx(10.0)


def test_stability_map_finds_its_edge():
    # n = 4, 300 steps, rho_l/rho_g = 1000, the paper's plain interface pressure: stable at the
    # defaults, blown up at 8 x them (measured: step 30, a particle at 3x10 of the speed limit);
    # the weighted pressure survives 8 x.  Above the first failure nothing is run.
    rows = shear_layer_stress.stability_map(multipliers=(1.0, 8.0, 16.0), ratios=(1000.0,), n=4, steps=300,
                                            threads=1, interface_pressures=("sum", "density_weighted"))
    by = {(r["interface_pressure"], r["multiplier"]): r for r in rows}
    assert by[("sum", 1.0)]["stable"] and not by[("sum", 8.0)]["stable"]
    assert by[("sum", 16.0)]["stable"] is None and by[("sum", 16.0)]["steps"] == 0  # not run
    assert by[("density_weighted", 8.0)]["stable"]
    edges = {e["interface_pressure"]: e for e in shear_layer_stress.edges(rows)}
    assert (edges["sum"]["last_stable"], edges["sum"]["first_unstable"]) == (1.0, 8.0)


def test_stability_map_factors_are_not_clamped_and_out_of_range_is_refused():
    # Before issue 14 every factor was clamped at 2, so multipliers above 8 silently ran at 8.
    assert shear_layer_stress.scaled_numerics(16.0).cfl_acoustic == pytest.approx(4.0)
    assert shear_layer_stress.scaled_numerics(40.0).cfl_force == pytest.approx(10.0)
    with pytest.raises(ValueError, match=r"multiplier = 41 is out of range: allowed \(0, 40\]"):
        shear_layer_stress.scaled_numerics(41.0)


def test_stress_table_marks_the_edge():
    from sphstudy.cli import stress_table

    def row(m, ratio, stable):
        return {"multiplier": m, "density_ratio": ratio, "interface_pressure": "sum", "stable": stable,
                "reason": "" if stable else "step 9, t = 1 s: particle 3: field 'velocity' |u| = 1e9", "steps": 9,
                "dt_binding": "acoustic"}

    rows = [row(1.0, 10.0, True), row(2.0, 10.0, True), row(4.0, 10.0, False), row(1.0, 100.0, True),
            row(2.0, 100.0, False), row(4.0, 100.0, None)]
    text = stress_table(rows)
    assert "| 2 (C_acoustic = 0.5) | **stable (acoustic), last stable** | **unstable at step 9:" in text
    assert "| 4 (C_acoustic = 1) | **unstable at step 9:" in text and "(not run)" in text
