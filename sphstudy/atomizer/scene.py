"""The particle scene of a Table 2 case: ducts, entrainment slits, cavity, walls and buffers.

Each duct is filled on its own lattice, aligned with its walls, in its own visibility group
(``Scene.group``): the liquid and gas never interact through the 0.1 mm separator of the
parallel nozzle, which is thinner than one kernel support at every affordable resolution.
A duct's wall layers belong to the duct and are seen by its fluid only; the cavity (group 0)
has its own walls (the nozzle face and the slip side walls). Where a separator is thinner
than dx, the cavity sees no wall at its tip, only the ducts' fluid on either side: the
separator is below the resolution there, and it still separates the ducts inside the nozzle.
Duct fluid joins the cavity's group when it leaves the nozzle (x > 0).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from ..cases.fluids import gas_phase, liquid_phase
from ..cases.table import FLUIDS, NOZZLES, Case, case as table_case
from ..config import KIND_CODES, InflowSpec, Numerics, OpenBoundaries, OutletSpec, Scene, SliceTerms
from .nozzle import HOOP_LENGTH_DIAMETERS, Duct, NozzleGeometry, nozzle_geometry
from .schemes import ATOMIZER_NUMERICS, DEFAULT_SCHEME, Scheme, scheme as named_scheme  # noqa: F401 (re-export)

#: Least outward speed of outflow particles, as a fraction of the entrainment velocity.
OUTLET_MIN_SPEED_RATIO = 0.1
#: Length of the liquid jet already out of the nozzle at t = 0, in D_l: it spares the start-up
#: time the 0.7 m/s liquid needs to leave the nozzle (beyond the paper, which does not say).
INITIAL_JET_DIAMETERS = 2.0


@dataclass
class AtomizerScene:
    """A built case: the Scene plus what the run needs to drive and sample it."""

    case: Case
    scene: Scene
    geometry: NozzleGeometry
    liquid_phase: int  # index of the liquid phase, -1 for a gas-only case
    duct_of_group: dict = field(default_factory=dict)  # group -> Duct (inlets, slits included)
    centre_velocity: dict = field(default_factory=dict)  # group -> profile centre value [m/s]
    min_resolution_note: str = ""
    scheme: Scheme | None = None

    @property
    def ramp_time(self) -> float:
        """Duration of the inflow ramp from rest [s] (0: the paper's impulsive start)."""
        return self.scheme.ramp_crossings * self.scheme.crossing_time(self.geometry.cavity_length)

    @property
    def dx(self) -> float:
        return self.scene.dx


def max_dx(nozzle: str) -> float:
    """The coarsest dx that represents the nozzle: 4 particles across D_l and 3 across the gas
    slot (its width across the flow) [m]."""
    nz = NOZZLES[nozzle]
    slot = nz["H_g"] * math.cos(math.radians(nz["angle_deg"]))
    return min(nz["D_l"] / 4, slot / 3)


def inflow_velocity(duct: Duct, n: np.ndarray, centre: float) -> np.ndarray:
    """(m, 2) prescribed velocity at local coordinate n across the duct."""
    return np.outer(centre * duct.velocity_shape(n), duct.direction)


def _global_lattice(lo: np.ndarray, hi: np.ndarray, dx: float) -> np.ndarray:
    """Points ((i + 1/2) dx, (j + 1/2) dx) in the box [lo, hi]: one lattice for every region, so
    that ducts, slits and cavity meet without a seam (a seam leaves sum_b V_b grad W != 0,
    which p_back turns into a force on the light gas)."""
    i = np.arange(int(np.floor(lo[0] / dx)) - 1, int(np.ceil(hi[0] / dx)) + 1)
    j = np.arange(int(np.floor(lo[1] / dx)) - 1, int(np.ceil(hi[1] / dx)) + 1)
    X, Y = np.meshgrid((i + 0.5) * dx, (j + 0.5) * dx, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel()])
    keep = np.all((pts >= lo) & (pts <= hi), axis=1)
    return pts[keep]


def _aligned_wall_layers(section: Duct, x_from: float, dx: float, support: float) -> np.ndarray:
    """Wall points of an inclined section on lines parallel to its two walls, spacing dx along
    and across (the first line half a spacing behind each wall), from x = x_from to the face."""
    layers = int(math.ceil(support / dx))
    offsets = (np.arange(layers) + 0.5) * dx
    n = np.concatenate([-offsets, section.width + offsets])
    d, e = np.asarray(section.direction), section.normal
    # Every s whose point on any of the lines can lie in x_from <= x < 0 (the origin is on the
    # face, x = 0, so x = s d_x + n e_x).
    reach = [(x_from - nn * e[0]) / d[0] for nn in n] + [(-nn * e[0]) / d[0] for nn in n]
    s = (np.arange(int(np.floor(min(reach) / dx)) - 1, int(np.ceil(max(reach) / dx)) + 1) + 0.5) * dx
    S, N = np.meshgrid(s, n, indexing="ij")
    pts = section.to_global(S.ravel(), N.ravel())
    return pts[(pts[:, 0] >= x_from) & (pts[:, 0] < 0.0)]


def _wall_hole_centres(walls: np.ndarray, members: np.ndarray, duct: Duct, x_from: float, dx: float,
                       support: float) -> np.ndarray:
    """Points to add to a duct's wall where its particles leave a hole: where aligned layers meet
    the lattice's walls (at the bend, the wall body's reflex corner, the start-up's pressure
    waves carried a top-row gas particle through a gap of 0.82 dx radius between the lattice's
    last column and the aligned layers' first: AG6 at 0.2025 mm, 0.48 ms). A square lattice's
    largest empty circle has radius dx / sqrt 2 = 0.707 dx; a point goes at the centre of every
    empty circle (of wall and fluid: the circumcircles of their Delaunay triangles) wider than
    0.72 dx, largest first, centred within 2 dx of the fluid (the band a fluid particle must cross;
    one support out, where the layers end, the wall body's edge is ragged by construction), from
    one support before x_from to the face."""
    depth = min(2.0 * dx, support - dx)
    fixed = np.concatenate([walls, members])
    fixed = fixed[(fixed[:, 0] >= x_from - 2 * support) & (fixed[:, 0] < support)]
    fluid_tree = cKDTree(members)
    added = np.zeros((0, 2))
    while True:
        pts = np.concatenate([fixed, added])
        tri = Delaunay(pts)
        a, b, c = (pts[tri.simplices[:, k]] for k in range(3))
        # Circumcentre of each triangle (a, b, c), relative to a.
        ba, ca = b - a, c - a
        den = 2.0 * (ba[:, 0] * ca[:, 1] - ba[:, 1] * ca[:, 0])
        ok = np.abs(den) > 1e-12 * dx * dx
        b2, c2 = (ba**2).sum(axis=1), (ca**2).sum(axis=1)
        ux = np.where(ok, (ca[:, 1] * b2 - ba[:, 1] * c2) / np.where(ok, den, 1.0), 0.0)
        uy = np.where(ok, (ba[:, 0] * c2 - ca[:, 0] * b2) / np.where(ok, den, 1.0), 0.0)
        radius = np.hypot(ux, uy)
        centre = a + np.column_stack([ux, uy])
        wide = ok & (radius > 0.72 * dx) & (centre[:, 0] >= x_from - support) & (centre[:, 0] < 0.0)
        if wide.any():
            idx = np.flatnonzero(wide)
            to_fluid = fluid_tree.query(centre[idx], k=1)[0]
            inside = duct.contains(centre[idx], eps=1e-9 * dx)
            idx = idx[(to_fluid >= 0.5 * dx) & (to_fluid <= depth) & ~inside]
        else:
            idx = np.zeros(0, dtype=int)
        if len(idx) == 0:
            return added
        best = idx[np.argmax(radius[idx])]
        added = np.concatenate([added, centre[best][None, :]])


def _duct_particles(duct: Duct, dx: float, support: float, buffer_len: float,
                    aligned_inclined_walls: bool = False, aligned_to_face: bool = False) -> dict:
    """A duct on the global lattice: fluid, the inflow buffer upstream of x = x_stop - length
    (its inlet section runs along x), and the wall layers (points outside the duct within one
    support of its particles). With ``aligned_inclined_walls`` an inclined exit section's wall
    layers lie on lines parallel to its walls instead of the lattice's staircase."""
    x0 = duct.x_stop - duct.length - buffer_len
    # The inlet section runs along x from the face's x = 0, so s = x there.
    corners = [duct.to_global(np.array([x0, x0, duct.x_stop, duct.x_stop]), np.array([0.0, duct.width, 0.0, duct.width]))]
    if duct.exit_section is not None:
        e = duct.exit_section
        corners.append(e.to_global(np.array([-e.length, 0.0, 0.0, -e.length]), np.array([0.0, 0.0, e.width, e.width])))
    corners = np.concatenate(corners)
    lo = corners.min(axis=0) - 2 * support
    hi = corners.max(axis=0) + 2 * support
    hi[0] = min(hi[0], 0.0)
    pts = _global_lattice(lo, hi, dx)
    upstream = pts[:, 0] >= x0
    # Points on a wall line are left to the wall on both sides, so that the duct is
    # mirror-symmetric whatever dx.
    band = duct.contains(pts, eps=1e-9 * dx) & upstream
    members = pts[band]
    rest = ~band & (pts[:, 0] < 0) & upstream
    near = np.zeros(len(pts), dtype=bool)
    if rest.any():
        near[rest] = cKDTree(members).query(pts[rest], k=1, distance_upper_bound=support)[0] < support
    buffer = band & (pts[:, 0] < x0 + buffer_len)
    kind = np.full(len(pts), -1)
    kind[band] = KIND_CODES["fluid"]
    kind[buffer] = KIND_CODES["inflow"]
    kind[near] = KIND_CODES["wall"]
    if aligned_inclined_walls and duct.exit_section is not None:
        # A lattice wall along an inclined wall is a staircase, rough at the particle scale: the
        # flow past it is agitated (AG6 at 0.3 mm over 1-3 ms: the particles' velocity about
        # their neighbours' mean 0.08 U_g in the straight section, 0.37-0.45 U_g in the inclined
        # one; docs/open_flows.md). Its strips behind the two walls, from the bend to one support
        # before the face, take aligned layers instead. Carried to the face, they let cavity gas
        # behind the inner lip at the start (measured at 0.4 and 0.2025 mm), so the face's
        # support keeps the lattice's walls, unless that gas retakes its duct's group behind the
        # face (``aligned_to_face``, with Scheme.return_to_ducts). A lattice point of a strip is
        # replaced where an aligned point lies within 0.75 dx (every point of the strip's inside
        # has one within dx / sqrt 2), the others stay; an aligned point nearer than dx / 2 to a
        # kept point is left out.
        e = duct.exit_section
        _, n_e = e.local(pts)
        strip = near & (pts[:, 0] >= duct.x_stop) & (((n_e < 0) & (n_e >= -support)) |
                                                     ((n_e > e.width) & (n_e <= e.width + support)))
        aligned = _aligned_wall_layers(e, duct.x_stop, dx, support)
        if not aligned_to_face:
            aligned = aligned[aligned[:, 0] < -support]
        covered = cKDTree(aligned).query(pts[strip], k=1, distance_upper_bound=0.75 * dx)[0] < 0.75 * dx
        kind[np.flatnonzero(strip)[covered]] = -1
        kept = pts[kind >= 0]
        clear = cKDTree(kept).query(aligned, k=1, distance_upper_bound=0.5 * dx)[0] >= 0.5 * dx
        near_fluid = cKDTree(members).query(aligned, k=1, distance_upper_bound=support)[0] < support
        aligned = aligned[clear & near_fluid & ~duct.contains(aligned, eps=-1e-9 * dx)]
        holes = _wall_hole_centres(np.concatenate([pts[kind == KIND_CODES["wall"]], aligned]), members, duct,
                                   duct.x_stop, dx, support)
        extra = np.concatenate([aligned, holes])
        pts = np.concatenate([pts, extra])
        kind = np.concatenate([kind, np.full(len(extra), KIND_CODES["wall"])])
        band = np.concatenate([band, np.zeros(len(extra), dtype=bool)])
    keep = kind >= 0
    return {"pos": pts[keep], "kind": kind[keep], "inside": band[keep], "edge_x": x0 + buffer_len}


def _duct_mouths(geo: NozzleGeometry) -> tuple:
    """(group, y_lo, y_hi) [m] of each duct's band on the face x = 0 (the slits are left out:
    they have no walls of their own, and the cavity's walls hold their edges)."""
    mouths = []
    for duct in geo.ducts:
        sec = duct.exit_section if duct.exit_section is not None else duct
        d, e = np.asarray(sec.direction), sec.normal
        # The origin lies on the face, so the wall line n meets x = 0 at s = -n e_x / d_x.
        ys = [sec.origin[1] + (-n * e[0] / d[0]) * d[1] + n * e[1] for n in (0.0, sec.width)]
        mouths.append((int(duct.group), float(min(ys)), float(max(ys))))
    return tuple(mouths)


def duct_velocity(duct: Duct, points: np.ndarray, centre: float) -> np.ndarray:
    """(m, 2) developed-flow velocity at points of a duct (each section its own profile; the
    exit section's centre velocity scaled by the flow-rate ratio of the sections)."""
    out = np.zeros((len(points), 2))
    for section, mask in duct.section_of(points):
        _, n = section.local(points[mask])
        scale = section.bulk_velocity / duct.bulk_velocity
        out[mask] = inflow_velocity(section, n, centre * scale)
    return out


def build_atomizer_scene(name: str, dx: float, numerics: Numerics | None = None,
                         initial_jet_diameters: float = INITIAL_JET_DIAMETERS,
                         scheme: Scheme | str = DEFAULT_SCHEME) -> AtomizerScene:
    """The scene of Table 2 case ``name`` at particle spacing ``dx`` [m], with the outlet and
    start of ``scheme`` (schemes.py); ``numerics`` overrides the scheme's.  With an inflow ramp
    every particle starts at rest (the run ramps the buffers' velocity, AtomizerRun.set_inflow);
    the buffers' wall velocity holds the final inflow profile."""
    sch = named_scheme(scheme) if isinstance(scheme, str) else scheme
    c = table_case(name)
    limit = max_dx(c.nozzle)
    if not (isinstance(dx, (int, float)) and math.isfinite(dx) and 0 < dx <= limit):
        raise ValueError(f"dx = {dx!r} m is out of range for the {c.nozzle} nozzle: allowed (0, {limit:g}] m "
                         "(4 particles across D_l and 3 across the gas slot)")
    numerics = numerics or sch.numerics
    at_rest = sch.ramp_crossings > 0
    support = numerics.support_over_dx * dx
    layers = int(math.ceil(numerics.support_over_dx))
    buffer_len = (layers + 1) * dx
    liq = FLUIDS[c.liquid] if c.liquid else None
    geo = nozzle_geometry(c.nozzle, c.U_gas, liq["U"] if liq else None)
    gas = gas_phase()
    if sch.gas_artificial_viscosity > 0:
        h_s = support / 3.0 if numerics.kernel == "quintic" else support / 2.0
        gas = dataclasses.replace(gas, mu=gas.mu + gas.rho0 * sch.gas_artificial_viscosity * gas.c * h_s / 8.0)
    phases = (gas,) if liq is None else (gas, liquid_phase(liq, c.liquid))
    phase_index = {"gas": 0, "liquid": 1}

    pos, vel, wall_vel, phase, kind, group = [], [], [], [], [], []

    def add(p, v, ph, kd, g, wv=None):
        m = len(p)
        pos.append(p)
        vel.append(v)
        wall_vel.append(np.zeros((m, 2)) if wv is None else wv)
        phase.append(np.full(m, ph))
        kind.append(np.asarray(kd) if np.ndim(kd) else np.full(m, kd))
        group.append(np.full(m, g))

    inflows, duct_of_group, centre = [], {}, {}
    for duct in geo.ducts:
        d = _duct_particles(duct, dx, support, buffer_len, sch.aligned_inclined_walls,
                            aligned_to_face=sch.return_to_ducts)
        fluid = d["kind"] == KIND_CODES["fluid"]
        inlet = fluid & (d["pos"][:, 0] < duct.x_stop)
        if sch.inflow_profile_on_lattice and duct.profile == "power7":
            # The no-slip walls act half a spacing beyond the outermost rows (README: duct widths).
            _, n_rows = duct.local(d["pos"][inlet])
            duct = dataclasses.replace(duct, profile_n0=float(n_rows.min()) - 0.5 * dx,
                                       profile_width=float(n_rows.max() - n_rows.min()) + dx)
        if duct.profile == "parabolic":
            # The centre plane of a laminar pipe flow: u = 2 U (1 - r^2 / R^2).
            u_c = 2.0 * duct.bulk_velocity
        else:
            # Scaled so that the lattice carries the bulk flow rate U width exactly: the flux
            # through a cross-section of the inlet section is dx^2 sum_i u_i / its length.
            _, n_in = duct.local(d["pos"][inlet])
            length_in = duct.x_stop - (d["edge_x"])
            u_c = duct.bulk_velocity * duct.width * length_in / (dx**2 * duct.velocity_shape(n_in).sum())
        centre[duct.group] = u_c
        duct_of_group[duct.group] = duct
        v = duct_velocity(duct, d["pos"], u_c) * d["inside"][:, None]
        ph = phase_index[duct.phase]
        is_buffer = d["kind"] == KIND_CODES["inflow"]
        add(d["pos"], 0.0 * v if at_rest else v, ph, d["kind"], duct.group, np.where(is_buffer[:, None], v, 0.0))
        inflows.append(InflowSpec(duct.group, (d["edge_x"], duct.origin[1]), duct.direction, buffer_len))
    for slit in geo.slits:
        box_lo = np.array([-buffer_len, slit.origin[1]])
        box_hi = np.array([0.0, slit.origin[1] + slit.width])
        p = _global_lattice(box_lo, box_hi, dx)
        p = p[(p[:, 1] > box_lo[1] + 1e-9 * dx) & (p[:, 1] < box_hi[1] - 1e-9 * dx)]
        v = np.tile([slit.bulk_velocity, 0.0], (len(p), 1))
        add(p, 0.0 * v if at_rest else v, 0, KIND_CODES["inflow"], slit.group, v)
        centre[slit.group] = slit.bulk_velocity
        duct_of_group[slit.group] = slit
        inflows.append(InflowSpec(slit.group, tuple(slit.origin), (1.0, 0.0), buffer_len))

    # Cavity (group 0): gas at rest, the first jet length of liquid, the outflow buffer.
    x_out = geo.cavity_length
    x_end = x_out + buffer_len
    y_max = float(geo.cavity_half_height(x_end)) + (layers + 1) * dx
    xs = (np.arange(-layers, int(math.ceil(x_end / dx)) + layers) + 0.5) * dx
    n_y = int(math.ceil(y_max / dx))
    ys = (np.arange(-n_y, n_y) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    lat = np.column_stack([X.ravel(), Y.ravel()])
    half = geo.cavity_half_height(lat[:, 0])
    in_cavity = (lat[:, 0] > 0) & (lat[:, 0] < x_end) & (np.abs(lat[:, 1]) < half)
    cav = lat[in_cavity]
    cav_kind = np.where(cav[:, 0] < x_out, KIND_CODES["fluid"], KIND_CODES["outflow"])
    u_e = geo.slits[0].bulk_velocity
    min_speed = OUTLET_MIN_SPEED_RATIO * u_e
    cav_wall_vel = np.where((cav_kind == KIND_CODES["outflow"])[:, None], [min_speed, 0.0], 0.0)
    cav_phase = np.zeros(len(cav), dtype=int)
    cav_vel = cav_wall_vel.copy()
    if liq is not None:
        r_l = NOZZLES[c.nozzle]["D_l"] / 2
        jet = (cav[:, 0] < initial_jet_diameters * 2 * r_l) & (np.abs(cav[:, 1]) < r_l)
        cav_phase[jet] = 1
        cav_vel[jet] = [0.0 if at_rest else liq["U"], 0.0]
    pos.append(cav)
    vel.append(cav_vel)
    wall_vel.append(cav_wall_vel)
    phase.append(cav_phase)
    kind.append(cav_kind)
    group.append(np.zeros(len(cav), dtype=int))

    # Cavity walls: lattice points outside the cavity and outside the fluid of every duct and
    # slit (points on a duct's wall line are cavity walls: the tip of a separator thinner than
    # dx is one wall row for the cavity), within one support of the cavity's particles.
    cand = lat[~in_cavity & (lat[:, 0] < x_end + layers * dx)]
    blocked = np.zeros(len(cand), dtype=bool)
    for duct in geo.ducts + geo.slits:
        blocked |= duct.contains(cand, eps=1e-9 * dx)
    cand = cand[~blocked]
    near = cKDTree(cav).query(cand, k=1, distance_upper_bound=support)[0] < support
    walls = cand[near]
    side = np.abs(walls[:, 1]) >= geo.cavity_half_height(walls[:, 0]) - 1e-12
    add(walls, np.zeros((len(walls), 2)), 0, np.where(side, KIND_CODES["slip_wall"], KIND_CODES["wall"]), 0)

    if sch.outlet == "characteristic":
        outlet = OutletSpec((x_out, 0.0), (1.0, 0.0), buffer_len, characteristic=True,
                            relax_time=sch.outlet_relax_crossings * sch.crossing_time(geo.cavity_length))
    else:
        outlet = OutletSpec((x_out, 0.0), (1.0, 0.0), buffer_len, min_speed)
    positions = np.concatenate(pos)
    lo = positions.min(axis=0) - 2 * support
    hi = positions.max(axis=0) + 2 * support
    hi[0] += 2 * support  # room for outflow particles between removals
    rho_g = gas.rho0
    p_back = sch.p_back_over_dynamic * rho_g * c.U_gas**2
    nz = NOZZLES[c.nozzle]
    slice_terms = SliceTerms(hoop="paper" if liq is not None else "off", cylindrical_viscosity=True,
                             axis_y=0.0, x_origin=0.0, hoop_length=HOOP_LENGTH_DIAMETERS * nz["D_l"])
    scene = Scene(
        name=c.name, dx=dx, domain_lo=tuple(lo), domain_hi=tuple(hi), phases=phases,
        positions=positions, velocities=np.concatenate(vel), phase=np.concatenate(phase).astype(np.int32),
        kind=np.concatenate(kind).astype(np.int32), wall_velocity=np.concatenate(wall_vel),
        p_back=p_back, numerics=numerics, slice_terms=slice_terms,
        group=np.concatenate(group).astype(np.int32),
        open_boundaries=OpenBoundaries(tuple(inflows), outlet, release_x=0.0,
                                       mouths=_duct_mouths(geo) if sch.return_to_ducts else (),
                                       return_depth=0.5 * dx))
    return AtomizerScene(c, scene, geo, 1 if liq is not None else -1, duct_of_group, centre, scheme=sch)
