"""Scene descriptions: frozen dataclasses validated when built.

Every parameter is declared once, with its unit and allowed range; a violation raises
``ValueError`` naming the field, the value and the range, before anything is computed.
The user's config is never mutated: derived quantities live in :mod:`sphstudy.derived`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
import numpy as np

KERNELS = ("quintic", "wendland_c2")
PRESSURE_GRADIENTS = ("symmetric", "difference")
VISCOSITIES = ("macia2011", "morris1997")
VISCOSITY_MEANS = ("density_weighted", "harmonic")
INTERFACE_PRESSURES = ("density_weighted", "sum")
LATTICES = ("square", "hex")
KIND_CODES = {"fluid": 0, "wall": 1, "slip_wall": 2, "inflow": 3, "outflow": 4}
#: Most cells (one kernel support wide) the neighbour search's grid may have over a domain:
#: 1e8 cells of 8-byte heads, 0.8 GB, far beyond any scene here (the quick atomizer preset's
#: has 6e4).
MAX_CELLS = 1e8


def _check_range(owner: str, name: str, value: float, lo: float | None = None, hi: float | None = None,
                 lo_open: bool = False, unit: str = "") -> None:
    """Raise ValueError naming ``owner.name`` if value is not finite or outside [lo, hi]."""
    bad = not (isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, (bool, np.bool_))
               and math.isfinite(float(value)))
    if not bad and lo is not None:
        bad = value <= lo if lo_open else value < lo
    if not bad and hi is not None:
        bad = value > hi
    if bad:
        left = "(" if lo_open or lo is None else "["
        right = ")" if hi is None else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        u = f" {unit}" if unit else ""
        raise ValueError(f"{owner}.{name} = {value!r}{u} is out of range: allowed {left}{lo_s}, {hi_s}{right}{u} "
                         "(finite)")


def _check_pair(owner: str, name: str, value, unit: str = "") -> None:
    """Raise ValueError unless value is a pair of finite numbers."""
    if not (isinstance(value, (tuple, list, np.ndarray)) and len(value) == 2):
        raise ValueError(f"{owner}.{name} = {value!r} must be a pair (x, y){' in ' + unit if unit else ''}")
    for d in range(2):
        _check_range(owner, f"{name}[{d}]", value[d], unit=unit)


def _check_unit_vector(owner: str, name: str, value) -> None:
    _check_pair(owner, name, value)
    length = math.hypot(float(value[0]), float(value[1]))
    if abs(length - 1.0) > 1e-6:
        raise ValueError(f"{owner}.{name} = {tuple(value)!r} must be a unit vector: its length is {length:g}, "
                         "allowed 1 (within 1e-6)")


def _check_int(owner: str, name: str, value, lo: int | None = None, hi: int | None = None) -> None:
    """Raise ValueError unless value is a whole number (int, not bool) in [lo, hi]."""
    if not isinstance(value, (int, np.integer)) or isinstance(value, (bool, np.bool_)):
        lo_s = "-inf" if lo is None else lo
        hi_s = "inf" if hi is None else hi
        raise ValueError(f"{owner}.{name} = {value!r} must be a whole number: allowed integers in [{lo_s}, {hi_s}]")
    _check_range(owner, name, value, lo, hi)


def _check_name(owner: str, value) -> None:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{owner}.name = {value!r} must be a non-empty string")


@dataclass(frozen=True)
class Phase:
    """A fluid phase with its Tait equation of state (paper Eq. 8)."""

    name: str
    rho0: float  # reference density [kg/m^3]
    c: float  # (artificial) speed of sound [m/s]
    mu: float  # dynamic viscosity [Pa s]
    gamma: float = 7.0  # polytropic exponent [-]
    sigma: float = 0.0  # surface tension coefficient [N/m]

    def __post_init__(self) -> None:
        owner = f"Phase({self.name!r})"
        _check_name("Phase", self.name)
        _check_range(owner, "rho0", self.rho0, 0, None, lo_open=True, unit="kg/m^3")
        _check_range(owner, "c", self.c, 0, None, lo_open=True, unit="m/s")
        _check_range(owner, "mu", self.mu, 0, None, unit="Pa s")
        _check_range(owner, "gamma", self.gamma, 1, 20)
        _check_range(owner, "sigma", self.sigma, 0, None, unit="N/m")


@dataclass(frozen=True)
class Numerics:
    """Discretisation choices; the defaults are the paper's."""

    kernel: str = "quintic"
    support_over_dx: float = 3.0  # kernel cut-off radius / dx (the paper's h = 3 dx)
    # eta of Eq. 7 in units of the smoothing length h_s (support / 3 for the quintic). It only
    # guards r -> 0, which particles kept apart by pressure never reach; the paper's 0.1 h
    # lowers the effective viscosity by about 0.5 % (0.1 h_s) to 8 % (0.1 x the 3 dx support),
    # measured on the poiseuille case, so the default is 0.01 h_s.
    eta_over_h: float = 0.01
    viscosity: str = "macia2011"  # the paper's Eq. 7 (K = 8), or Morris et al. 1997
    viscous_K: float = 8.0  # Eq. 7 prefactor, 2 (d + 2) in 2D
    # Inter-particle viscosity of two phases: the paper's (rho_a mu_b + rho_b mu_a) / (rho_a +
    # rho_b), or the harmonic mean that keeps the shear stress continuous across an interface.
    viscosity_mean: str = "density_weighted"
    # Pressure of a pair across an interface: Hu & Adams 2006's density-weighted mean (default;
    # the paper's plain sum flings gas off the liquid at a density ratio of 1000) or "sum".
    interface_pressure: str = "density_weighted"
    # Least plain |grad C| h_s of a particle whose own normal enters the curvature (below it the
    # particle keeps its delta and takes its neighbours' normal and curvature).
    interface_threshold: float = 0.05
    # Kernel averages of the interface normals before the curvature. One leaves the lattice's
    # direction noise correlated with the delta, a curvature bias that grows with resolution
    # (Laplace +6.1, +5.7, +8.6 % at R = 10, 20, 40 dx); four: +3.6, +1.9, +1.6 %. Each pass
    # also multiplies the curvature of an interface wave of wavelength 10 dx by 0.91 (16 dx: 0.96).
    normal_smoothing_passes: int = 4
    cfl_acoustic: float = 0.25  # dt <= C h_s / (c + |u|max)
    cfl_viscous: float = 0.125  # dt <= C h_s^2 / nu
    cfl_force: float = 0.25  # dt <= C sqrt(h_s / |a|max)
    cfl_capillary: float = 0.25  # dt <= C sqrt(rho_mean h_s^3 / (2 pi sigma))
    # Particle shifting coefficient A (beyond the paper; 0 = off and compiled out):
    # dr = -A h_s |u|max dt sum_b V_b grad W_ab after each step.
    shifting: float = 0.0
    # Acoustic dissipation (beyond the paper; 0 = off and compiled out): the slope eta of the
    # limiter of Zhang, Hu & Adams 2017's low-dissipation Riemann pair pressure between fluid
    # particles of one phase, beta = min(eta max(dU, 0), c) (they use 3).
    riemann_dissipation: float = 0.0
    # Scale it with Balsara's switch |div u| / (|div u| + |curl u|) (1995), which spares shear
    # layers: without it the mixing layer's growth rate fell 17 % at 5 particles across delta.
    riemann_switch: bool = True
    # Transport-velocity formulation (beyond the paper; 0 = off, no pass): particles are
    # advected at u + (dt/2) a_b, the push of a background pressure F rho0 c^2 of their phase,
    # which never enters the momentum (Adami, Hu & Adams 2013; they take F = 1). This is F.
    transport_velocity: float = 0.0
    # Pair pressure of the momentum equation: "symmetric", p_a + p_b (the paper's Eq. 7), or
    # "difference", p_b - p_a, in which a uniform pressure does not act (see fluid_passes.hpp).
    pressure_gradient: str = "symmetric"
    # EDAC (beyond the paper; 0 = off, no pass): the fluid's pressure evolves by
    # dp/dt = -rho c^2 div u + (alpha h_s c / 8) lap p instead of following the summation density
    # through Eq. 8 (Ramachandran & Puri 2019, who use alpha = 0.5). This is alpha.
    edac: float = 0.0
    reorder_interval: int = 16  # least steps between reorderings by cell (0: never)
    neighbor_skin: float = 0.3  # Verlet skin of the neighbour lists [dx]
    max_speed: float = 0.0  # blow-up threshold [m/s]; 0: 10 x the largest speed of sound

    def __post_init__(self) -> None:
        if self.kernel not in KERNELS:
            raise ValueError(f"Numerics.kernel = {self.kernel!r} is unknown: allowed {', '.join(KERNELS)}")
        if self.viscosity not in VISCOSITIES:
            raise ValueError(f"Numerics.viscosity = {self.viscosity!r} is unknown: allowed {', '.join(VISCOSITIES)}")
        if self.viscosity_mean not in VISCOSITY_MEANS:
            raise ValueError(f"Numerics.viscosity_mean = {self.viscosity_mean!r} is unknown: allowed "
                             f"{', '.join(VISCOSITY_MEANS)}")
        if self.interface_pressure not in INTERFACE_PRESSURES:
            raise ValueError(f"Numerics.interface_pressure = {self.interface_pressure!r} is unknown: allowed "
                             f"{', '.join(INTERFACE_PRESSURES)}")
        if self.pressure_gradient not in PRESSURE_GRADIENTS:
            raise ValueError(f"Numerics.pressure_gradient = {self.pressure_gradient!r} is unknown: allowed "
                             f"{', '.join(PRESSURE_GRADIENTS)}")
        _check_range("Numerics", "support_over_dx", self.support_over_dx, 1.5, 6.0)
        _check_range("Numerics", "interface_threshold", self.interface_threshold, 0.0, 1.0, lo_open=True)
        _check_int("Numerics", "normal_smoothing_passes", self.normal_smoothing_passes, 1, 10)
        _check_range("Numerics", "eta_over_h", self.eta_over_h, 0.0, 1.0)
        _check_range("Numerics", "viscous_K", self.viscous_K, 0.0, None, lo_open=True)
        # Up to 10: far beyond the explicit stability limits on purpose, so that `sphstudy stress`
        # and the blow-up test can find where runs fail.
        for name in ("cfl_acoustic", "cfl_viscous", "cfl_force", "cfl_capillary"):
            _check_range("Numerics", name, getattr(self, name), 0.0, 10.0, lo_open=True)
        _check_range("Numerics", "shifting", self.shifting, 0.0, 100.0)
        _check_range("Numerics", "riemann_dissipation", self.riemann_dissipation, 0.0, 100.0)
        _check_range("Numerics", "transport_velocity", self.transport_velocity, 0.0, 100.0)
        _check_range("Numerics", "edac", self.edac, 0.0, 10.0)
        _check_range("Numerics", "neighbor_skin", self.neighbor_skin, 0.0, 3.0)
        _check_int("Numerics", "reorder_interval", self.reorder_interval, 0, 10_000)
        _check_range("Numerics", "max_speed", self.max_speed, 0.0, None, unit="m/s")


HOOP_FORMS = ("off", "paper", "consistent")


@dataclass(frozen=True)
class SliceTerms:
    """The 3D terms of a 2D slice through the axis of an axisymmetric flow (paper Eqs. 10-12).

    ``hoop``: the artificial hoop surface tension of Eq. 10, "paper" (sigma / |y|) or
    "consistent" (the second principal curvature n_y / y), or "off". ``cylindrical_viscosity``:
    the extra terms of the cylindrical Laplacian (Eqs. 11-12). Both are damped by
    eps_y = 1 - exp(-y^2 / h^2), h the kernel support, and the hoop term by
    eps_x = (1 - x / L_c)^0.2 on 0 <= x <= L_c (x from ``x_origin``), zero beyond;
    ``hoop_length`` = L_c [m], 0 meaning eps_x = 1 everywhere (periodic test cases).
    (The eps_y of the paper uses h = 3 dx, its kernel cut-off: ``axis_damping_over_dx``.)
    """

    hoop: str = "off"
    cylindrical_viscosity: bool = False
    axis_y: float = 0.0  # [m]
    x_origin: float = 0.0  # [m]
    hoop_length: float = 0.0  # [m]
    # h of eps_y in units of dx: the paper's h = 3 dx. A smaller h switches the terms off over a
    # thinner band around the axis (see hagen_poiseuille).
    axis_damping_over_dx: float = 3.0

    def __post_init__(self) -> None:
        _check_range("SliceTerms", "axis_damping_over_dx", self.axis_damping_over_dx, 0.0, 10.0, lo_open=True)
        if not isinstance(self.cylindrical_viscosity, (bool, np.bool_)):
            raise ValueError(f"SliceTerms.cylindrical_viscosity = {self.cylindrical_viscosity!r} must be True or False")
        if self.hoop not in HOOP_FORMS:
            raise ValueError(f"SliceTerms.hoop = {self.hoop!r} is unknown: allowed {', '.join(HOOP_FORMS)}")
        _check_range("SliceTerms", "axis_y", self.axis_y, unit="m")
        _check_range("SliceTerms", "x_origin", self.x_origin, unit="m")
        _check_range("SliceTerms", "hoop_length", self.hoop_length, 0.0, None, unit="m")


@dataclass(frozen=True)
class InflowSpec:
    """A velocity inlet: Kind "inflow" particles of visibility ``group`` that become fluid when
    they cross the plane through ``origin`` [m] normal to ``direction``; ``length`` [m] is the
    buffer's depth (at least one kernel support)."""

    group: int
    origin: tuple[float, float]
    direction: tuple[float, float]
    length: float

    def __post_init__(self) -> None:
        _check_int("InflowSpec", "group", self.group, 0, None)
        _check_pair("InflowSpec", "origin", self.origin, "m")
        _check_unit_vector("InflowSpec", "direction", self.direction)
        _check_range("InflowSpec", "length", self.length, 0.0, None, lo_open=True, unit="m")


@dataclass(frozen=True)
class OutletSpec:
    """An outlet: fluid crossing the plane through ``origin`` [m] along ``direction`` becomes
    Kind "outflow" and is removed ``length`` [m] beyond it.

    ``characteristic`` False: the paper's constant-pressure (p_back) outlet, outflow particles
    frozen at their outward speed, at least ``min_speed`` [m/s]. True: a non-reflecting,
    bidirectional outlet whose buffer takes the outgoing characteristic of the fluid beside it,
    with the mean outward speed relaxed over ``relax_time`` [s] (cpp/.../open_boundaries.hpp).
    """

    origin: tuple[float, float]
    direction: tuple[float, float]
    length: float
    min_speed: float = 0.0
    characteristic: bool = False
    relax_time: float = 0.0

    def __post_init__(self) -> None:
        _check_pair("OutletSpec", "origin", self.origin, "m")
        _check_unit_vector("OutletSpec", "direction", self.direction)
        _check_range("OutletSpec", "length", self.length, 0.0, None, lo_open=True, unit="m")
        _check_range("OutletSpec", "min_speed", self.min_speed, 0.0, None, unit="m/s")
        if not isinstance(self.characteristic, (bool, np.bool_)):
            raise ValueError(f"OutletSpec.characteristic = {self.characteristic!r} must be True or False")
        if self.characteristic:
            _check_range("OutletSpec", "relax_time", self.relax_time, 0.0, None, lo_open=True, unit="s")


def _is_mouth(m) -> bool:
    def real(v):
        return isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, (bool, np.bool_)) \
            and math.isfinite(float(v))
    return (isinstance(m, tuple) and len(m) == 3 and isinstance(m[0], (int, np.integer))
            and not isinstance(m[0], (bool, np.bool_)) and m[0] > 0 and real(m[1]) and real(m[2]) and m[1] < m[2])


@dataclass(frozen=True)
class OpenBoundaries:
    """Inlets, an outlet and the x [m] beyond which duct fluid joins group 0 (see
    ``Scene.group``)."""

    inflows: tuple[InflowSpec, ...] = ()
    outlet: OutletSpec | None = None
    release_x: float = math.inf
    # (group, y_lo, y_hi) [m] of each duct on the release plane: group-0 fluid more than
    # return_depth [m] behind the plane within a span takes that duct's group again.
    mouths: tuple[tuple[int, float, float], ...] = ()
    return_depth: float = 0.0

    def __post_init__(self) -> None:
        if not all(isinstance(b, InflowSpec) for b in self.inflows):
            raise ValueError(f"OpenBoundaries.inflows = {self.inflows!r} must be InflowSpec objects")
        if self.outlet is not None and not isinstance(self.outlet, OutletSpec):
            raise ValueError(f"OpenBoundaries.outlet = {self.outlet!r} must be an OutletSpec or None")
        if not (isinstance(self.release_x, (int, float, np.floating, np.integer)) and not math.isnan(self.release_x)
                and self.release_x != -math.inf):
            raise ValueError(f"OpenBoundaries.release_x = {self.release_x!r} m is out of range: allowed (-inf, inf] m")
        if not isinstance(self.mouths, tuple):
            raise ValueError(f"OpenBoundaries.mouths = {self.mouths!r} must be a tuple of (group, y_lo, y_hi)")
        for m in self.mouths:
            if not _is_mouth(m):
                raise ValueError(f"OpenBoundaries.mouths entry {m!r}: allowed (group > 0, y_lo, y_hi) with "
                                 "finite y_lo < y_hi [m]")
        if self.mouths and not math.isfinite(self.release_x):
            raise ValueError("OpenBoundaries.mouths need a finite release_x [m]")
        _check_range("OpenBoundaries", "return_depth", self.return_depth, 0.0, None, unit="m")


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything the solver needs: geometry, phases, particles, forcing and numerics.

    Particle arrays: ``positions`` and ``velocities`` (n, 2) in m and m/s; ``phase`` (n,) an index
    into ``phases``; ``kind`` (n,) one of :data:`KIND_CODES`' values; ``density`` (n,) the density
    each fluid particle should start at (masses are chosen so that the summation density of
    Eq. 5 reproduces it; None means each phase's rho0); ``wall_velocity`` (n, 2) the prescribed
    velocity of wall particles.
    """

    name: str
    dx: float  # particle spacing [m]
    domain_lo: tuple[float, float]  # [m]
    domain_hi: tuple[float, float]  # [m]
    phases: tuple[Phase, ...]
    positions: np.ndarray
    velocities: np.ndarray
    phase: np.ndarray
    kind: np.ndarray
    periodic: tuple[bool, bool] = (False, False)
    density: np.ndarray | None = None
    wall_velocity: np.ndarray | None = None
    p_back: float = 0.0  # background pressure [Pa]
    body_force: tuple[float, float] = (0.0, 0.0)  # [m/s^2]
    numerics: Numerics = field(default_factory=Numerics)
    lattice: str = "square"  # initial arrangement ("square" or "hex"), sets the wall volume
    slice_terms: SliceTerms = field(default_factory=SliceTerms)
    # Visibility group per particle (None: all 0, everything sees everything). Fluid of group
    # k > 0 sees fluid of group 0 and particles of group k only; walls of group k are seen by
    # group k only. This is how a nozzle wall thinner than the kernel support is represented.
    group: np.ndarray | None = None
    open_boundaries: OpenBoundaries = field(default_factory=OpenBoundaries)

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        o = f"Scene({self.name!r})"
        _check_name("Scene", self.name)
        _check_range(o, "dx", self.dx, 0.0, None, lo_open=True, unit="m")
        for name, cls in (("numerics", Numerics), ("slice_terms", SliceTerms), ("open_boundaries", OpenBoundaries)):
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"{o}.{name} = {getattr(self, name)!r} must be a {cls.__name__}")
        if not (isinstance(self.phases, (tuple, list)) and all(isinstance(p, Phase) for p in self.phases)):
            raise ValueError(f"{o}.phases = {self.phases!r} must be a tuple of Phase objects")
        _check_pair(o, "domain_lo", self.domain_lo, "m")
        _check_pair(o, "domain_hi", self.domain_hi, "m")
        if not (isinstance(self.periodic, (tuple, list)) and len(self.periodic) == 2
                and all(isinstance(v, (bool, np.bool_)) for v in self.periodic)):
            raise ValueError(f"{o}.periodic = {self.periodic!r} must be a pair of booleans (x, y)")
        _check_pair(o, "body_force", self.body_force, "m/s^2")
        cells = 1.0
        for d, axis in enumerate("xy"):
            if not self.domain_hi[d] > self.domain_lo[d]:
                raise ValueError(f"{o}.domain_hi[{axis}] = {self.domain_hi[d]} m must exceed "
                                 f"domain_lo[{axis}] = {self.domain_lo[d]} m")
            support = self.numerics.support_over_dx * self.dx
            if self.periodic[d] and self.domain_hi[d] - self.domain_lo[d] < 3 * support:
                raise ValueError(f"{o}: periodic length along {axis} is {self.domain_hi[d] - self.domain_lo[d]:g} m, "
                                 f"must be >= 3 kernel supports = {3 * support:g} m")
            cells *= (self.domain_hi[d] - self.domain_lo[d]) / support
        # The neighbour search keeps a grid of cells one support wide over the domain.
        if cells > MAX_CELLS:
            raise ValueError(f"{o}.dx = {self.dx!r} m is out of range for this domain: it makes {cells:.3g} cells of "
                             f"one kernel support, allowed at most {MAX_CELLS:.0e} (a larger dx or a smaller domain)")
        if self.lattice not in LATTICES:
            raise ValueError(f"{o}.lattice = {self.lattice!r} is unknown: allowed {', '.join(LATTICES)}")
        if not self.phases:
            raise ValueError(f"{o}.phases must name at least one phase")
        with_sigma = [p.name for p in self.phases if p.sigma > 0]
        if len(with_sigma) > 1:
            raise ValueError(f"{o}.phases: surface tension is set on {', '.join(with_sigma)}; set sigma on the "
                             "liquid only (sigma is that of its interface with the other phases)")
        if not (isinstance(self.positions, np.ndarray) and self.positions.ndim == 2):
            got = getattr(self.positions, "shape", type(self.positions).__name__)
            raise ValueError(f"{o}.positions must be an array of shape (n, 2), got {got}")
        n = len(self.positions)
        self._check_array("positions", self.positions, (n, 2))
        self._check_array("velocities", self.velocities, (n, 2))
        self._check_array("phase", self.phase, (n,), whole=True)
        self._check_array("kind", self.kind, (n,), whole=True)
        if self.density is not None:
            self._check_array("density", self.density, (n,))
            if np.any(self.density <= 0):
                i = int(np.argmax(self.density <= 0))
                raise ValueError(f"{o}.density[{i}] = {self.density[i]} kg/m^3 must be > 0")
        if self.wall_velocity is not None:
            self._check_array("wall_velocity", self.wall_velocity, (n, 2))
        if self.group is not None:
            self._check_array("group", self.group, (n,), whole=True)
            if np.any(self.group < 0):
                raise ValueError(f"{o}.group[{int(np.argmax(self.group < 0))}] must be >= 0")
        support = self.numerics.support_over_dx * self.dx
        inflow_groups = set()
        for k, b in enumerate(self.open_boundaries.inflows):
            if b.length < support:
                raise ValueError(f"{o}.open_boundaries.inflows[{k}].length = {b.length:g} m is out of range: "
                                 f"allowed >= the kernel support {support:g} m")
            inflow_groups.add(b.group)
        is_inflow = self.kind == KIND_CODES["inflow"]
        if np.any(is_inflow):
            groups = np.zeros(n, dtype=int) if self.group is None else self.group
            missing = set(np.unique(groups[is_inflow]).tolist()) - inflow_groups
            if missing:
                raise ValueError(f"{o}: inflow particles in group(s) {sorted(missing)} have no InflowSpec")
        bad = (self.phase < 0) | (self.phase >= len(self.phases))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(f"{o}.phase[{i}] = {self.phase[i]} is unknown: allowed 0..{len(self.phases) - 1} "
                             f"({', '.join(p.name for p in self.phases)})")
        bad = ~np.isin(self.kind, list(KIND_CODES.values()))
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(f"{o}.kind[{i}] = {self.kind[i]} is unknown: allowed {KIND_CODES}")
        lo, hi = np.asarray(self.domain_lo), np.asarray(self.domain_hi)
        outside = np.any((self.positions < lo) | (self.positions > hi), axis=1)
        if np.any(outside):
            i = int(np.argmax(outside))
            x, y = (float(v) for v in self.positions[i])
            raise ValueError(f"{o}.positions[{i}] = ({x:g}, {y:g}) m is outside the domain "
                             f"[{lo[0]:g}, {hi[0]:g}] x [{lo[1]:g}, {hi[1]:g}] m")
        if not np.any(self.kind == KIND_CODES["fluid"]):
            raise ValueError(f"{o} has no fluid particle")
        _check_range(o, "p_back", self.p_back, 0.0, None, unit="Pa")
        if self.slice_terms.hoop != "off" and self.surface_tension_phase < 0:
            raise ValueError(f"{o}.slice_terms.hoop = {self.slice_terms.hoop!r} needs surface tension: give the liquid "
                             "phase a sigma > 0 and add a second phase")

    def _check_array(self, name: str, a: np.ndarray, shape: tuple[int, ...], whole: bool = False) -> None:
        if not isinstance(a, np.ndarray) or a.shape != shape:
            got = getattr(a, "shape", type(a).__name__)
            raise ValueError(f"Scene({self.name!r}).{name} must be an array of shape {shape}, got {got}")
        if a.dtype.kind not in "iuf":
            raise ValueError(f"Scene({self.name!r}).{name} must hold numbers, got dtype {a.dtype}")
        if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
            i = int(np.argmax(~np.isfinite(a).reshape(len(a), -1).all(axis=1)))
            raise ValueError(f"Scene({self.name!r}).{name}[{i}] is not finite")
        if whole and a.dtype.kind == "f" and np.any(a != np.round(a)):
            i = int(np.argmax(a != np.round(a)))
            raise ValueError(f"Scene({self.name!r}).{name}[{i}] = {a[i]!r} is out of range: allowed whole numbers "
                             "(an index or code, not truncated)")

    @property
    def n_particles(self) -> int:
        return len(self.positions)

    @property
    def surface_tension_phase(self) -> int:
        """Index of the phase whose interface carries surface tension, or -1 for none."""
        if len(self.phases) < 2:
            return -1
        for i, p in enumerate(self.phases):
            if p.sigma > 0:
                return i
        return -1
