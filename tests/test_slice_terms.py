"""The 3D terms of a 2D slice: hoop curvature (Eq. 10) and cylindrical viscosity (Eqs. 11-12)."""

import dataclasses

import pytest

from sphstudy.cases import hagen_poiseuille, jet_slice, rayleigh_plateau, taylor_green
from sphstudy.config import SliceTerms
from sphstudy.eos import tait_density
from sphstudy.simulation import Simulation


def test_terms_are_off_by_default_and_hoop_needs_surface_tension():
    scene = taylor_green.build_scene(12)
    assert scene.slice_terms == SliceTerms()
    with pytest.raises(ValueError, match="needs surface tension"):
        dataclasses.replace(scene, slice_terms=SliceTerms(hoop="paper"))
    with pytest.raises(ValueError, match="SliceTerms.hoop = 'round' is unknown"):
        SliceTerms(hoop="round")


def test_cylindrical_viscosity_leaves_a_flow_without_radial_shear_alone():
    # A uniform stream has du/dy = 0 and v = 0: the correction must add nothing to it.
    scene = taylor_green.build_scene(16)
    still = dataclasses.replace(scene, velocities=scene.velocities * 0 + (1.0, 0.0), density=scene.density * 0 + 1.0,
                                slice_terms=SliceTerms(cylindrical_viscosity=True, axis_y=0.5))
    sim = Simulation(still)
    assert abs(sim.accelerations).max() < 1e-9


def test_hagen_poiseuille_needs_the_cylindrical_correction():
    r = hagen_poiseuille.run(20)
    # 10 particles across the radius: corrected 1.9 % (h = 0.5 dx), the planar channel 0.9 %;
    # the corrected run compared with the planar solution would be 50 % off, and vice versa.
    assert r.error < 0.03
    assert r.extra["error_planar_without_correction"] < 0.02
    assert r.extra["error_with_paper_damping_h_3dx"] > r.error  # the paper's eps_y band costs accuracy


def test_jet_laplace_hoop_term_gives_the_cylinder_pressure():
    r = jet_slice.run_jet(10)
    # With the hoop term dp = 1.063 sigma / R.  (Its "off" run starts at dp = 0 with nothing to
    # drive it, so it cannot fail: the control below replaces it.)
    # Why (issue 14): the jump is sigma / R times the integral of delta R / |y| across the
    # interface, measured from the solver's own delta: 1.0625 against dp = 1.0631 at n = 10.
    # The delta integrates to 1 (a step of the colour: exact), and its centroid lies 0.57 dx
    # inside R, where the paper's 1 / |y| is 1 / (R - 0.57 dx): 1.061 / R at n = 10. Before the
    # second liquid row kept its share of the delta, the integral was 0.926.
    assert r.extra["dp_paper_over_laplace"] == pytest.approx(r.extra["delta_integral_R_over_y"], abs=0.003)
    assert r.extra["delta_integral"] == pytest.approx(1.0, abs=0.003)
    assert r.extra["delta_centroid_depth_over_dx"] == pytest.approx(0.57, abs=0.03)
    assert r.extra["dp_paper_over_laplace"] == pytest.approx(1 / (1 - 0.57 / 10), abs=0.005)


def test_jet_laplace_error_falls_with_resolution():
    # The one error left is of first order (1 / |y| sampled 0.57 dx inside R): it halves when
    # n doubles. Measured dp / (sigma / R) 1.078 at n = 8, 1.038 at n = 16 (issue 14: before
    # the delta's fix the error grew, 2.5 % at n = 10 to 5.1 % at n = 20).
    def error(n):
        scene = jet_slice.column_scene(n, "paper")
        sim = jet_slice.settle(scene, jet_slice.RADIUS, 1)
        exact = scene.phases[0].sigma / jet_slice.RADIUS
        return jet_slice.column_jump(sim, scene.slice_terms.axis_y, jet_slice.RADIUS) / exact - 1

    coarse, fine = error(8), error(16)
    assert 0 < fine < 0.6 * coarse


def test_jet_column_started_at_the_gas_pressure_produces_the_jump():
    # The liquid starts at the gas pressure (its density rho0 at p_back, dp = 0): the hoop term
    # must build sigma / R, not keep it.  Measured at n = 6 after 2 viscous times: 1.091 sigma / R,
    # against 1 / (1 - 0.57 / 6) = 1.105 for a delta 0.57 dx inside R (the width oscillation has
    # died out by 2).  The bound allows twice that deviation; the start is 100 % away from it.
    scene = jet_slice.column_scene(6, "paper", start="gas")
    liquid = scene.phases[0]
    assert scene.density[scene.phase == 0] == pytest.approx(liquid.rho0, rel=1e-12)
    sim = jet_slice.settle(scene, jet_slice.RADIUS, 1, 2.0)
    dp = jet_slice.column_jump(sim, scene.slice_terms.axis_y, jet_slice.RADIUS) / (liquid.sigma / jet_slice.RADIUS)
    assert dp == pytest.approx(1 / (1 - 0.57 / 6), abs=0.03)


def test_laplace_droplet_started_at_the_gas_pressure_produces_the_jump():
    # Measured at n = 8 after one viscous time (the droplet is overdamped, Oh = 5): 1.038 sigma / R
    # from dp = 0, 1.028 when started at the answer (both above it by the first-order error of
    # the delta's band inside R); the gas start must reach the answer start's value.
    from sphstudy.cases import droplet, laplace

    scene = droplet.droplet_scene("laplace", 8, at_laplace=False)
    assert scene.density[scene.phase == 0] == pytest.approx(scene.phases[0].rho0, rel=1e-12)
    r = laplace.run_one(8, droplet.RADIUS, threads=1, start="gas")
    kept = laplace.run_one(8, droplet.RADIUS, threads=1, start="answer")
    assert r["pressure_jump_pa"] / r["laplace_pa"] == pytest.approx(kept["pressure_jump_pa"] / kept["laplace_pa"], abs=0.02)
    assert 0 < kept["pressure_jump_pa"] / kept["laplace_pa"] - 1 < 0.06


def hoop_off_control(hoop: str = "off", n: int = 10) -> tuple[float, float]:
    """A liquid column started with the cylinder's jump sigma / R in its density, run for one
    viscous time with the given hoop form: (dp at the start, dp at the end) / (sigma / R)."""
    scene = jet_slice.column_scene(n, hoop)
    liquid, radius = scene.phases[0], jet_slice.RADIUS
    laplace = liquid.sigma / radius
    density = scene.density.copy()
    density[scene.phase == 0] = tait_density(scene.p_back + laplace, liquid.rho0, liquid.c, liquid.gamma,
                                             scene.p_back)
    sim = Simulation(dataclasses.replace(scene, density=density))
    start = jet_slice.column_jump(sim, scene.slice_terms.axis_y, radius) / laplace
    sim.advance_to(jet_slice.VISCOUS_TIMES * radius**2 * liquid.rho0 / liquid.mu)
    return start, jet_slice.column_jump(sim, scene.slice_terms.axis_y, radius) / laplace


def test_without_the_hoop_term_the_cylinder_jump_relaxes_away():
    # The control starts where the hoop term holds the column (dp = sigma / R) and must lose it:
    # the slice's interfaces are flat, nothing balances the jump.  Measured after one viscous time
    # (the time the hoop-term run settles for): 1.0 -> -0.023 sigma / R (through -0.23 at 0.3 of
    # it: a damped oscillation of the column's width).  With the hoop term kept on, the same start
    # ends at 1.063, which the bound rejects.
    start, end = hoop_off_control("off")
    assert start == pytest.approx(1.0, abs=1e-6)
    assert abs(end) < 0.05


def test_axis_droplet_consistent_hoop_gives_the_sphere_pressure():
    dp, exact, _ = jet_slice.droplet_jump(10, "consistent", 1.0)
    # Measured +5.1 %: both curvatures are taken 0.57 dx inside R, 1 / (1 - 0.057) = +6 %. (It was
    # -0.03 % while the delta's 7.4 % deficit cancelled that: issue 14.)
    assert 0 < dp / exact - 1 < 0.08
    dp_paper, _, _ = jet_slice.droplet_jump(10, "paper", 3.0)
    assert dp_paper / exact > 1.1  # the paper's sigma / |y| overestimates it (measured +18 %)


def test_rayleigh_plateau_grows_only_with_the_hoop_term():
    jet = rayleigh_plateau.growth(7, 0.7, "paper", samples=10)
    # The control runs over the jet's own window (to where its amplitude passed MAX_AMPLITUDE):
    # the question is whether the sheet grows while the jet does.
    sheet = rayleigh_plateau.growth(7, 0.7, "off", samples=10, t_end=jet["t_end_s"])
    # ka = 0.7, 10 samples, with the hoop term: measured 0.975, 0.976 and 1.12 x Rayleigh's
    # inviscid rate at n = 6, 7, 8. The bound allows that 12 % scatter between resolutions around
    # n = 7's 0.976.  The sheet without the term shrinks from its start (it oscillates; max over
    # start 1.00, measured over its full 2.5 e-foldings too).
    assert 0.86 < jet["rate_1_s"] / jet["rayleigh_1_s"] < 1.1
    assert jet["amplitude_end"] > 2 * jet["amplitude_start"]
    assert sheet["amplitude_max_over_start"] < 1.1
