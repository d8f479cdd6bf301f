"""Open boundaries for the gas (issue 12): the non-reflecting, bidirectional outlet, the inflow
ramp and the named schemes."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sphstudy import Simulation
from sphstudy.atomizer import build_atomizer_scene
from sphstudy.atomizer.schemes import SCHEMES, Scheme, ramp_factor
from sphstudy.cases import outlet_reflection
from sphstudy.cli import main
from sphstudy.config import KIND_CODES


@pytest.fixture(scope="module")
def reflections():
    """Signed reflection coefficients of both outlets at n = 5 (pulse width / dx)."""
    out = {}
    for outlet in outlet_reflection.OUTLETS:
        sim = Simulation(outlet_reflection.build_scene(5, outlet), threads=2)
        out[outlet] = outlet_reflection.reflection(*outlet_reflection.probe_history(sim))
    return out


def test_characteristic_outlet_lets_a_sound_pulse_out(reflections):
    # Linear acoustics: the outgoing characteristic leaves, R = 0. Measured |R| = 0.061, 0.029,
    # 0.022 at n = 5, 10, 20 (`sphstudy validate outlet_reflection --n N`); the issue asks for
    # below 0.1, which at n = 5 is 1.6x the measurement.
    peak, r = reflections["characteristic"]
    assert abs(r) < 0.1, r
    # The pulse that reached the probe is the one that was launched (0.5 % viscous and
    # numerical loss over 6 pulse widths at n = 5: 662 Pa of 696 Pa, measured).
    assert peak == pytest.approx(outlet_reflection.AMPLITUDE, rel=0.08)


def test_constant_pressure_outlet_reflects_the_same_pulse(reflections):
    # The control: the same pulse against the paper's outlet comes back almost whole (its
    # frozen buffer does not yield, so it acts as a closed end: R = +0.85 at n = 5, +0.98 at
    # n = 10, +1.00 at n = 20, measured), which shows that the probe does see reflections.
    _, r = reflections["pressure"]
    assert r > 0.7, r


def test_buffer_particles_moving_inwards_become_fluid_again():
    # The outlet is bidirectional: an outflow particle found back across the outlet plane at a
    # list rebuild is fluid again, and its mass is taken off what has left.
    scene = outlet_reflection.build_scene(5, "characteristic")
    sim = Simulation(scene, threads=2)
    x_out = outlet_reflection.SLAB * outlet_reflection.PULSE_WIDTH
    first_row = np.flatnonzero((sim.kind == KIND_CODES["outflow"]) & (sim.positions[:, 0] < x_out + scene.dx))
    ids = sim.ids[first_row].copy()
    sim.positions[first_row, 0] = x_out - 0.1 * scene.dx
    n_fluid = int(sim.fluid.sum())
    sim._solver.particles_changed()  # positions edited by hand: rebuild the lists next step
    sim.step(1)
    back = np.isin(sim.ids, ids)
    assert np.all(sim.kind[back] == KIND_CODES["fluid"])
    assert int(sim.fluid.sum()) == n_fluid + len(ids)
    assert sim.mass_out[0] == pytest.approx(-sim.mass[back].sum(), rel=1e-12)


def test_ramp_factor_is_a_smooth_start():
    T = 1e-3
    t = np.linspace(-T, 2 * T, 301)
    r = np.array([ramp_factor(x, T) for x in t])
    assert r[t <= 0].max() == 0 and r[t >= T].min() == 1
    assert np.all(np.diff(r) >= 0)
    # Zero slope at both ends: the half cosine adds no impulsive acceleration of its own.
    eps = 1e-4 * T
    assert ramp_factor(eps, T) / eps < 1e-3 / T and (1 - ramp_factor(T - eps, T)) / eps < 1e-3 / T
    assert ramp_factor(0.5 * T, T) == pytest.approx(0.5)
    assert ramp_factor(0.3, 0.0) == 1.0  # no ramp: the paper's impulsive start


def test_quiet_scheme_starts_at_rest_and_paper_scheme_at_full_speed():
    dx = 0.4e-3
    quiet = build_atomizer_scene("PL6", dx, scheme="quiet")
    paper = build_atomizer_scene("PL6", dx, scheme="paper")
    fluid = quiet.scene.kind == KIND_CODES["fluid"]
    assert np.abs(quiet.scene.velocities[fluid]).max() == 0
    assert np.abs(paper.scene.velocities[paper.scene.kind == KIND_CODES["fluid"]]).max() > 50
    # Both buffers hold the final profile; the run ramps it (AtomizerRun.set_inflow).
    inflow = quiet.scene.kind == KIND_CODES["inflow"]
    assert np.allclose(quiet.scene.wall_velocity[inflow], paper.scene.wall_velocity[inflow])
    assert quiet.ramp_time == pytest.approx(4 * 40e-3 / 340.0) and paper.ramp_time == 0
    assert quiet.scene.open_boundaries.outlet.characteristic
    assert not paper.scene.open_boundaries.outlet.characteristic
    # Artificial viscosity in the gas only: nu_art = alpha c h_s / 8 with h_s = dx (quintic).
    gas_q, gas_p = quiet.scene.phases[0], paper.scene.phases[0]
    assert gas_q.mu - gas_p.mu == pytest.approx(gas_p.rho0 * 0.01 * gas_p.c * dx / 8, rel=1e-12)
    assert quiet.scene.phases[1] == paper.scene.phases[1]
    # The numerics differ only by the Riemann dissipation, which the paper does not have.
    assert quiet.scene.numerics == dataclasses.replace(paper.scene.numerics, riemann_dissipation=3.0)
    assert paper.scene.numerics.riemann_dissipation == 0
    # The background pressure: the paper scheme's rho_g U_g^2 (PG6-PL6: 1.2 x 81.9^2 = 8.05 kPa),
    # the quiet one's five times it.
    assert paper.scene.p_back == pytest.approx(gas_p.rho0 * 81.9**2, rel=1e-3)
    assert quiet.scene.p_back == pytest.approx(5 * paper.scene.p_back, rel=1e-12)


def test_bad_scheme_is_refused(capsys):
    assert main(["run", "PG6", "--scheme", "nope"]) == 2
    assert "invalid choice: 'nope'" in capsys.readouterr().err
    with pytest.raises(ValueError, match=r"Scheme.outlet = 'open' is unknown: allowed pressure, characteristic"):
        Scheme("x", SCHEMES["quiet"].numerics, outlet="open", ramp_crossings=1.0)
    with pytest.raises(ValueError, match=r"Scheme.ramp_crossings = -1.0 is out of range: allowed \[0, 100\]"):
        Scheme("x", SCHEMES["quiet"].numerics, outlet="pressure", ramp_crossings=-1.0)
    with pytest.raises(ValueError, match=r"Scheme.p_back_over_dynamic = 0 is out of range: allowed \(0, 100\]"):
        Scheme("x", SCHEMES["quiet"].numerics, outlet="pressure", ramp_crossings=1.0, p_back_over_dynamic=0)
    with pytest.raises(ValueError, match=r"Scheme.inflow_profile_on_lattice = 1: allowed True or False"):
        dataclasses.replace(SCHEMES["quiet"], inflow_profile_on_lattice=1)
    with pytest.raises(ValueError, match=r"Scheme.aligned_inclined_walls = 'yes': allowed True or False"):
        dataclasses.replace(SCHEMES["quiet"], aligned_inclined_walls="yes")
    with pytest.raises(ValueError, match=r"Scheme.return_to_ducts = None: allowed True or False"):
        dataclasses.replace(SCHEMES["quiet"], return_to_ducts=None)
    assert math.isclose(SCHEMES["quiet"].crossing_time(34e-3), 1e-4)
    capsys.readouterr()
    assert main(["run", "PG6", "--p-back-over-dynamic", "-1"]) == 2
    assert "p_back_over_dynamic = -1.0 is out of range: allowed (0, 100]" in capsys.readouterr().err
    assert main(["bench", "--cases", "PG6", "--schemes", "paper,nope"]) == 2
    assert "unknown scheme 'nope': allowed paper, quiet" in capsys.readouterr().err


def test_open_channel_develops_the_poiseuille_profile():
    # Gas at Mach 0.15 from a velocity inlet to the characteristic outlet, n = 10 across H
    # (`sphstudy validate open_channel --n 10`: 13-19 s), every second-half quantity over 200
    # snapshots. Measured over three realisations (results/open_flow/open_channel_variants.jsonl):
    # row-mean profile error 5.2-5.3 %; the pressure gradient 8.7-10.4 % steeper than developed
    # compressible flow's (standard errors 1.1-1.9 %; +4.2 to +4.4 % at n = 20, -0.4 % at n = 40),
    # bounded at 14 % so that Morris et al.'s operator (+20 %) fails; the first pulse 0.4 % above
    # the mass-flux inlet's plateau; the fluid count's drift over the second half -0.05 to
    # +0.07 % (standard error 0.12 %) while its range, 2.0-2.1 %, is about one column of
    # particles (1.6 %).
    from sphstudy.cases import open_channel

    r = open_channel.run(n=10, threads=2)
    assert r.error < 0.08
    assert r.extra["pressure_gradient_pa_per_m"] / r.extra["pressure_gradient_exact_pa_per_m"] - 1.0 < 0.14
    assert r.extra["first_pulse_pa"] == pytest.approx(open_channel.inlet_pressure(), rel=0.03)
    assert abs(r.extra["fluid_count_drift_second_half"]) < 0.005
    assert r.extra["fluid_count_one_column"] < r.extra["fluid_count_change_second_half"] < 0.03


def test_the_transport_velocity_gives_the_channel_its_pressure_drop():
    # The same channel with the transport velocity (F = 1) in place of shifting, n = 10:
    # measured profile 3.2 %, pressure gradient +1.6 % of developed compressible flow (standard
    # error 1.1 %; -2.0 +- 0.2 % at n = 20), where shifting gives +8.7 to +10.4 %. The bound, 5 %,
    # is the 3 % plus two standard errors of a 200-snapshot mean at this n.
    from sphstudy.cases import open_channel
    from sphstudy.config import Numerics

    r = open_channel.run(n=10, threads=2, numerics=Numerics(transport_velocity=1.0))
    assert r.error < 0.06
    assert abs(r.extra["pressure_gradient_pa_per_m"] / r.extra["pressure_gradient_exact_pa_per_m"] - 1.0) < 0.05
    assert r.extra["first_pulse_pa"] == pytest.approx(open_channel.inlet_pressure(), rel=0.03)


def test_the_inflow_buffer_is_a_mass_flux_inlet_not_a_piston():
    # At Mach 0.3 the plateau behind the first wave tells the two boundary conditions apart:
    # rho0 c^2 (r - 1) with r ln r = U/c for a buffer that delivers rho0 U, against the
    # impulsive piston's rho0 c^2 (exp(U/c) - 1), 31 % higher. Measured at n = 10: 3.2 % above
    # the first and 21 % below the second (n = 20: +0.3 % and -23 %); the control is the piston.
    from sphstudy.cases import open_channel
    from sphstudy.simulation import Simulation

    U = 0.3 * open_channel.C
    r = open_channel.inlet_compression(U)
    assert r * np.log(r) == pytest.approx(U / open_channel.C, rel=1e-12)
    assert open_channel.piston_pressure(U) / open_channel.inlet_pressure(U) == pytest.approx(1.31, abs=0.005)
    sim = Simulation(open_channel.build_scene(10, inlet_speed=U), threads=2)
    pulse = open_channel.first_pulse(sim)
    assert pulse == pytest.approx(open_channel.inlet_pressure(U), rel=0.06)
    assert pulse < 0.85 * open_channel.piston_pressure(U)
    with pytest.raises(ValueError, match=r"inlet speed U = 400.0 m/s is out of range: allowed \(0, c = 340.0\) m/s"):
        open_channel.inlet_compression(400.0)
    with pytest.raises(ValueError, match=r"count_samples = 15 is out of range: allowed a multiple of 10, at least 10"):
        open_channel.run(n=10, count_samples=15)


def test_shifting_leaves_the_exit_outlet_and_interface_bands_alone(tmp_path):
    # AG6 at the smoke spacing with shifting A = 2: before the bands by the release plane, the
    # outlet and the liquid interface were left unshifted, a gas particle inside the lower slot
    # reached 3,400 m/s at 0.40 ms (step 1956). With them it ran to 1.5 ms, and all four demo
    # cases to 3 ms (results/open_flow/shifting/runs.jsonl); 0.5 ms here passes that failure.
    from sphstudy.atomizer.presets import preset
    from sphstudy.atomizer.run import AtomizerRun

    assert SCHEMES["quiet_shifting"].numerics.shifting == 2.0
    p = preset("smoke").replace(t_end=0.5e-3, threads=1)
    record = AtomizerRun("AG6", p, tmp_path, progress=False, scheme="quiet_shifting").run()
    assert record["t_end_s"] == pytest.approx(0.5e-3)
    assert record["mass_balance"]["relative_residual_max"] < 1e-12


def test_a_scheme_option_changes_the_run_fingerprint_only_when_set(tmp_path):
    """A checkpoint is resumed only by the run that wrote it (its fingerprint). An option added to
    the scheme after long runs had started is left out of the fingerprint at its default, so
    their checkpoints still resume; set, it makes another run. The reference is the record of a
    study run written before Scheme.inflow_profile_on_lattice existed."""
    import json
    from pathlib import Path

    from sphstudy.atomizer.presets import preset
    from sphstudy.atomizer.run import AtomizerRun

    record = Path(__file__).resolve().parents[1] / "results/study/variants/PL6_quiet_dx0.2mm/PL6.json"
    before = json.loads(record.read_text())["fingerprint"]
    p = preset("study").replace(dx=2e-4)
    assert AtomizerRun("PL6", p, tmp_path, progress=False, scheme="quiet").fingerprint() == before
    for option in ("inflow_profile_on_lattice", "aligned_inclined_walls", "return_to_ducts"):
        on = AtomizerRun("PL6", p, tmp_path, progress=False,
                         scheme=dataclasses.replace(SCHEMES["quiet"], **{option: True}))
        assert on.fingerprint() != before, option
