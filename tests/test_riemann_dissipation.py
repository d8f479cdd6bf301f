"""The Riemann pair-pressure dissipation (Numerics.riemann_dissipation, issue 12).

Its claims: it conserves momentum (the increment is symmetric in the pair), it removes the
particle-scale noise of a gas, it hardly damps a sound wave as long as the atomizer's cavity, and
switched off it is compiled out without changing the scheme it is added to.
"""

import dataclasses

import numpy as np
import pytest

from sphstudy.cases import shear_layer_stress, sound_wave
from sphstudy.config import Numerics
from sphstudy.simulation import Simulation

NOISE_M_S = 5.0  # the atomizer gas's particle-scale noise at the demo spacing (co-flow RMS 6 % of U_g)


def noisy_gas(eta: float) -> Simulation:
    """Air at rest in the sound wave's periodic box (n = 40), every particle given a random velocity."""
    scene = sound_wave.build_scene(40, Numerics(riemann_dissipation=eta))
    rng = np.random.default_rng(1)
    scene = dataclasses.replace(scene, velocities=rng.normal(0.0, NOISE_M_S, size=scene.velocities.shape))
    return Simulation(scene, threads=1)


def kinetic_energy(sim) -> float:
    return 0.5 * float(np.sum(np.asarray(sim.mass)[:, None] * np.asarray(sim.velocities) ** 2))


def total_momentum(sim) -> np.ndarray:
    order = np.argsort(sim.ids)  # summed in id order: reordering cannot change the last bit
    return (np.asarray(sim.mass)[order, None] * np.asarray(sim.velocities)[order]).sum(axis=0)


def test_dissipation_removes_particle_noise_and_keeps_momentum():
    # 300 steps (0.21 ms, about 70 acoustic crossings of a particle spacing). Without it the
    # noise only shares its energy with the pressure field (measured kinetic energy 0.54 of the
    # start, equipartition); with eta = 3 it keeps 0.30 (0.19 without Balsara's switch, which
    # the noise's curl halves). The momentum moves by round-off only
    # (measured 3e-16 of M * 5 m/s with and without the term): a term that broke the pair's
    # antisymmetry would move it by the term's own size, about 1e-3.
    runs = {}
    for eta in (0.0, 3.0):
        sim = noisy_gas(eta)
        e0, p0 = kinetic_energy(sim), total_momentum(sim)
        sim.step(300)
        drift = np.abs(total_momentum(sim) - p0) / (float(np.sum(sim.mass)) * NOISE_M_S)
        assert np.all(drift < 1e-14), (eta, drift)
        runs[eta] = kinetic_energy(sim) / e0
    assert runs[0.0] == pytest.approx(0.54, abs=0.03)
    assert runs[3.0] < 0.35, runs


@pytest.mark.parametrize("scene_of", [
    lambda eta: dataclasses.replace(sound_wave.build_scene(40), numerics=Numerics(riemann_dissipation=eta)),
    lambda eta: dataclasses.replace(shear_layer_stress.build_scene(4),
                                    numerics=dataclasses.replace(shear_layer_stress.build_scene(4).numerics,
                                                                 riemann_dissipation=eta)),
], ids=["one phase", "two phases"])
def test_a_vanishing_slope_gives_the_scheme_without_it(scene_of):
    # eta = 0 runs the pass built without the term; eta = 1e-9 the pass with it, whose increment
    # is then ~1e-12 of the pressure. Both must agree but for that (measured 7e-10 of the kinetic
    # energy after 300 steps on the noisy gas, which amplifies differences): a slip in the
    # dissipative pass's other terms (pressure of another lane, the ghost velocities of walls)
    # would differ at order 1.
    energies = []
    for eta in (0.0, 1e-9):
        sim = Simulation(scene_of(eta), threads=1)
        sim.step(300)
        energies.append(kinetic_energy(sim))
    assert energies[1] == pytest.approx(energies[0], rel=1e-7)


def test_two_phase_momentum_with_dissipation():
    # As test_two_phase's momentum check, surface tension off: the term acts on same-phase pairs
    # of the liquid and of the gas, and keeps sum m u to round-off (9e-18 measured without it).
    scene = shear_layer_stress.build_scene(4)
    liquid, gas = scene.phases
    scene = dataclasses.replace(scene, phases=(dataclasses.replace(liquid, sigma=0.0), gas),
                                numerics=dataclasses.replace(scene.numerics, riemann_dissipation=3.0))
    sim = Simulation(scene, threads=1)
    start = total_momentum(sim)
    sim.step(2000)
    drift = np.abs(total_momentum(sim) - start) / (float(np.sum(sim.mass)) * shear_layer_stress.U_GAS)
    assert np.all(drift < 1e-15), drift


def test_a_cavity_long_sound_wave_is_hardly_damped():
    # The limiter makes the term quadratic in the closing speed of neighbours, which in a 5 m/s
    # wave 40 mm long is 5 m/s x k dx = 0.8 m/s: measured damping 0.22 % of the amplitude per
    # period with eta = 3 against 0.15 % without, sound speed 0.40 % low in both (n = 40 per
    # wavelength). The 0.15 % is the wave's steepening (energy passed to its harmonics, 0.013 %
    # at 1 m/s); the physical damping nu k^2 / 2 = 0.18 1/s is 2e-5 per period.
    plain = sound_wave.run(n=40, threads=1)
    damped = sound_wave.run(n=40, threads=1, numerics=Numerics(riemann_dissipation=3.0))
    for r in (plain, damped):
        assert r.error < 0.006, r.error
    assert plain.extra["damping_per_period"] < 0.002
    assert damped.extra["damping_per_period"] < 0.003
    assert damped.extra["damping_per_period"] > plain.extra["damping_per_period"]  # it does act


def test_the_slope_is_checked():
    with pytest.raises(ValueError, match=r"riemann_dissipation"):
        Numerics(riemann_dissipation=-1.0)


@pytest.mark.parametrize("switch, bound", [(True, (0.0, 0.045)), (False, (0.12, 0.22))], ids=["switch", "no switch"])
def test_balsara_switch_spares_the_mixing_layer(switch, bound):
    # n = 5 across delta, eta = 3. Measured against the compressible theory: 3.48 % low with the
    # switch, as without any dissipation (3.48 %): the layer's shear makes |curl u| >> |div u|.
    # Without the switch the term damps the Kelvin-Helmholtz mode: 16.8 % low (7.1 % at n = 10,
    # where the closing speed of neighbours is halved).
    from sphstudy.cases import mixing_layer
    from sphstudy.cases.registry import default_numerics

    numerics = dataclasses.replace(default_numerics("mixing_layer"), riemann_dissipation=3.0, riemann_switch=switch)
    r = mixing_layer.run(n=5, threads=2, numerics=numerics, noise=False)
    assert bound[0] < r.error < bound[1], r.error
