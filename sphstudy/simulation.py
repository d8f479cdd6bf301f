"""A running simulation: the compiled solver behind a Python object with zero-copy views."""

from __future__ import annotations

import numpy as np

from . import _core
from .config import KIND_CODES, Scene

NumericalBlowUp = _core.NumericalBlowUp
_KERNEL_KINDS = {"quintic": _core.KernelKind.QUINTIC, "wendland_c2": _core.KernelKind.WENDLAND_C2}


def _solver_params(scene: Scene) -> _core.SolverParams:
    p = _core.SolverParams()
    p.domain_lo = tuple(map(float, scene.domain_lo))
    p.domain_hi = tuple(map(float, scene.domain_hi))
    p.periodic = tuple(map(bool, scene.periodic))
    p.dx = float(scene.dx)
    num = scene.numerics
    p.kernel = _KERNEL_KINDS[num.kernel]
    p.support_over_dx = num.support_over_dx
    p.eta_over_h = num.eta_over_h
    p.viscosity = {"macia2011": _core.ViscosityKind.MACIA2011, "morris1997": _core.ViscosityKind.MORRIS1997}[num.viscosity]
    p.viscous_K = num.viscous_K
    f = _core.TimeStepFactors()
    f.acoustic, f.viscous, f.force = num.cfl_acoustic, num.cfl_viscous, num.cfl_force
    f.capillary = num.cfl_capillary
    p.dt_factors = f
    p.reorder_interval = num.reorder_interval
    p.shifting = num.shifting
    p.riemann_dissipation = num.riemann_dissipation
    p.riemann_switch = num.riemann_switch
    p.transport_velocity = num.transport_velocity
    p.pressure_difference = num.pressure_gradient == "difference"
    p.edac = num.edac
    p.neighbor_skin = num.neighbor_skin
    p.max_speed = num.max_speed
    p.p_back = float(scene.p_back)
    p.body_force = tuple(map(float, scene.body_force))
    p.surface_tension_phase = scene.surface_tension_phase
    p.harmonic_viscosity = num.viscosity_mean == "harmonic"
    p.weighted_interface_pressure = num.interface_pressure == "density_weighted"
    p.interface_threshold = num.interface_threshold
    p.normal_smoothing_passes = num.normal_smoothing_passes
    st = scene.slice_terms
    p.hoop_curvature = {"off": _core.HoopCurvature.OFF, "paper": _core.HoopCurvature.PAPER,
                        "consistent": _core.HoopCurvature.CONSISTENT}[st.hoop]
    p.cylindrical_viscosity = bool(st.cylindrical_viscosity)
    p.axis_y, p.x_origin, p.hoop_length = float(st.axis_y), float(st.x_origin), float(st.hoop_length)
    p.axis_damping_over_dx = float(st.axis_damping_over_dx)
    ob = scene.open_boundaries
    p.visibility_groups = scene.group is not None and bool(np.any(scene.group))
    p.inflows = [_core.InflowBuffer(int(b.group), tuple(map(float, b.origin)), tuple(map(float, b.direction)),
                                    float(b.length)) for b in ob.inflows]
    if ob.outlet is not None:
        o = ob.outlet
        p.outlet = _core.Outlet(tuple(map(float, o.origin)), tuple(map(float, o.direction)), float(o.length),
                                float(o.min_speed), bool(o.characteristic), float(o.relax_time))
    p.release_x = float(ob.release_x)
    p.mouths = [_core.DuctMouth(int(g), float(lo), float(hi)) for g, lo, hi in ob.mouths]
    p.return_depth = float(ob.return_depth)
    p.remove_escaped = ob.outlet is not None
    return p


def lattice_volume(scene: Scene) -> float:
    """1 / sum_b W_ab over the scene's unbounded lattice of area dx^2 per particle [m^2] (Eq. 5)."""
    num = scene.numerics
    support = num.support_over_dx * scene.dx
    k = int(np.ceil(num.support_over_dx)) + 2
    i, j = np.meshgrid(np.arange(-k, k + 1), np.arange(-k, k + 1))
    if scene.lattice == "hex":
        a = scene.dx * (2.0 / np.sqrt(3.0)) ** 0.5
        x, y = (i + 0.5 * (j % 2)) * a, j * a * np.sqrt(3.0) / 2.0
    else:
        x, y = i * scene.dx, j * scene.dx
    r = np.ascontiguousarray(np.hypot(x, y).ravel())
    w = _core.kernel_values(_KERNEL_KINDS[num.kernel], support, r[r < support], False)
    return 1.0 / float(np.sum(w))


class Simulation:
    """Builds the solver for a :class:`~sphstudy.config.Scene` and advances it.

    Field properties (``positions``, ``velocities``, ``density``, ``pressure``, ``phase``,
    ``kind``, ``mass``, ``volume``, ``ids``) are NumPy views into the C++ arrays: no copy is
    made, and writes go straight to the solver. The solver reorders particles by cell every
    ``numerics.reorder_interval`` steps (``ids`` follow them), and a view is invalid once
    the particle count changes: read the property again after that.
    """

    def __init__(self, scene: Scene, threads: int | None = None, state: dict | None = None):
        scene.validate()
        if threads is not None:
            if int(threads) < 1:
                raise ValueError(f"threads = {threads} must be >= 1")
            _core.set_num_threads(int(threads))
        self.scene = scene
        phases = [_core.Phase(ph.rho0, ph.c, ph.gamma, ph.mu, ph.sigma) for ph in scene.phases]
        self._solver = _core.Solver(_solver_params(scene), phases)
        if state is not None:
            self._restore(state)
            return
        n = scene.n_particles
        kind = scene.kind.astype(np.int32)
        phase = scene.phase.astype(np.int32)
        wall_vel = (np.zeros((n, 2)) if scene.wall_velocity is None
                    else np.ascontiguousarray(scene.wall_velocity, dtype=np.float64))
        rho0 = np.array([ph.rho0 for ph in scene.phases])[phase]
        target = rho0 if scene.density is None else np.asarray(scene.density, dtype=np.float64)
        vol_lattice = np.full(n, scene.dx**2)
        self._solver.add_particles(
            np.ascontiguousarray(scene.positions, dtype=np.float64),
            np.ascontiguousarray(scene.velocities, dtype=np.float64),
            np.ascontiguousarray(target * vol_lattice), vol_lattice, phase, kind, wall_vel)
        if scene.group is not None:
            self._solver.group[:] = scene.group
        # Masses from the summation volume (Eq. 5): the scene starts exactly at its target
        # density, hence at its target pressure, with no start-up transient. The solver may
        # reorder particles here, so targets are matched through the particle ids.
        vol = np.asarray(self._solver.summation_volumes())
        ids = self.ids
        fluid = self.kind == KIND_CODES["fluid"]
        mass = self.mass
        mass[fluid] = target[ids[fluid]] * vol[fluid]
        # Walls take the summation volume of an unbounded lattice (their own summation is
        # truncated by the wall edge). Using dx^2 instead would leave a zeroth-order residue
        # sum_b V_b grad W_ab != 0 beside the wall, which p_back turns into a spurious force.
        v_wall = lattice_volume(scene)
        self.volume[~fluid] = v_wall
        mass[~fluid] = target[ids[~fluid]] * v_wall
        self.density[~fluid] = target[ids[~fluid]]
        # Outflow particles hold the outlet's pressure; the others get theirs in initialize().
        self.pressure[self.kind == KIND_CODES["outflow"]] = scene.p_back
        self._solver.initialize()

    # --- checkpoints ----------------------------------------------------------------------
    _STATE_FIELDS = ("pos", "vel", "acc", "wall_vel", "rho", "p", "mass", "vol", "phase", "kind", "id", "group",
                     "shear_switch", "transport_acc")
    #: Fields added after checkpoints had been written, with the value such a checkpoint stands for.
    _ADDED_FIELDS = {"shear_switch": 0.0, "transport_acc": 0.0}

    def state(self) -> dict:
        """Everything needed to continue this run bit for bit (copies of the particle fields,
        the time, the counters and the positions the neighbour lists were built at)."""
        s = self._solver
        if s.list_stale:
            raise RuntimeError("state() right after editing particles: take one step first")
        out = {name: np.array(getattr(s, name)) for name in self._STATE_FIELDS}
        out.update(time=s.time, steps=s.steps, list_builds=s.list_builds, last_reorder_step=s.last_reorder_step,
                   travel_since_build=s.travel_since_build, positions_at_build=s.positions_at_build,
                   mass_in=np.array(s.mass_in), mass_out=np.array(s.mass_out), mass_lost=np.array(s.mass_lost),
                   next_id=s.next_id, outlet_mean_speed=s.outlet_mean_speed)
        return out

    def _restore(self, state: dict) -> None:
        s = self._solver
        n = len(state["pos"])
        zeros = np.zeros(n)
        s.add_particles(np.ascontiguousarray(state["pos"]), np.ascontiguousarray(state["vel"]), zeros.copy(),
                        np.ones(n), np.ascontiguousarray(state["phase"], dtype=np.int32),
                        np.ascontiguousarray(state["kind"], dtype=np.int32), np.ascontiguousarray(state["wall_vel"]))
        for name in self._STATE_FIELDS:
            getattr(s, name)[:] = state[name] if name in state else self._ADDED_FIELDS[name]
        s.restore(float(state["time"]), int(state["steps"]), int(state["list_builds"]),
                  int(state["last_reorder_step"]), float(state["travel_since_build"]),
                  np.ascontiguousarray(state["positions_at_build"], dtype=np.float64),
                  [float(v) for v in state["mass_in"]], [float(v) for v in state["mass_out"]],
                  [float(v) for v in state["mass_lost"]], int(state["next_id"]))
        s.outlet_mean_speed = float(state.get("outlet_mean_speed", 0.0))

    # --- sampling and bookkeeping ---------------------------------------------------------
    def sample(self, points: np.ndarray, liquid_phase: int = -1) -> np.ndarray:
        """(m, 4) Shepard-interpolated kernel weight, volume fraction of ``liquid_phase``, u and v
        [m/s] at (m, 2) points [m]; points with no fluid nearby get weight ~0 and zeros."""
        pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
        return self._solver.sample(pts, int(liquid_phase))

    @property
    def mass_in(self) -> np.ndarray:
        """Mass per unit depth that entered through inflow buffers, per phase [kg/m]."""
        return np.array(self._solver.mass_in)

    @property
    def mass_out(self) -> np.ndarray:
        """Mass per unit depth that left through the outlet, per phase [kg/m]."""
        return np.array(self._solver.mass_out)

    @property
    def mass_lost(self) -> np.ndarray:
        """Mass per unit depth of fluid that broke through a wall and left the domain, removed
        (scenes with an outlet only; elsewhere that stops the run), per phase [kg/m]."""
        m = np.array(self._solver.mass_lost)
        return m if m.size else np.zeros(len(self.scene.phases))

    def force_on_walls(self, body: np.ndarray) -> dict[str, np.ndarray]:
        """Force per unit depth [N/m] that the fluid exerts on the wall particles flagged by the
        boolean (n,) array ``body`` (a cylinder, a plate), from the last step's pressures and
        ghost velocities: ``pressure``, ``viscous`` and ``transport`` (each (2,): x, y) and their
        ``total``. ``transport`` is the wall pairs' share of the transport velocity's stress term
        (zero without ``Numerics.transport_velocity``).

        It is the reaction of the fluid-wall pair forces, which is the force on the body only if
        the fluid's own pairs cancel: with ``Numerics.pressure_gradient = "difference"`` they do
        not (the pair p_b - p_a acts the same way on both particles), and a wall's extrapolated
        pressure nearly equals its neighbours', so the pressure part would come out near zero
        (the confined cylinder gave C_D 1.8 instead of 5.6); that case is refused."""
        if self.scene.numerics.pressure_gradient != "symmetric":
            raise ValueError("force_on_walls needs Numerics.pressure_gradient = 'symmetric' (this scene has "
                             f"{self.scene.numerics.pressure_gradient!r}): with p_b - p_a the fluid's own pairs "
                             "do not cancel, so the wall pairs' reaction is not the force on the body")
        flags = np.asarray(body)
        if flags.shape != (self.n_particles,):
            raise ValueError(f"force_on_walls: body has shape {flags.shape}; it must flag each of the "
                             f"{self.n_particles} particles, shape ({self.n_particles},)")
        walls = (self.kind == KIND_CODES["wall"]) | (self.kind == KIND_CODES["slip_wall"])
        if np.any(flags & ~walls):
            raise ValueError("force_on_walls: body flags particles that are not wall particles")
        f = np.array(self._solver.force_on_walls(flags.astype(np.uint8)))
        return {"pressure": f[:2], "viscous": f[2:4], "transport": f[4:], "total": f[:2] + f[2:4] + f[4:]}

    def fluid_mass_by_phase(self) -> np.ndarray:
        """Fluid mass per unit depth now, per phase [kg/m]."""
        return np.array(self._solver.fluid_mass_by_phase())

    @property
    def group(self) -> np.ndarray:
        """(n,) visibility group (view)."""
        return self._solver.group

    @property
    def wall_velocity(self) -> np.ndarray:
        """(n, 2) prescribed velocity of wall and buffer particles [m/s] (view)."""
        return self._solver.wall_vel

    # --- particle set ---------------------------------------------------------------------
    def add_particles(self, positions, velocities, phase, kind, density=None, wall_velocity=None) -> None:
        """Appends particles (m, m/s; phase index and kind code per particle), with masses from
        ``density`` [kg/m^3] (default: each phase's rho0) times the lattice volume dx^2.
        Views taken before are invalid afterwards."""
        positions = np.ascontiguousarray(positions, dtype=np.float64).reshape(-1, 2)
        n = len(positions)
        phase = np.ascontiguousarray(np.broadcast_to(phase, (n,)), dtype=np.int32)
        kind = np.ascontiguousarray(np.broadcast_to(kind, (n,)), dtype=np.int32)
        if np.any((phase < 0) | (phase >= len(self.scene.phases))):
            raise ValueError(f"phase must be in 0..{len(self.scene.phases) - 1}")
        if not np.all(np.isin(kind, list(KIND_CODES.values()))):
            raise ValueError(f"kind must be one of {KIND_CODES}")
        lo, hi = np.asarray(self.scene.domain_lo), np.asarray(self.scene.domain_hi)
        outside = np.any((positions < lo) | (positions > hi), axis=1)
        if np.any(outside):
            raise ValueError(f"positions[{int(np.argmax(outside))}] is outside the domain")
        rho0 = np.array([ph.rho0 for ph in self.scene.phases])[phase]
        rho = rho0 if density is None else np.broadcast_to(np.asarray(density, dtype=np.float64), (n,))
        vol = np.full(n, self.scene.dx**2)
        vel = np.ascontiguousarray(np.broadcast_to(velocities, (n, 2)), dtype=np.float64)
        wv = np.zeros((n, 2)) if wall_velocity is None else np.ascontiguousarray(
            np.broadcast_to(wall_velocity, (n, 2)), dtype=np.float64)
        self._solver.add_particles(positions, vel, np.ascontiguousarray(rho * vol), vol, phase, kind, wv)

    def remove_particles(self, mask: np.ndarray) -> None:
        """Removes the particles where ``mask`` is True (an outflow). Views taken before are invalid."""
        mask = np.ascontiguousarray(mask, dtype=bool)
        if mask.shape != (self.n_particles,):
            raise ValueError(f"mask must have shape ({self.n_particles},), got {mask.shape}")
        self._solver.remove_particles(mask)

    def reserve(self, n: int) -> None:
        """Makes room for n particles: adding up to n then moves no array."""
        self._solver.reserve(int(n))

    # --- stepping -------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Advances ``n`` steps of the adaptive time step."""
        self._solver.run(int(n))

    def advance_to(self, t_end: float) -> None:
        """Advances to simulated time ``t_end`` [s]; the last step lands on it exactly."""
        self._solver.advance_to(float(t_end))

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self._solver.time

    @property
    def dt(self) -> float:
        """The next time step [s]."""
        return self._solver.dt

    @property
    def steps(self) -> int:
        return self._solver.steps

    @property
    def dt_limits(self) -> dict:
        """Each time-step limit [s] and which one binds."""
        return self._solver.dt_limits

    # --- zero-copy fields -----------------------------------------------------------------
    @property
    def positions(self) -> np.ndarray:
        """(n, 2) positions [m] (view)."""
        return self._solver.pos

    @property
    def velocities(self) -> np.ndarray:
        """(n, 2) velocities [m/s] (view)."""
        return self._solver.vel

    @property
    def accelerations(self) -> np.ndarray:
        """(n, 2) accelerations [m/s^2] (view)."""
        return self._solver.acc

    @property
    def density(self) -> np.ndarray:
        """(n,) density [kg/m^3] (view)."""
        return self._solver.rho

    @property
    def pressure(self) -> np.ndarray:
        """(n,) pressure [Pa] (view)."""
        return self._solver.p

    @property
    def mass(self) -> np.ndarray:
        """(n,) mass per unit depth [kg/m] (view)."""
        return self._solver.mass

    @property
    def volume(self) -> np.ndarray:
        """(n,) volume per unit depth [m^2] (view)."""
        return self._solver.vol

    @property
    def phase(self) -> np.ndarray:
        return self._solver.phase

    @property
    def kind(self) -> np.ndarray:
        return self._solver.kind

    @property
    def ids(self) -> np.ndarray:
        """(n,) particle ids: the index of each particle in the scene it was built from."""
        return self._solver.id

    @property
    def fluid(self) -> np.ndarray:
        """Boolean mask of fluid particles (a new array)."""
        return self.kind == KIND_CODES["fluid"]

    # --- diagnostics ----------------------------------------------------------------------
    @property
    def threads(self) -> int:
        """OpenMP threads the solver runs on."""
        return _core.get_max_threads()

    @property
    def n_particles(self) -> int:
        return self._solver.size

    @property
    def mean_neighbors(self) -> float:
        return self._solver.mean_neighbors

    @property
    def bytes_per_particle(self) -> int:
        return self._solver.bytes_per_particle

    @property
    def interface_particles(self) -> np.ndarray:
        """Indices of fluid particles within one support of another phase (a copy)."""
        return np.asarray(self._solver.interface_particles)

    @property
    def interface_normals(self) -> np.ndarray:
        """(n, 3): unit normal into the liquid and delta = |grad C| [1/m]; zero off the interface."""
        return np.asarray(self._solver.interface_normals)

    def timers(self) -> dict:
        """Wall-clock seconds spent per phase of the step since :meth:`reset_timers`."""
        return dict(self._solver.timers())

    def reset_timers(self) -> None:
        self._solver.reset_timers()

    def kinetic_energy(self) -> float:
        """Kinetic energy of the fluid per unit depth [J/m]."""
        return self._solver.kinetic_energy()

    def max_speed(self) -> float:
        return self._solver.max_fluid_speed()

    def total_mass(self) -> float:
        """Fluid mass per unit depth [kg/m]."""
        return self._solver.total_fluid_mass()
