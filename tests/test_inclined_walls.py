"""The angle nozzle's inclined gas sections with wall layers aligned with their walls
(`Scheme.aligned_inclined_walls`) instead of the global lattice's staircase."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sphstudy import _core
from sphstudy.atomizer import build_atomizer_scene
from sphstudy.atomizer.nozzle import ANGLE_SECTION_LENGTH
from sphstudy.atomizer.schemes import scheme
from sphstudy.cases.fluids import gas_phase
from sphstudy.cases.table import NOZZLES
from sphstudy.config import KIND_CODES

SUPPORT_OVER_DX = 3.0  # the quintic's support, as the atomizer's numerics


def scene(name: str, dx: float, aligned: bool):
    return build_atomizer_scene(name, dx, scheme=dataclasses.replace(scheme("quiet"), aligned_inclined_walls=aligned)).scene


def upper_section_walls() -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The upper inclined section's wall lines, from the nozzle's table (not the Duct class):
    points on the inner and outer walls at the face, their direction, and x of the bend."""
    nz = NOZZLES["ANG"]
    theta = math.radians(nz["angle_deg"])
    inner = np.array([0.0, nz["D_l"] / 2 + nz["e_s"]])
    outer = np.array([0.0, nz["D_g"] / 2])
    return inner, outer, np.array([math.cos(theta), -math.sin(theta)]), -ANGLE_SECTION_LENGTH * math.cos(theta)


def distance_to_line(points: np.ndarray, through: np.ndarray, direction: np.ndarray) -> np.ndarray:
    rel = points - through
    return np.abs(rel[:, 0] * direction[1] - rel[:, 1] * direction[0])


def section_stretch(s, dx: float, kinds: tuple[str, ...]) -> np.ndarray:
    """Particles of the upper gas duct (group 2) of the given kinds, between the bend and the face,
    more than one support from each (where the section's walls alone are in their support)."""
    _, _, _, x_bend = upper_section_walls()
    support = SUPPORT_OVER_DX * dx
    x = s.positions[:, 0]
    return (s.group == 2) & np.isin(s.kind, [KIND_CODES[k] for k in kinds]) & (x > x_bend + support) & (x < -support)


@pytest.mark.parametrize("dx", [3e-4, 2.025e-4])
def test_the_wall_layers_lie_on_lines_parallel_to_the_inclined_walls(dx):
    inner, outer, d, x_bend = upper_section_walls()
    support = SUPPORT_OVER_DX * dx
    per_layer = int((-x_bend - 2 * support) / (dx * d[0]))  # points dx apart along a line, in the stretch
    for aligned in (True, False):
        s = scene("AG6", dx, aligned)
        walls = s.positions[section_stretch(s, dx, ("wall",))]
        dist = np.minimum(distance_to_line(walls, inner, d), distance_to_line(walls, outer, d))
        beside = dist < support
        off = np.abs((dist[beside] / dx) % 1.0 - 0.5)  # 0 on a line half a spacing (or 1.5, 2.5) behind the wall
        if aligned:
            assert beside.sum() >= 6 * per_layer  # three layers a side
            assert off.max() < 1e-9
        else:  # the control: the lattice's staircase is not on such lines
            assert off.max() > 0.2


@pytest.mark.parametrize("dx", [3e-4, 2.025e-4, 1.5e-4])
def test_the_aligned_layers_leave_no_hole_and_no_double_layer_beside_the_walls(dx):
    # The Shepard sum sum_b V_b W_ab of a fluid particle over its duct's fluid and walls is 1 on
    # a full lattice (the staircase case, to the quintic's 1e-4). Beside aligned layers the
    # fluid's lattice rows meet them at a seam whose gap varies between dx / 2 and 3 dx / 2,
    # which moves the sum by up to 9 % down and 15 % up (measured 0.906-1.149 at the three dx);
    # a missing layer would take about a third of the support (sum near 0.7), a doubled one add it.
    support = SUPPORT_OVER_DX * dx
    for aligned, (lo, hi) in ((False, (0.9995, 1.0005)), (True, (0.90, 1.16))):
        s = scene("AG6", dx, aligned)
        mine = (s.group == 2) & np.isin(s.kind, [KIND_CODES["fluid"], KIND_CODES["wall"]])
        tree = cKDTree(s.positions[mine])
        fluid = s.positions[section_stretch(s, dx, ("fluid",))]
        sums = np.array([_core.kernel_values(_core.KernelKind.QUINTIC, support,
                                             np.linalg.norm(s.positions[mine][nb] - p, axis=1), False).sum() * dx**2
                         for p, nb in zip(fluid, tree.query_ball_point(fluid, support))])
        assert lo < sums.min() and sums.max() < hi, (aligned, sums.min(), sums.max())


def test_the_aligned_scene_is_mirror_symmetric():
    s = scene("AL2M5", 3e-4, True)
    key = lambda p: set(map(tuple, np.round(p * 1e8).astype(np.int64)))  # noqa: E731
    assert key(s.positions) == key(s.positions * [1.0, -1.0])


def test_the_parallel_nozzle_is_left_as_it_was():
    a, b = scene("PL6", 3e-4, False), scene("PL6", 3e-4, True)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.kind, b.kind)


def test_the_aligned_walls_let_no_more_gas_escape_than_the_staircase(tmp_path):
    # The smoke spacing's first 0.3 ms of the start-up. Particles that leave the domain are
    # counted as lost: at this spacing a few gas particles at the entrainment slits' edges get
    # behind the nozzle's face with either wall (0.67 % of the inflow by 0.6 ms, measured). The
    # first version of the aligned layers, which reached the face, let duct gas behind the inner
    # lip as well (2.2 % by 0.6 ms, from 0.10 ms on); the face's support keeps the lattice's
    # walls since, and the loss is the staircase's to the particle.
    from sphstudy.atomizer.presets import preset
    from sphstudy.atomizer.run import AtomizerRun

    p = preset("smoke").replace(t_end=0.3e-3, threads=1)
    lost = {}
    for aligned in (False, True):
        sch = dataclasses.replace(scheme("quiet"), aligned_inclined_walls=aligned)
        record = AtomizerRun("AG6", p, tmp_path / str(aligned), progress=False, scheme=sch).run()
        assert record["mass_balance"]["relative_residual_max"] < 1e-12
        lost[aligned] = record["mass_balance"]["mass_lost_kg_per_m"][0]
    one_particle = gas_phase().rho0 * p.dx**2  # [kg/m]
    assert lost[True] <= lost[False] + 0.5 * one_particle, lost
