"""The angle nozzle's inclined gas sections with wall layers aligned with their walls
(`Scheme.aligned_inclined_walls`) instead of the global lattice's staircase, and cavity gas that
moves back behind the face retaking its duct's group (`Scheme.return_to_ducts`)."""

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


def section_stretch(s, dx: float, kinds: tuple[str, ...], face_margin: float = 0.0) -> np.ndarray:
    """Particles of the upper gas duct (group 2) of the given kinds, between the bend and the face,
    more than one support from each (where the section's walls alone are in their support), and
    face_margin [m] more from the face."""
    _, _, _, x_bend = upper_section_walls()
    support = SUPPORT_OVER_DX * dx
    x = s.positions[:, 0]
    return ((s.group == 2) & np.isin(s.kind, [KIND_CODES[k] for k in kinds]) & (x > x_bend + support)
            & (x < -support - face_margin))


@pytest.mark.parametrize("dx", [3e-4, 2.025e-4])
def test_the_wall_layers_lie_on_lines_parallel_to_the_inclined_walls(dx):
    inner, outer, d, x_bend = upper_section_walls()
    support = SUPPORT_OVER_DX * dx
    per_layer = int((-x_bend - 2 * support - dx) / (dx * d[0]))  # points dx apart along a line, in the stretch
    for aligned in (True, False):
        s = scene("AG6", dx, aligned)
        # Where the layers stop, one support before the face, the point that fills the gap
        # they leave with the lattice (scene._wall_hole_centres) is off the lines by design.
        walls = s.positions[section_stretch(s, dx, ("wall",), face_margin=dx)]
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
    # which moves the sum by up to 9 % down and 17 % up (measured 0.914-1.169 at the three dx, the
    # top beside a point that fills the hole where the layers end one support before the face);
    # a missing layer would take about a third of the support (sum near 0.7), a doubled one add it.
    support = SUPPORT_OVER_DX * dx
    for aligned, (lo, hi) in ((False, (0.9995, 1.0005)), (True, (0.90, 1.18))):
        s = scene("AG6", dx, aligned)
        mine = (s.group == 2) & np.isin(s.kind, [KIND_CODES["fluid"], KIND_CODES["wall"]])
        tree = cKDTree(s.positions[mine])
        fluid = s.positions[section_stretch(s, dx, ("fluid",))]
        sums = np.array([_core.kernel_values(_core.KernelKind.QUINTIC, support,
                                             np.linalg.norm(s.positions[mine][nb] - p, axis=1), False).sum() * dx**2
                         for p, nb in zip(fluid, tree.query_ball_point(fluid, support))])
        assert lo < sums.min() and sums.max() < hi, (aligned, sums.min(), sums.max())


def largest_gap_beside_the_upper_slot(s, dx: float) -> tuple[float, np.ndarray]:
    """The largest distance from a point of the upper slot's wall body, within 2 dx of its fluid
    and from one support before the bend to the face, to the nearest particle its gas sees (its
    own fluid and walls, and the cavity's fluid), on a grid of dx / 10: a square lattice's is
    dx / sqrt 2 (less by up to the grid's half diagonal)."""
    inner, outer, d, x_bend = upper_section_walls()
    support = SUPPORT_OVER_DX * dx
    seen = ((s.group == 2) & (s.kind != KIND_CODES["outflow"])) | ((s.group == 0) & (s.kind == KIND_CODES["fluid"]))
    fluid = s.positions[(s.group == 2) & (s.kind == KIND_CODES["fluid"])]
    step = dx / 10
    gx = np.arange(x_bend - support, -0.5 * dx, step)
    gy = np.arange(1.0e-3, 6.0e-3, step)
    grid = np.column_stack([np.repeat(gx, len(gy)), np.tile(gy, len(gx))])
    to_fluid = cKDTree(fluid).query(grid, k=1)[0]
    # The wall body: beyond the inner or the outer wall line (the straight section's walls are
    # the inclined ones' heights at the bend). Inside the duct the fluid's rows meet the aligned
    # layers at a seam with gaps up to 3 dx / 2, which the fluid fills as it moves.
    side = lambda q: d[0] * (grid[:, 1] - q[1]) - d[1] * (grid[:, 0] - q[0])  # noqa: E731  > 0: above the line
    y_in, y_out = (q[1] + (x_bend - q[0]) * d[1] / d[0] for q in (inner, outer))
    body = np.where(grid[:, 0] < x_bend, (grid[:, 1] < y_in) | (grid[:, 1] > y_out), (side(inner) < 0) | (side(outer) > 0))
    grid = grid[body & (to_fluid > 0.5 * dx) & (to_fluid <= 2.0 * dx)]
    gap, _ = cKDTree(s.positions[seen]).query(grid, k=1)
    i = int(np.argmax(gap))
    return gap[i] / dx, grid[i]


@pytest.mark.parametrize("dx", [4e-4, 3e-4, 2.025e-4, 1.5e-4])
def test_the_aligned_layers_meet_the_lattice_without_a_hole(dx, monkeypatch):
    # Where the aligned layers meet the lattice's walls (at the bend, and one support before the
    # face or at the face) the two leave gaps: 0.73-0.81 dx in radius at these four spacings
    # against the lattice's 0.71 (measured below). Through the bend's, the start-up's pressure
    # waves pushed a top-row gas particle into the nozzle's body at 0.48 ms (AG6 at 0.2025 mm
    # with quiet_aligned, stop 42). The scene fills such holes (scene._wall_hole_centres, which
    # finds them by Delaunay circumcircles; here a grid measures them), so the largest gap is the
    # lattice's own, dx / sqrt 2 less the grid's error of at most 0.07 dx. The staircase is the
    # control for that value; the aligned scenes without the filling, the control that the
    # measure sees the holes.
    import sphstudy.atomizer.scene as scene_module

    variants = {"staircase": scheme("quiet"),
                "aligned": dataclasses.replace(scheme("quiet"), aligned_inclined_walls=True),
                "aligned to the face": scheme("quiet_aligned")}
    for name, sch in variants.items():
        gap, where = largest_gap_beside_the_upper_slot(build_atomizer_scene("AG6", dx, scheme=sch).scene, dx)
        assert 0.6 < gap <= 0.72, (name, gap, where)
    monkeypatch.setattr(scene_module, "_wall_hole_centres", lambda *a, **k: np.zeros((0, 2)))
    for name in ("aligned", "aligned to the face"):
        gap, where = largest_gap_beside_the_upper_slot(build_atomizer_scene("AG6", dx, scheme=variants[name]).scene, dx)
        print(f"dx = {dx * 1e3:.4g} mm, {name}, without the filling: a gap of {gap:.3f} dx at {where * 1e3} mm")
        assert gap > 0.725, (name, gap, where)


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
    # aligned layers carried to the face alone let duct gas behind the inner lip as well (2.2 %
    # by 0.6 ms, from 0.10 ms on; 8 particles by 0.3 ms against the staircase's 2, measured);
    # so either the face's support keeps the lattice's walls, or (quiet_aligned) the layers
    # reach the face and cavity gas behind it retakes its duct's group. Both lose the
    # staircase's particles.
    from sphstudy.atomizer.presets import preset
    from sphstudy.atomizer.run import AtomizerRun

    p = preset("smoke").replace(t_end=0.3e-3, threads=1)
    lost = {}
    for variant, sch in {"staircase": scheme("quiet"),
                         "aligned": dataclasses.replace(scheme("quiet"), aligned_inclined_walls=True),
                         "aligned_to_face": scheme("quiet_aligned")}.items():
        record = AtomizerRun("AG6", p, tmp_path / variant, progress=False, scheme=sch).run()
        assert record["mass_balance"]["relative_residual_max"] < 1e-12
        lost[variant] = record["mass_balance"]["mass_lost_kg_per_m"][0]
    one_particle = gas_phase().rho0 * p.dx**2  # [kg/m]
    assert lost["aligned"] <= lost["staircase"] + 0.5 * one_particle, lost
    assert lost["aligned_to_face"] <= lost["staircase"] + 0.5 * one_particle, lost


# --- Cavity gas back behind the face retakes its duct's group (Scheme.return_to_ducts) ---------

def _table_mouths(nozzle: str) -> dict:
    """Each duct's span in y on the face, from the nozzle's table: the liquid duct between
    +-D_l / 2, the gas slots from the separator's outer side to D_g / 2 (the inclined sections
    meet the face there too)."""
    nz = NOZZLES[nozzle]
    r_l, r_i, r_o = nz["D_l"] / 2, nz["D_l"] / 2 + nz["e_s"], nz["D_g"] / 2
    return {"liquid": (-r_l, r_l), "gas_top": (r_i, r_o), "gas_bottom": (-r_o, -r_i)}


@pytest.mark.parametrize("name", ["PL6", "AL2M5"])
def test_the_duct_mouths_are_the_ducts_spans_on_the_face(name):
    from sphstudy.atomizer.scene import _duct_mouths

    built = build_atomizer_scene(name, 2.025e-4, scheme=dataclasses.replace(scheme("quiet"), return_to_ducts=True))
    geo, s = built.geometry, built.scene
    mouths = {g: (lo, hi) for g, lo, hi in _duct_mouths(geo)}
    expected = _table_mouths(geo.nozzle)
    assert len(mouths) == 3
    for duct in geo.ducts:
        assert mouths[duct.group] == pytest.approx(expected[duct.name], abs=1e-12), duct.name
    # The scene's fluid just behind the face within a span is that duct's.
    behind = (s.kind == KIND_CODES["fluid"]) & (s.positions[:, 0] < 0) & (s.positions[:, 0] > -2.025e-4)
    for g, (lo, hi) in mouths.items():
        y = s.positions[:, 1]
        assert np.all(s.group[behind & (y > lo) & (y < hi)] == g)
        assert np.any(behind & (s.group == g))
    assert s.open_boundaries.mouths == _duct_mouths(geo) and s.open_boundaries.return_depth == 0.5 * 2.025e-4
    assert build_atomizer_scene(name, 2.025e-4, scheme="quiet").scene.open_boundaries.mouths == ()


def test_cavity_fluid_behind_the_release_plane_takes_the_group_of_the_mouth_it_is_in():
    # Five still gas particles of group 0 on a patch of fluid: deeper than return_depth behind
    # x = 0 within the mouth (-> 2), shallower (stays 0), outside the mouth (stays 0), in front of
    # the plane (stays 0); and a group-2 particle in front of it (released -> 0).
    from sphstudy.config import OpenBoundaries, Phase, Scene
    from sphstudy.simulation import Simulation

    dx = 1e-4
    xs = (np.arange(-10, 10) + 0.5) * dx
    lattice = np.stack(np.meshgrid(xs, xs, indexing="ij"), -1).reshape(-1, 2)
    probes = np.array([[-2.0, 2.0], [-0.3, 2.0], [-2.0, -2.0], [0.3, 2.0], [0.4, 4.0]]) * dx
    pos = np.concatenate([lattice[cKDTree(probes).query(lattice)[0] > 0.5 * dx], probes])
    n = len(pos)
    group = np.zeros(n, dtype=np.int32)
    group[-1] = 2
    s = Scene(name="mouths", dx=dx, domain_lo=(-2e-3, -2e-3), domain_hi=(2e-3, 2e-3),
              phases=(Phase("gas", 1.2, 340.0, 1.8e-5),), positions=pos, velocities=np.zeros((n, 2)),
              phase=np.zeros(n, dtype=np.int32), kind=np.zeros(n, dtype=np.int32), group=group,
              open_boundaries=OpenBoundaries(release_x=0.0, mouths=((2, 1e-4, 3e-4), (3, 5e-4, 6e-4)),
                                             return_depth=0.5 * dx))
    sim = Simulation(s, threads=1)
    sim.step(1)
    by_id = sim.group[np.argsort(sim.ids)]
    assert list(by_id[-5:]) == [2, 0, 0, 0, 0]
    # Away from the probes the groups are as they started: fluid of the patch behind the plane
    # outside every mouth stays 0, and the patch inside the first mouth deeper than dx / 2 is 2.
    y, x = pos[:-5, 1], pos[:-5, 0]
    in_mouth = (x < -0.5 * dx) & (((y >= 1e-4) & (y <= 3e-4)) | ((y >= 5e-4) & (y <= 6e-4)))
    expected = np.where(in_mouth, np.where(y <= 3e-4, 2, 3), 0)
    assert np.array_equal(by_id[:-5], expected)


def test_quiet_aligned_is_quiet_with_the_aligned_walls_carried_to_the_face():
    a, q = scheme("quiet_aligned"), scheme("quiet")
    assert a.aligned_inclined_walls and a.return_to_ducts
    assert dataclasses.replace(a, name="quiet", aligned_inclined_walls=False, return_to_ducts=False) == q
    # The layers reach the face: aligned points within one support of it, none with the plain option.
    dx = 2.025e-4
    support = SUPPORT_OVER_DX * dx
    inner, outer, d, _ = upper_section_walls()
    for sch, expect in ((a, True), (dataclasses.replace(q, aligned_inclined_walls=True), False)):
        s = build_atomizer_scene("AG6", dx, scheme=sch).scene
        walls = s.positions[(s.kind == KIND_CODES["wall"]) & (s.group == 2)]
        near_face = walls[(walls[:, 0] > -support) & (walls[:, 0] < 0)]
        on_lines = (np.abs(distance_to_line(near_face, inner, d) - 0.5 * dx) < 1e-9) | \
                   (np.abs(distance_to_line(near_face, outer, d) - 0.5 * dx) < 1e-9)
        assert bool(on_lines.any()) == expect
