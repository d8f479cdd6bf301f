// The solver: owns the particles, the cell grid, the neighbour lists and the scene's
// parameters; advances with a kick-drift-kick (velocity Verlet) integrator and an adaptive
// time step. Two solvers in one process are independent (no global state).
#pragma once
#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include "domain.hpp"
#include "eos.hpp"
#include "integrators/time_step_limits.hpp"
#include "kernels.hpp"
#include "neighbor_search.hpp"
#include "particles.hpp"
#include "boundary/open_boundaries.hpp"
#include "terms/surface_tension_adami2010.hpp"

namespace sphcore {

enum class ViscosityKind : std::int32_t { Macia2011 = 0, Morris1997 = 1 };

struct SolverParams {
  Domain domain;
  Real dx = 0.01;                 // initial particle spacing [m]
  KernelKind kernel = KernelKind::Quintic;
  Real support_over_dx = 3.0;     // kernel support radius / dx (the paper's h = 3 dx)
  Real p_back = 0.0;              // background pressure of Eq. 8 [Pa]
  Vec2 body_force{0.0, 0.0};      // [m/s^2]
  ViscosityKind viscosity = ViscosityKind::Macia2011;
  Real viscous_K = 8.0;           // Eq. 7 prefactor
  Real eta_over_h = 0.01;         // eta = eta_over_h * h_s (h_s = support / 3 for the quintic)
  TimeStepFactors dt_factors;
  // Particle shifting (beyond the paper; off by default): after each step fluid particles
  // move by dr = -A h_s |u|max dt grad C (Lind et al. 2012, J. Comput. Phys. 231:1499;
  // scaled by the advection length as in Sun et al. 2017), which keeps the distribution
  // uniform where the flow strains it. 0 switches it off and compiles it out of the pass.
  Real shifting = 0.0;
  // Acoustic dissipation (beyond the paper; off by default): the slope eta of the limiter of
  // the low-dissipation Riemann pressure of Zhang, Hu & Adams 2017 between fluid particles of
  // one phase (terms/riemann_dissipation.hpp; they use 3). 0 compiles it out of the pass.
  Real riemann_dissipation = 0.0;
  // Scale it pair by pair with Balsara's switch |div u| / (|div u| + |curl u|), which spares
  // shear layers (fluid_passes.hpp: ForceParams::riemann_switch).
  bool riemann_switch = true;
  // Transport-velocity formulation (beyond the paper; off by default): particles are advected
  // at u + (dt/2) a_b, a_b the push of a background pressure p_b = F rho0 c^2 of their phase,
  // and the momentum gains the stress of that relative motion (terms/transport_velocity.hpp;
  // Adami, Hu & Adams 2013). This is F; 0 switches it off and skips its pass.
  Real transport_velocity = 0.0;
  // Pair pressure of the momentum equation: p_a + p_b (Eq. 7, false) or p_b - p_a (true;
  // fluid_passes.hpp, ForceParams::own_pressure_sign).
  bool pressure_difference = false;
  // EDAC (beyond the paper; off by default): fluid pressures evolve by dp/dt = -rho c^2 div u
  // + nu_e lap p, nu_e = alpha h_s c / 8 (terms/edac_pressure.hpp), from the equation of
  // state's values at the start. This is alpha (Ramachandran & Puri: 0.5); 0 skips its pass.
  Real edac = 0.0;
  int reorder_interval = 16;      // least steps between reorderings of the particles by cell
  // Verlet skin [dx]: lists hold neighbours within support + skin and are rebuilt only once
  // particles may have travelled skin / 2, so most steps skip the neighbour search.
  Real neighbor_skin = 0.3;
  Real max_speed = 0.0;           // blow-up threshold [m/s]; 0 means 10 x the largest c
  // Surface tension (Adami 2010) between this phase (colour 1, sigma of its Phase) and the
  // others; -1 switches it off, and then it allocates nothing and costs nothing.
  int surface_tension_phase = -1;
  // Pressure of a pair of particles of different phases: the density-weighted mean of Hu &
  // Adams 2006 (true) or the plain sum of the paper's Eq. 7 (false).
  bool weighted_interface_pressure = true;
  // Least plain colour gradient |grad C| h_s of a particle whose own normal enters the
  // curvature; those below it keep their delta and borrow the normal (InterfaceField::valid).
  Real interface_threshold = 0.05;
  // Passes of smooth_normals before the curvature (surface_tension_adami2010.hpp).
  int normal_smoothing_passes = 4;
  // Inter-particle viscosity of two phases: the paper's density-weighted mean (false) or the
  // harmonic mean (true).
  bool harmonic_viscosity = false;
  // The 3D terms of a 2D slice of an axisymmetric flow (paper Eqs. 10-12), off by default.
  terms::HoopCurvature hoop_curvature = terms::HoopCurvature::Off;
  bool cylindrical_viscosity = false;
  Real axis_y = 0.0, x_origin = 0.0, hoop_length = 0.0;  // [m]; hoop_length <= 0: eps_x = 1
  Real axis_damping_over_dx = 3.0;  // h of eps_y = 1 - exp(-y^2/h^2) in dx (the paper's h = 3 dx)
  // Inflow buffers, the outlet and the release plane of duct groups (open_boundaries.hpp);
  // with none, the update is never called.
  boundary::OpenBoundaryParams open_boundaries;
  // Restrict pairs by Particles::group (NeighborList::visible); off, groups are ignored.
  bool visibility_groups = false;
};

// Thrown when a value turns non-finite or explodes; names the step, the particle and the field.
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Wall-clock seconds spent in each phase of the step, for profiling (`sphstudy bench`).
struct PhaseTimers {
  double neighbours = 0, density = 0, walls = 0, forces = 0, integration = 0;
};

class Solver {
 public:
  Solver(SolverParams params, std::vector<Phase> phases);

  Particles& particles() { return ps_; }
  const Particles& particles() const { return ps_; }
  const SolverParams& params() const { return params_; }
  const std::vector<Phase>& phases() const { return phases_; }

  // Volumes V = 1 / sum_b W_ab of every particle at the current positions (Eq. 5); used to
  // choose masses so that a scene starts at a prescribed density field.
  std::vector<Real> summation_volumes();

  // Computes density, pressure, wall values and accelerations at the current state and the
  // next time step. Called by the first step(); call again after editing particle fields.
  void initialize();
  void step();
  void run(long n);
  // Steps until time >= t_end (the last step is shortened to land on t_end).
  void advance_to(Real t_end);

  Real time() const { return time_; }
  Real dt() const { return dt_; }
  long steps() const { return steps_; }
  const TimeStepLimits& limits() const { return limits_; }
  Real smoothing_length() const;
  Real support() const { return params_.support_over_dx * params_.dx; }
  Real list_radius() const { return support() + params_.neighbor_skin * params_.dx; }
  long list_builds() const { return list_builds_; }
  // Fluid particles within one support of another phase (empty without surface tension).
  const std::vector<Index>& interface_particles() const { return interface_.particles; }
  const std::vector<Real>& interface_normals() const { return interface_.normal; }
  const std::vector<std::uint8_t>& interface_valid() const { return interface_.valid; }
  double mean_neighbors() const { return nl_.mean_count(); }
  std::size_t bytes_per_particle() const;
  // Particle i's list; a wall particle's holds its fluid-like neighbours only.
  std::vector<Index> neighbors_of(Index i) const;
  void set_time(Real t) { time_ = t; }
  // Call after adding, removing or moving particles by hand: the next step rebuilds the lists.
  void particles_changed() { travel_since_build_ = std::numeric_limits<Real>::infinity(); initialized_ = false; }
  const PhaseTimers& timers() const { return timers_; }

  // Shepard-interpolated (weight, liquid fraction, u, v) at points (x0, y0, x1, y1, ...).
  std::vector<Real> sample(const std::vector<Real>& points, int liquid_phase);
  // Mass per unit depth [kg/m] that entered through the inflow buffers and left through the
  // outlet, and that the fluid holds now, per phase.
  // Force per unit depth [N/m] that the fluid exerts on the wall particles flagged in `body`
  // (one flag per particle, in the current order): {pressure x, y, viscous x, y}, from the
  // last evaluation (wall_force.hpp).
  std::array<Real, 6> force_on_walls(const std::vector<std::uint8_t>& body);
  const std::vector<Real>& mass_in() const { return mass_.in; }
  const std::vector<Real>& mass_out() const { return mass_.out; }
  const std::vector<Real>& mass_lost() const { return mass_.lost; }
  std::vector<Real> fluid_mass_by_phase() const;

  // Checkpointing. The state a step needs beyond the particle fields is the time, the step
  // count, the mass counters and the neighbour list, which is rebuilt exactly from the
  // positions it was built at: a restored run then repeats an uninterrupted one bit for bit.
  const std::vector<Real>& positions_at_build() const { return pos_at_build_; }
  Real travel_since_build() const { return travel_since_build_; }
  long last_reorder_step() const { return last_reorder_step_; }
  // Call after loading every particle field (acc included) of a checkpoint.
  void restore(Real time, long steps, long list_builds, long last_reorder_step, Real travel_since_build,
               const std::vector<Real>& positions_at_build, const std::vector<Real>& mass_in,
               const std::vector<Real>& mass_out, const std::vector<Real>& mass_lost, std::int32_t next_id);
  void reset_timers() { timers_ = PhaseTimers{}; }
  // Mean outward speed of the fluid at a characteristic outlet [m/s]: state of the run, so a
  // checkpoint saves it and a restore sets it back.
  Real outlet_mean_speed() const { return outlet_.u_mean; }
  void set_outlet_mean_speed(Real u) { outlet_.u_mean = u; }

  // Diagnostics over fluid particles.
  Real kinetic_energy() const;
  Real max_fluid_speed() const;
  Real total_fluid_mass() const;

 private:
  template <class Kernel> void compute_state(const Kernel& kernel);
  template <class Kernel, class Viscosity> void compute_forces(const Kernel& kernel, const Viscosity& viscosity);
  void apply_shifting(Real dt);
  template <class Kernel> void transport_velocity_pass(const Kernel& kernel);
  terms::SliceGeometry slice_geometry() const;
  template <class Kernel> void step_with(const Kernel& kernel, Real dt_cap);
  void rebuild_neighbors(bool force = false);
  void check_finite_and_bounded();
  void check_in_domain();
  void update_time_step();
  void relax_outlet_mean_speed(Real dt);

  SolverParams params_;
  std::vector<Phase> phases_;
  Particles ps_;
  CellGrid grid_;
  NeighborList nl_;
  ActivePairs active_;  // entries of nl_ inside the support, set by the density pass
  std::vector<Real> ghost_vel_, grad_c_;
  std::vector<Real> riemann_switch_;  // Balsara's factors of this step, copied to Particles::shear_switch after the pass
  std::vector<Real> transport_next_;  // a_b of this force evaluation, copied to Particles::transport_acc after it
  std::vector<Real> transport_used_;  // the a_b the last stress pass read (its wall pairs, for force_on_walls)
  std::vector<Real> edac_rate_, edac_kept_;  // dp/dt of this evaluation; the evolved pressures across the density pass
  bool edac_started_ = false;  // the pressures are the evolved ones (after the first evaluation or a restore)
  Real dt_drift_ = 0.0;  // the step the last drift took (0 before the first: no relative motion yet)
  std::vector<Real> cyl_deferred_;  // cylindrical viscosity of interface particles, added after surface tension
  bool surface_tension_ = false;
  Real sigma_ = 0.0, rho_sigma_ = 0.0;
  std::vector<std::uint8_t> near_interface_;
  terms::InterfaceField interface_;
  bool full_wall_lists_ = false;  // the next list build keeps wall-wall pairs (summation_volumes)
  std::vector<Real> normal_scratch_;
  Real time_ = 0.0, dt_ = 0.0, c_max_ = 0.0, nu_max_ = 0.0, max_speed_ = 0.0;
  long steps_ = 0;
  long list_builds_ = 0, last_reorder_step_ = -1;
  Real travel_since_build_ = std::numeric_limits<Real>::infinity();  // bound on any displacement
  bool initialized_ = false;
  TimeStepLimits limits_{};
  PhaseTimers timers_;
  boundary::MassCounters mass_;
  boundary::OutletUpdate outlet_;  // used only with a characteristic outlet
  std::vector<Real> pos_at_build_, sample_out_;
};

}  // namespace sphcore
