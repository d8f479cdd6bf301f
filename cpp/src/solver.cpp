#include "sphcore/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include <omp.h>

#include "sphcore/boundary/walls_adami2012.hpp"
#include "sphcore/fluid_passes.hpp"
#include "sphcore/sampling.hpp"
#include "sphcore/terms/edac_pressure.hpp"
#include "sphcore/wall_force.hpp"
#include "sphcore/terms/transport_velocity.hpp"

namespace sphcore {

int simd_bits() { return SPHCORE_SIMD; }

namespace {
const char* kind_name(std::int32_t k) {
  switch (static_cast<Kind>(k)) {
    case Kind::Fluid: return "fluid";
    case Kind::Wall: return "wall";
    case Kind::SlipWall: return "slip wall";
    case Kind::Inflow: return "inflow";
    case Kind::Outflow: return "outflow";
  }
  return "unknown";
}

// Calls f with the scene's kernel object: the only place the kernel choice is dispatched.
template <class F>
void with_kernel(const SolverParams& p, F&& f) {
  const Real support = p.support_over_dx * p.dx;
  switch (p.kernel) {
    case KernelKind::Quintic: f(QuinticSpline(support)); return;
    case KernelKind::WendlandC2: f(WendlandC2(support)); return;
  }
  throw std::invalid_argument("unknown kernel");
}
}  // namespace

Solver::Solver(SolverParams params, std::vector<Phase> phases) : params_(params), phases_(std::move(phases)) {
  if (!(params_.dx > 0)) throw std::invalid_argument("dx must be > 0");
  if (!(params_.support_over_dx >= 1.0)) throw std::invalid_argument("support_over_dx must be >= 1");
  if (phases_.empty()) throw std::invalid_argument("at least one phase is needed");
  for (const auto& ph : phases_) {
    c_max_ = std::max(c_max_, ph.c);
    nu_max_ = std::max(nu_max_, ph.mu / ph.rho0);
  }
  max_speed_ = params_.max_speed > 0 ? params_.max_speed : 10.0 * c_max_;
  if (params_.hoop_curvature != terms::HoopCurvature::Off && params_.surface_tension_phase < 0)
    throw std::invalid_argument("the hoop curvature term needs surface tension (a phase with sigma > 0)");
  const int st = params_.surface_tension_phase;
  if (st >= 0) {
    if (st >= static_cast<int>(phases_.size()) || phases_.size() < 2)
      throw std::invalid_argument("surface_tension_phase must name one of at least two phases");
    if (!(phases_[st].sigma > 0)) throw std::invalid_argument("the surface-tension phase needs sigma > 0");
    surface_tension_ = true;
    sigma_ = phases_[st].sigma;
    // Capillary limit with the mean density of the phases (Brackbill et al. 1992).
    for (const auto& ph : phases_) rho_sigma_ += ph.rho0;
    rho_sigma_ /= phases_.size();
  }
  const boundary::Outlet& outlet = params_.open_boundaries.outlet;
  if (outlet.enabled && outlet.characteristic) {
    if (!(outlet.relax_time > 0)) throw std::invalid_argument("a characteristic outlet needs relax_time > 0");
    outlet_.normal = outlet.direction;
    outlet_.p_mean = params_.p_back;
    for (const auto& ph : phases_) outlet_.impedance.push_back(ph.rho0 * ph.c);
  }
  // Start the list stride at 1.4x the lattice neighbour count pi (R/dx)^2.
  const Real r_list = params_.support_over_dx + params_.neighbor_skin;
  nl_.set_initial_stride(static_cast<int>(1.25 * M_PI * r_list * r_list) + 8);
}

terms::SliceGeometry Solver::slice_geometry() const {
  terms::SliceGeometry g;
  g.axis_y = params_.axis_y;
  g.x_origin = params_.x_origin;
  g.hoop_length = params_.hoop_length;
  g.h_damp = params_.axis_damping_over_dx * params_.dx;
  return g;
}

Real Solver::smoothing_length() const {
  Real h = 0;
  with_kernel(params_, [&](const auto& k) { h = k.h; });
  return h;
}

std::size_t Solver::bytes_per_particle() const {
  // Particle fields, the ghost velocity of walls, the cell grid (index and sorted order) and
  // the neighbour list.
  return ps_.bytes_per_particle() + 2 * sizeof(Real) + grid_.bytes_per_particle() + nl_.bytes_per_particle() +
         active_.bytes_per_particle() + (cyl_deferred_.empty() ? 0 : 2 * sizeof(Real));
}

void Solver::rebuild_neighbors(bool force) {
  // The lists hold every pair closer than support + skin; they stay complete while no two
  // particles have closed in by more than the skin, i.e. while each moved less than skin / 2.
  const Real skin = params_.neighbor_skin * params_.dx;
  if (!force && 2.0 * travel_since_build_ < skin) return;
  const double t0 = omp_get_wtime();
  if (params_.open_boundaries.active())
    boundary::update_open_boundaries(ps_, params_.open_boundaries, phases_, params_.p_back, mass_);
  const Real radius = list_radius();
  grid_.build(ps_, params_.domain, radius);
  if (params_.reorder_interval > 0 &&
      (last_reorder_step_ < 0 || steps_ - last_reorder_step_ >= params_.reorder_interval)) {
    // Cell order puts the neighbours of a particle close in memory.
    const std::vector<Index> order = grid_.order();
    ps_.permute(order);
    grid_.build(ps_, params_.domain, radius);
    last_reorder_step_ = steps_;
  }
  nl_.build(ps_, grid_, radius, params_.visibility_groups, /*fluid_only_walls=*/!full_wall_lists_);
  active_.resize(ps_.size(), nl_.stride());
  pos_at_build_ = ps_.pos;
  travel_since_build_ = 0.0;
  ++list_builds_;
  timers_.neighbours += omp_get_wtime() - t0;
}

std::vector<Real> Solver::summation_volumes() {
  check_in_domain();
  // The walls' volumes sum over their wall neighbours too: lists with every pair, this once
  // (the next rebuild drops the wall-wall pairs again).
  full_wall_lists_ = true;
  rebuild_neighbors(/*force=*/true);
  full_wall_lists_ = false;
  with_kernel(params_, [&](const auto& k) {
    density_and_pressure(ps_, nl_, params_.domain, k, phases_, params_.p_back, /*all_kinds=*/true);
  });
  return ps_.vol;
}

std::vector<Index> Solver::neighbors_of(Index i) const {
  if (i < 0 || i >= ps_.size()) throw std::out_of_range("particle index out of range");
  return std::vector<Index>(nl_.begin(i), nl_.begin(i) + nl_.count(i));
}

template <class Kernel>
void Solver::compute_state(const Kernel& kernel) {
  double t0 = omp_get_wtime();
  // With EDAC the density pass still gives the volumes, but a fluid particle keeps its evolved
  // pressure, not the equation of state's.
  const bool keep_pressures = params_.edac > 0 && edac_started_;
  if (keep_pressures) edac_kept_ = ps_.p;
  if (surface_tension_) {
    near_interface_.assign(ps_.size(), 0);
    density_and_pressure<Kernel, true>(ps_, nl_, params_.domain, kernel, phases_, params_.p_back, false,
                                       &near_interface_, &active_);
    interface_.particles.clear();
    for (Index i = 0; i < ps_.size(); ++i)
      if (near_interface_[i]) interface_.particles.push_back(i);
  } else {
    density_and_pressure(ps_, nl_, params_.domain, kernel, phases_, params_.p_back, false, nullptr, &active_);
  }
  if (keep_pressures) {
    const Index n = ps_.size();
    for (Index i = 0; i < n; ++i)
      if (ps_.is_fluid(i)) ps_.p[i] = edac_kept_[i];
  }
  double t1 = omp_get_wtime();
  timers_.density += t1 - t0;
  const bool characteristic = params_.open_boundaries.outlet.enabled && params_.open_boundaries.outlet.characteristic;
  // A scene of fluid alone (a periodic box) skips the pass and its parallel region; the scan is
  // redone every step because kinds are writable from Python.
  const bool boundary_particles = std::any_of(ps_.kind.begin(), ps_.kind.end(), [](std::int32_t k) {
    return k != static_cast<std::int32_t>(Kind::Fluid);
  });
  if (boundary_particles)
    boundary::update_walls_adami2012(ps_, nl_, params_.domain, kernel, params_.body_force, params_.p_back,
                                     ghost_vel_, characteristic ? &outlet_ : nullptr);
  else
    ghost_vel_.resize(2 * static_cast<std::size_t>(ps_.size()));  // never read, but a valid array
  if (params_.edac > 0) {
    // p^(n+1) = p^n + dt dp/dt from the drifted positions and the half-step velocity, before
    // the forces read it: the pressure advances as the positions do (a leapfrog; advancing it
    // after the forces instead made a sound wave grow 8.5 % per period).
    if (edac_started_) {
      const Real eta = params_.eta_over_h * kernel.h;
      terms::edac_pressure_rate(ps_, nl_, active_, params_.domain, kernel, phases_, params_.edac, eta * eta,
                                ghost_vel_, edac_rate_);
      const Index n = ps_.size();
      for (Index i = 0; i < n; ++i)
        if (ps_.is_fluid(i)) ps_.p[i] += dt_drift_ * edac_rate_[i];
      // The walls' pressures follow the fluid's new ones.
      if (boundary_particles)
        boundary::update_walls_adami2012(ps_, nl_, params_.domain, kernel, params_.body_force, params_.p_back,
                                         ghost_vel_, characteristic ? &outlet_ : nullptr);
    }
    edac_started_ = true;
  }
  t0 = omp_get_wtime();
  timers_.walls += t0 - t1;
  if (params_.viscosity == ViscosityKind::Macia2011)
    compute_forces(kernel, MaciaViscosity{params_.viscous_K});
  else
    compute_forces(kernel, MorrisViscosity{});
  if (surface_tension_) {
    terms::interface_normals_adami2010(ps_, nl_, params_.domain, kernel, params_.surface_tension_phase, interface_,
                                       active_, params_.interface_threshold);
    for (int pass = 0; pass < params_.normal_smoothing_passes; ++pass)
      terms::smooth_normals(ps_, nl_, params_.domain, kernel, interface_, normal_scratch_, active_);
    terms::surface_tension_adami2010(ps_, nl_, params_.domain, kernel, sigma_, interface_, active_, params_.hoop_curvature,
                                     slice_geometry());
  }
  if (params_.transport_velocity > 0) transport_velocity_pass(kernel);
  if (params_.cylindrical_viscosity && surface_tension_) {
    // The force pass left the cylindrical viscosity of these particles for after surface
    // tension: the order in which the terms are added, as when it had a pass of its own.
    for (const Index a : interface_.particles) {
      ps_.acc[2 * a] += cyl_deferred_[2 * a];
      ps_.acc[2 * a + 1] += cyl_deferred_[2 * a + 1];
    }
  }
  timers_.forces += omp_get_wtime() - t0;
}

template <class Kernel, class Viscosity>
void Solver::compute_forces(const Kernel& kernel, const Viscosity& viscosity) {
  ForceParams fp;
  fp.weighted_interface_pressure = params_.weighted_interface_pressure;
  fp.harmonic_viscosity = params_.harmonic_viscosity;
  const Real eta = params_.eta_over_h * kernel.h;
  fp.eta2 = eta * eta;
  fp.g = params_.body_force;
  fp.riemann_eta = params_.riemann_dissipation;
  fp.own_pressure_sign = params_.pressure_difference ? -1.0 : 1.0;
  if (fp.riemann_eta > 0 && params_.riemann_switch) {
    // This step's factors go to a scratch array: the pass still reads the last step's.
    riemann_switch_.assign(static_cast<std::size_t>(ps_.size()), 0.0);
    fp.riemann_switch = ps_.shear_switch.data();
    fp.switch_out = riemann_switch_.data();
    fp.switch_floor = 1e-4 / kernel.h;
  }
  const bool multiphase = phases_.size() > 1;
  const Domain& dom = params_.domain;
  if (params_.shifting > 0) grad_c_.resize(3 * ps_.pos.size());
  std::vector<Real>* gc = params_.shifting > 0 ? &grad_c_ : nullptr;
  terms::CylindricalViscosity cyl;
  if (params_.cylindrical_viscosity) {
    cyl.geo = slice_geometry();
    if (surface_tension_) {
      cyl_deferred_.resize(2 * static_cast<std::size_t>(ps_.size()));
      cyl.defer = near_interface_.data();
      cyl.deferred = cyl_deferred_.data();
    }
    fp.cylindrical = &cyl;
  }
  // Shifting, the cylindrical viscosity and Balsara's switch need the velocity-gradient sums.
  const bool grads = gc || params_.cylindrical_viscosity || fp.switch_out;
  // The pre-built passes: {one phase, several phases} x {without, with gradient sums} x
  // {without, with the Riemann dissipation}; a scene runs only the terms it uses.
  const auto pass = [&](auto multi, auto with_grads, auto dissipative) {
    pressure_viscous_forces<Kernel, Viscosity, decltype(multi)::value, decltype(with_grads)::value,
                            decltype(dissipative)::value>(ps_, nl_, dom, kernel, viscosity, phases_, fp, ghost_vel_,
                                                          gc, active_);
  };
  const auto with_gradients = [&](auto multi, auto dissipative) {
    if (grads) pass(multi, std::true_type{}, dissipative);
    else pass(multi, std::false_type{}, dissipative);
  };
  const auto with_phases = [&](auto dissipative) {
    if (multiphase) with_gradients(std::true_type{}, dissipative);
    else with_gradients(std::false_type{}, dissipative);
  };
  if (fp.riemann_eta > 0) with_phases(std::true_type{});
  else with_phases(std::false_type{});
  if (fp.switch_out) std::copy(riemann_switch_.begin(), riemann_switch_.end(), ps_.shear_switch.begin());
}

template <class Kernel>
void Solver::transport_velocity_pass(const Kernel& kernel) {
  // The stress term reads the a_b its particles drifted with: the new one goes to a scratch
  // array and replaces the field only once the pass is over.
  transport_used_.assign(ps_.transport_acc.begin(), ps_.transport_acc.end());  // for force_on_walls
  terms::transport_velocity_terms(ps_, nl_, active_, params_.domain, kernel, phases_, params_.transport_velocity,
                                  dt_drift_, transport_next_);
  std::copy(transport_next_.begin(), transport_next_.end(), ps_.transport_acc.begin());
}

void Solver::apply_shifting(Real dt) {
  // dr = -A h_s |u|max dt grad C, capped at 0.1 h_s per step so a noisy particle cannot jump.
  const Real h = smoothing_length();
  const Real scale = params_.shifting * h * max_fluid_speed() * dt;
  const Real cap = 0.1 * h;
  const Index n = ps_.size();
  const Domain& dom = params_.domain;
  // Nor the fluid within three supports beyond the ducts' release plane: there it has just left
  // a duct, beside fluid that still sees the duct's walls, and shifting it blew up the gas slots
  // of PL6 and AG6 (0.4-0.8 ms at 0.4 mm with A = 2; both ran to 3 ms once this band was left
  // alone: results/open_flow/shifting/).
  // Likewise the fluid within three supports of the outlet plane, where the liquid cases blew up
  // beside the outflow buffer (PL6 at 1.1 ms, AL2M5 at 1.9 ms at 0.3 mm with A = 2).
  const Real band = 3.0 * params_.support_over_dx * params_.dx;
  const Real release_x = params_.open_boundaries.release_x;
  const Real shift_from_x = std::isfinite(release_x) ? release_x + band : -std::numeric_limits<Real>::infinity();
  const boundary::Outlet& outlet = params_.open_boundaries.outlet;
  Real shift_max = 0;
#pragma omp parallel for schedule(static) reduction(max : shift_max)
  for (Index i = 0; i < n; ++i) {
    // Only the open fluid (visibility group 0) is shifted: the fluid of a duct sees part of its
    // surroundings (walls thinner than the support, another duct's flow), so its residue grad C
    // measures that cut, not disorder (shifting it blew up the gas slot of PL6 at 0.93 ms).
    if (!ps_.is_fluid(i) || ps_.group[i] != 0 || ps_.pos[2 * i] < shift_from_x) continue;
    if (!near_interface_.empty() && near_interface_[i]) continue;
    if (outlet.enabled && (ps_.pos[2 * i] - outlet.origin.x()) * outlet.direction.x() +
                                  (ps_.pos[2 * i + 1] - outlet.origin.y()) * outlet.direction.y() > -band)
      continue;
    const Real* g = &grad_c_[6 * static_cast<std::size_t>(i)];
    Real sx = -scale * g[0], sy = -scale * g[1];
    const Real len = std::hypot(sx, sy);
    if (len > cap) { sx *= cap / len; sy *= cap / len; }
    shift_max = std::max(shift_max, std::min(len, cap));
    ps_.pos[2 * i] += sx;
    ps_.pos[2 * i + 1] += sy;
    // The particle takes the velocity of the place it moves to (first-order Taylor).
    ps_.vel[2 * i] += g[2] * sx + g[3] * sy;
    ps_.vel[2 * i + 1] += g[4] * sx + g[5] * sy;
    dom.wrap_position(ps_.pos[2 * i], ps_.pos[2 * i + 1]);
  }
  travel_since_build_ += shift_max;
}

void Solver::relax_outlet_mean_speed(Real dt) {
  const boundary::Outlet& outlet = params_.open_boundaries.outlet;
  if (!outlet.enabled || !outlet.characteristic) return;
  // Serial, in index order: the mean must not depend on the thread count.
  Real sum = 0;
  long count = 0;
  for (Real u : outlet_.fluid_speed)
    if (!std::isnan(u)) { sum += u; ++count; }
  if (count == 0) return;
  outlet_.u_mean += std::min<Real>(1.0, dt / outlet.relax_time) * (sum / count - outlet_.u_mean);
}

void Solver::initialize() {
  const Index n = ps_.size();
  for (Index i = 0; i < n; ++i) {
    if (ps_.phase[i] < 0 || ps_.phase[i] >= static_cast<std::int32_t>(phases_.size())) {
      std::ostringstream os;
      os << "particle " << i << " has phase " << ps_.phase[i] << ", allowed 0.." << phases_.size() - 1;
      throw std::invalid_argument(os.str());
    }
    if (ps_.kind[i] != static_cast<std::int32_t>(Kind::Fluid) && ps_.vol[i] <= 0) {
      std::ostringstream os;
      os << "wall particle " << i << " has volume " << ps_.vol[i] << ", must be > 0";
      throw std::invalid_argument(os.str());
    }
  }
  check_in_domain();
  rebuild_neighbors(/*force=*/true);
  with_kernel(params_, [&](const auto& k) { compute_state(k); });
  check_finite_and_bounded();
  update_time_step();
  initialized_ = true;
}

void Solver::update_time_step() {
  Real umax2 = 0, amax2 = 0;
  const Index n = ps_.size();
#pragma omp parallel for schedule(static) reduction(max : umax2, amax2)
  for (Index i = 0; i < n; ++i) {
    if (!ps_.is_fluid(i)) continue;
    umax2 = std::max(umax2, ps_.vel[2 * i] * ps_.vel[2 * i] + ps_.vel[2 * i + 1] * ps_.vel[2 * i + 1]);
    amax2 = std::max(amax2, ps_.acc[2 * i] * ps_.acc[2 * i] + ps_.acc[2 * i + 1] * ps_.acc[2 * i + 1]);
  }
  limits_ = time_step_limits(params_.dt_factors, smoothing_length(), c_max_, std::sqrt(umax2), nu_max_,
                             std::sqrt(amax2), sigma_, rho_sigma_);
  dt_ = limits_.dt();
}

template <class Kernel>
void Solver::step_with(const Kernel& kernel, Real dt_cap) {
  double t0 = omp_get_wtime();
  const Real dt = std::min(dt_, dt_cap);
  const Index n = ps_.size();
  const Domain& dom = params_.domain;
  // Kick (half) and drift. Walls move with their prescribed velocity.
  Real vmax2 = 0;
  const bool transport = params_.transport_velocity > 0;
#pragma omp parallel for schedule(static) reduction(max : vmax2)
  for (Index i = 0; i < n; ++i) {
    Real* v = &ps_.vel[2 * i];
    Real* x = &ps_.pos[2 * i];
    Real vx, vy;
    if (ps_.is_fluid(i)) {
      v[0] += 0.5 * dt * ps_.acc[2 * i];
      v[1] += 0.5 * dt * ps_.acc[2 * i + 1];
      vx = v[0];
      vy = v[1];
      if (transport) {  // the transport velocity u~ = u + (dt/2) a_b
        vx += 0.5 * dt * ps_.transport_acc[2 * i];
        vy += 0.5 * dt * ps_.transport_acc[2 * i + 1];
      }
    } else {
      vx = ps_.wall_vel[2 * i];
      vy = ps_.wall_vel[2 * i + 1];
    }
    x[0] += dt * vx;
    x[1] += dt * vy;
    vmax2 = std::max(vmax2, vx * vx + vy * vy);
    dom.wrap_position(x[0], x[1]);
  }
  travel_since_build_ += std::sqrt(vmax2) * dt;
  dt_drift_ = dt;
  ++steps_;
  time_ += dt;
  check_in_domain();
  timers_.integration += omp_get_wtime() - t0;
  rebuild_neighbors();
  // Forces at the new positions with the half-step velocity, then the closing half kick.
  compute_state(kernel);
  t0 = omp_get_wtime();
  const Index n_new = ps_.size();  // open boundaries may have added or removed particles
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n_new; ++i) {
    if (!ps_.is_fluid(i)) continue;
    ps_.vel[2 * i] += 0.5 * dt * ps_.acc[2 * i];
    ps_.vel[2 * i + 1] += 0.5 * dt * ps_.acc[2 * i + 1];
  }
  check_finite_and_bounded();
  relax_outlet_mean_speed(dt);
  // Shift after the step: the next step's neighbour search and density see the new positions.
  if (params_.shifting > 0) apply_shifting(dt);
  update_time_step();
  timers_.integration += omp_get_wtime() - t0;
}

void Solver::step() {
  if (!initialized_) initialize();
  with_kernel(params_, [&](const auto& k) { step_with(k, std::numeric_limits<Real>::infinity()); });
}

void Solver::run(long n) {
  for (long s = 0; s < n; ++s) step();
}

void Solver::advance_to(Real t_end) {
  if (!initialized_) initialize();
  with_kernel(params_, [&](const auto& k) {
    while (time_ < t_end) {
      const Real remaining = t_end - time_;
      // Avoid a sliver of a last step: split the last two steps evenly instead.
      const Real cap = (remaining > dt_ && remaining < 2.0 * dt_) ? 0.5 * remaining : remaining;
      const bool last = remaining <= dt_;
      step_with(k, cap);
      if (last) { time_ = t_end; break; }
    }
  });
}

void Solver::check_in_domain() {
  const Index n = ps_.size();
  Index bad = n;
  const Domain& dom = params_.domain;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (Index i = 0; i < n; ++i)
    if (!dom.contains(ps_.pos[2 * i], ps_.pos[2 * i + 1]) || !std::isfinite(ps_.pos[2 * i]) ||
        !std::isfinite(ps_.pos[2 * i + 1]))
      bad = std::min(bad, i);
  if (bad < n && params_.open_boundaries.remove_escaped) {
    // Remove every fluid or buffer particle outside the domain (walls never move out).
    std::vector<std::uint8_t> flag(n, 0);
    bool walls_out = false;
    for (Index i = bad; i < n; ++i) {
      if (dom.contains(ps_.pos[2 * i], ps_.pos[2 * i + 1]) && std::isfinite(ps_.pos[2 * i]) &&
          std::isfinite(ps_.pos[2 * i + 1]))
        continue;
      if (!is_fluid_like(ps_.kind[i])) { walls_out = true; bad = i; break; }
      flag[i] = 1;
      mass_.lost.resize(phases_.size(), 0.0);
      if (ps_.is_fluid(i)) mass_.lost[ps_.phase[i]] += ps_.mass[i];
    }
    if (!walls_out) {
      ps_.remove_flagged(flag);
      travel_since_build_ = std::numeric_limits<Real>::infinity();
      return;
    }
  }
  if (bad < n) {
    std::ostringstream os;
    os << "step " << steps_ << ", t = " << time_ << " s: " << kind_name(ps_.kind[bad]) << " particle " << bad
       << " (id " << ps_.id[bad] << ") field 'position' = (" << ps_.pos[2 * bad] << ", " << ps_.pos[2 * bad + 1]
       << ") m left the domain [" << dom.lo.x() << ", " << dom.hi.x() << "] x [" << dom.lo.y() << ", "
       << dom.hi.y() << "]";
    throw BlowUp(os.str());
  }
}

void Solver::check_finite_and_bounded() {
  const Index n = ps_.size();
  const Real vmax2 = max_speed_ * max_speed_;
  Index bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (Index i = 0; i < n; ++i) {
    if (!ps_.is_fluid(i)) continue;
    const Real vx = ps_.vel[2 * i], vy = ps_.vel[2 * i + 1];
    const bool ok = std::isfinite(ps_.rho[i]) && std::isfinite(ps_.p[i]) && std::isfinite(ps_.acc[2 * i]) &&
                    std::isfinite(ps_.acc[2 * i + 1]) && vx * vx + vy * vy <= vmax2;  // NaN fails too
    if (!ok) bad = std::min(bad, i);
  }
  if (bad == n) return;
  const Index i = bad;
  std::ostringstream os;
  os << "step " << steps_ << ", t = " << time_ << " s: particle " << i << " (id " << ps_.id[i] << ") at ("
     << ps_.pos[2 * i] << ", " << ps_.pos[2 * i + 1] << ") m: ";
  const Real speed = std::hypot(ps_.vel[2 * i], ps_.vel[2 * i + 1]);
  if (!std::isfinite(ps_.rho[i])) os << "field 'density' = " << ps_.rho[i];
  else if (!std::isfinite(ps_.p[i])) os << "field 'pressure' = " << ps_.p[i];
  else if (!std::isfinite(ps_.acc[2 * i]) || !std::isfinite(ps_.acc[2 * i + 1]))
    os << "field 'acceleration' = (" << ps_.acc[2 * i] << ", " << ps_.acc[2 * i + 1] << ")";
  else
    os << "field 'velocity' |u| = " << speed << " m/s exceeds the blow-up limit " << max_speed_ << " m/s";
  throw BlowUp(os.str());
}

Real Solver::kinetic_energy() const {
  Real e = 0;
  const Index n = ps_.size();
#pragma omp parallel for schedule(static) reduction(+ : e)
  for (Index i = 0; i < n; ++i)
    if (ps_.is_fluid(i))
      e += 0.5 * ps_.mass[i] * (ps_.vel[2 * i] * ps_.vel[2 * i] + ps_.vel[2 * i + 1] * ps_.vel[2 * i + 1]);
  return e;
}

Real Solver::max_fluid_speed() const {
  Real m = 0;
  const Index n = ps_.size();
#pragma omp parallel for schedule(static) reduction(max : m)
  for (Index i = 0; i < n; ++i)
    if (ps_.is_fluid(i)) m = std::max(m, std::hypot(ps_.vel[2 * i], ps_.vel[2 * i + 1]));
  return m;
}

std::vector<Real> Solver::sample(const std::vector<Real>& points, int liquid_phase) {
  if (points.size() % 2) throw std::invalid_argument("points must hold (x, y) pairs");
  if (!initialized_) initialize();
  with_kernel(params_, [&](const auto& k) {
    sample_points(ps_, grid_, params_.domain, k, points, liquid_phase, 1e-6, sample_out_);
  });
  return sample_out_;
}

std::array<Real, 6> Solver::force_on_walls(const std::vector<std::uint8_t>& body) {
  if (body.size() != static_cast<std::size_t>(ps_.size()))
    throw std::invalid_argument("body must hold one flag per particle");
  if (!initialized_) initialize();
  std::array<Real, 6> f{};
  // The stress pass's a_b, once a pass has run on this particle set (not before the first step
  // or right after a restore: then there is no relative motion to count).
  const bool transport = params_.transport_velocity > 0 && transport_used_.size() == ps_.transport_acc.size();
  const std::vector<Real>* used = transport ? &transport_used_ : nullptr;
  with_kernel(params_, [&](const auto& k) {
    const Real eta = params_.eta_over_h * k.h;
    const Real sign = params_.pressure_difference ? -1.0 : 1.0;
    if (params_.viscosity == ViscosityKind::Macia2011)
      f = force_on_walls_of(ps_, nl_, params_.domain, k, MaciaViscosity{params_.viscous_K}, phases_, eta * eta, sign,
                            ghost_vel_, body, used, 0.5 * dt_drift_);
    else
      f = force_on_walls_of(ps_, nl_, params_.domain, k, MorrisViscosity{}, phases_, eta * eta, sign, ghost_vel_, body,
                            used, 0.5 * dt_drift_);
  });
  return f;
}

std::vector<Real> Solver::fluid_mass_by_phase() const {
  std::vector<Real> m(phases_.size(), 0.0);
  for (Index i = 0; i < ps_.size(); ++i)
    if (ps_.is_fluid(i)) m[ps_.phase[i]] += ps_.mass[i];
  return m;
}

void Solver::restore(Real time, long steps, long list_builds, long last_reorder_step, Real travel_since_build,
                     const std::vector<Real>& positions_at_build, const std::vector<Real>& mass_in,
                     const std::vector<Real>& mass_out, const std::vector<Real>& mass_lost, std::int32_t next_id) {
  if (positions_at_build.size() != ps_.pos.size())
    throw std::invalid_argument("positions_at_build must have one (x, y) pair per particle");
  if (mass_in.size() > phases_.size() || mass_out.size() > phases_.size())
    throw std::invalid_argument("mass counters have more entries than phases");
  time_ = time;
  steps_ = steps;
  list_builds_ = list_builds;
  last_reorder_step_ = last_reorder_step;
  mass_.in = mass_in;
  mass_.out = mass_out;
  mass_.lost = mass_lost;
  mass_.in.resize(phases_.size(), 0.0);
  mass_.out.resize(phases_.size(), 0.0);
  mass_.lost.resize(phases_.size(), 0.0);
  ps_.set_next_id(next_id);
  // The list and grid exactly as they were built: from the positions of the last build, in the
  // current particle order (no open-boundary update, no reordering).
  std::vector<Real> now = ps_.pos;
  std::copy(positions_at_build.begin(), positions_at_build.end(), ps_.pos.begin());
  const Real radius = list_radius();
  grid_.build(ps_, params_.domain, radius);
  nl_.build(ps_, grid_, radius, params_.visibility_groups, /*fluid_only_walls=*/!full_wall_lists_);
  active_.resize(ps_.size(), nl_.stride());
  pos_at_build_ = positions_at_build;
  std::copy(now.begin(), now.end(), ps_.pos.begin());
  travel_since_build_ = travel_since_build;
  edac_started_ = true;  // the checkpoint's pressures are the evolved ones
  update_time_step();
  initialized_ = true;
}

Real Solver::total_fluid_mass() const {
  Real m = 0;
  for (Index i = 0; i < ps_.size(); ++i)
    if (ps_.is_fluid(i)) m += ps_.mass[i];
  return m;
}

}  // namespace sphcore
