"""Bad scenes fail when built, with the field and the allowed range in the message."""

import dataclasses

import numpy as np
import pytest

from sphstudy.cases import taylor_green
from sphstudy.config import Numerics, Phase, Scene


@pytest.fixture
def scene():
    return taylor_green.build_scene(12)


def test_negative_dx(scene):
    with pytest.raises(ValueError, match=r"dx = -0.1 m is out of range: allowed \(0"):
        dataclasses.replace(scene, dx=-0.1)


def test_particle_outside_domain(scene):
    pos = scene.positions.copy()
    pos[4] = (1.5, 0.5)
    with pytest.raises(ValueError, match=r"positions\[4\] = \(1.5, 0.5\) m is outside the domain"):
        dataclasses.replace(scene, positions=pos)


def test_unknown_phase(scene):
    phase = scene.phase.copy()
    phase[2] = 3
    with pytest.raises(ValueError, match=r"phase\[2\] = 3 is unknown: allowed 0..0 \(fluid\)"):
        dataclasses.replace(scene, phase=phase)


def test_missing_parameter_is_named():
    with pytest.raises(TypeError, match="mu"):
        Phase("water", rho0=1000.0, c=10.0)  # type: ignore[call-arg]


def test_phase_bounds():
    with pytest.raises(ValueError, match=r"Phase\('air'\).c = 0.0 m/s is out of range"):
        Phase("air", rho0=1.2, c=0.0, mu=1.7e-5)


def test_numerics_unknown_kernel():
    with pytest.raises(ValueError, match="kernel = 'cubic' is unknown: allowed quintic, wendland_c2"):
        Numerics(kernel="cubic")


def test_numerics_cfl_range():
    with pytest.raises(ValueError, match=r"cfl_acoustic = 10.5 is out of range: allowed \(0, 10\]"):
        Numerics(cfl_acoustic=10.5)


def test_numerics_surface_tension_options_range():
    with pytest.raises(ValueError, match=r"normal_smoothing_passes = 0 is out of range"):
        Numerics(normal_smoothing_passes=0)  # 0 would leave the second row's delta without a normal
    with pytest.raises(ValueError, match=r"interface_threshold = 0.0 is out of range: allowed \(0, 1\]"):
        Numerics(interface_threshold=0.0)


def test_wrong_array_shape(scene):
    with pytest.raises(ValueError, match=r"velocities must be an array of shape"):
        dataclasses.replace(scene, velocities=np.zeros((3, 2)))


def test_non_finite_input(scene):
    vel = scene.velocities.copy()
    vel[9, 0] = np.inf
    with pytest.raises(ValueError, match=r"velocities\[9\] is not finite"):
        dataclasses.replace(scene, velocities=vel)


def test_periodic_box_too_small(scene):
    with pytest.raises(ValueError, match="must be >= 3 kernel supports"):
        dataclasses.replace(scene, dx=0.2)


def test_scene_is_not_mutated_by_simulation(scene):
    from sphstudy.simulation import Simulation

    before = scene.positions.copy()
    sim = Simulation(scene)
    sim.step(3)
    np.testing.assert_array_equal(scene.positions, before)
    assert isinstance(scene, Scene)
