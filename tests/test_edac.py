"""EDAC pressure evolution (Ramachandran & Puri 2019), `Numerics.edac`, and the pair pressure
p_b - p_a (`Numerics.pressure_gradient = "difference"`).

The rate is compared with the formula evaluated here in NumPy; the damping of a sound wave with
linear acoustics (a pressure diffusivity nu_e damps a wave of wavenumber k at nu_e k^2 / 2);
the Taylor-Green vortex, whose error the two options together remove, with the scheme without
them.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from sphstudy.cases import sound_wave, taylor_green
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

N = 24


def jittered_box(numerics: Numerics, seed: int = 2) -> Simulation:
    scene = taylor_green.build_scene(N, numerics)
    rng = np.random.default_rng(seed)
    pos = (scene.positions + rng.normal(0.0, 0.1 / N, scene.positions.shape)) % 1.0
    vel = 0.3 * rng.normal(size=pos.shape)
    scene = dataclasses.replace(scene, positions=pos, velocities=vel)
    sim = Simulation(scene, threads=1)
    sim.step()
    return sim


def test_pressure_rate_is_the_edac_equation():
    alpha = 0.5
    sim = jittered_box(Numerics(edac=alpha))
    p0, dt = sim.pressure.copy(), sim.dt
    ids0 = sim.ids.copy()
    sim.step()
    # The step advanced p with the rate at the drifted positions and the half-step velocity
    # (the step may reorder the particles: matched by id).
    by_id = np.empty(len(p0))
    by_id[ids0] = p0
    p_before = by_id[sim.ids]
    xy = sim.positions % 1.0
    u_half = sim.velocities - 0.5 * dt * sim.accelerations
    h = 1.0 / N
    tree = cKDTree(xy, boxsize=1.0)
    i, j = tree.query_pairs(3.0 * h, output_type="ndarray").T
    d = xy[i] - xy[j]
    d -= np.round(d)
    r2 = np.sum(d * d, axis=1)
    q = np.sqrt(r2) / h
    bracket = sum(c * np.maximum(a - q, 0.0) ** 4 for a, c in ((3, 1), (2, -6), (1, 15)))
    dW_r = -5.0 * 7.0 / (478.0 * np.pi * h**3) * bracket / np.sqrt(r2)
    V = sim.volume
    du = np.sum((u_half[j] - u_half[i]) * d, axis=1) * dW_r  # (u_b - u_a) . grad_a W_ab for a = i
    div = np.zeros(len(xy))
    np.add.at(div, i, V[j] * du)
    np.add.at(div, j, V[i] * du)  # grad_b W_ba = -grad_a W_ab, u_a - u_b: the same sign
    eta2 = (0.01 * h) ** 2
    lap_pair = 2.0 * (p_before[i] - p_before[j]) * r2 * dW_r / (r2 + eta2)
    lap = np.zeros(len(xy))
    np.add.at(lap, i, V[j] * lap_pair)
    np.add.at(lap, j, -V[i] * lap_pair)
    c = taylor_green.C0
    rate = -sim.density * c * c * div + alpha * h * c / 8.0 * lap
    got = (sim.pressure - p_before) / dt
    # Round-off of the sums (the rate is a difference of terms of order rho c^2 |u| / h).
    assert np.max(np.abs(got - rate)) < 1e-9 * np.max(np.abs(rate))


def test_sound_wave_is_damped_at_the_diffusivity_rate():
    """Per period a diffusivity nu_e = alpha h c / 8 takes nu_e k^2 / 2 x (2 pi / (c k)) of the
    amplitude: alpha pi^2 / (4 n) at n particles per wavelength (h_s = dx). Measured at n = 40,
    alpha = 0.5: 0.0313 per period, 0.0015 of it the run's own without EDAC (steepening, see
    README), leaving 0.0298 against 0.0308: 3 % low, the SPH Laplacian's error on this wave."""
    n, alpha = 40, 0.5
    base = sound_wave.run(n, threads=1).extra["damping_per_period"]
    damped = sound_wave.run(n, threads=1, numerics=Numerics(edac=alpha))
    expected = alpha * np.pi**2 / (4 * n)
    measured = damped.extra["damping_per_period"] - base
    assert abs(measured - expected) < 0.1 * expected
    # The wave still travels at the speed of sound (the pressure is not the density's any more).
    assert damped.error < 0.01


def test_taylor_green_without_the_burst():
    """EDAC, p_b - p_a and Morris et al.'s viscosity (with the case's shifting): at N = 25 the
    maximum speed stays within 1.2 % of the exact one all run long (measured), L1 0.93 % at
    t = 0.5; the case's scheme swings 43 % and ends with L1 8.5 %."""
    numerics = dataclasses.replace(taylor_green.DEFAULT_NUMERICS, edac=0.5, pressure_gradient="difference",
                                   viscosity="morris1997")
    r = taylor_green.run(25, threads=1, numerics=numerics)
    assert r.extra["max_speed_error_worst"] < 0.03
    assert r.extra["l1_velocity"] < 0.02
    assert abs(r.extra["decay_rate_error"]) < 0.03


def test_resumed_edac_run_repeats_the_uninterrupted_one(assert_resume_repeats):
    # The evolved pressure is state: a resumed run must not restart it from the density.
    assert_resume_repeats(jittered_box(Numerics(edac=0.5, pressure_gradient="difference", shifting=8.0)))


def test_difference_form_is_blind_to_a_uniform_pressure():
    """A background pressure adds p_back to every p: p_b - p_a does not see it, p_a + p_b turns
    it into 2 p_back sum_b V_b grad W_ab on a disordered box."""
    acc = {}
    for form in ("difference", "symmetric"):
        for p_back in (1.0, 1000.0):
            scene = taylor_green.build_scene(N, Numerics(pressure_gradient=form), p_back=p_back)
            rng = np.random.default_rng(3)
            pos = (scene.positions + rng.normal(0.0, 0.1 / N, scene.positions.shape)) % 1.0
            acc[form, p_back] = Simulation(dataclasses.replace(scene, positions=pos), threads=1).accelerations
    scale = np.max(np.abs(acc["difference", 1.0]))
    # Round-off of p_back-sized pressures: 1000 x 1e-16 relative, far below the flow's force.
    assert np.max(np.abs(acc["difference", 1000.0] - acc["difference", 1.0])) < 1e-9 * 1000 * scale
    assert np.max(np.abs(acc["symmetric", 1000.0] - acc["symmetric", 1.0])) > 10 * scale
