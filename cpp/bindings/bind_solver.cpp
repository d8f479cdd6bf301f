// The solver and its zero-copy field views.
//
// Each field is returned as a NumPy array that points into the C++ storage and keeps the
// solver alive (its base is the solver). A view is invalid after the particle count changes:
// take it again then. Inputs are strict: a wrong dtype raises TypeError instead of being
// silently copied.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "sphcore/sampling.hpp"
#include "sphcore/solver.hpp"

namespace py = pybind11;
using namespace sphcore;

namespace {
template <class T>
py::array_t<T> view(std::vector<T>& v, Index n, int width, py::handle owner) {
  if (width == 1) return py::array_t<T>({static_cast<py::ssize_t>(n)}, {sizeof(T)}, v.data(), owner);
  return py::array_t<T>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(width)},
                        {static_cast<py::ssize_t>(width * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, v.data(),
                        owner);
}

using DArr = py::array_t<double, py::array::c_style>;
using IArr = py::array_t<std::int32_t, py::array::c_style>;

// A read-only property returning a zero-copy view of one particle field, owned by the solver.
template <class T>
void bind_field_view(py::class_<Solver>& cls, const char* name, std::vector<T> Particles::*field, int width,
                     const char* doc) {
  cls.def_property_readonly(name, [field, width](py::object self) {
    auto& ps = self.cast<Solver&>().particles();
    return view(ps.*field, ps.size(), width, self);
  }, doc);
}

void require_shape(const py::array& a, py::ssize_t n, py::ssize_t width, const char* name) {
  const bool ok = width == 1 ? (a.ndim() == 1 && a.shape(0) == n)
                             : (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == width);
  if (!ok)
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(n) +
                          (width == 1 ? ",)" : ", " + std::to_string(width) + ")"));
}
// The unit vector of an open boundary's direction, after checking it and the buffer length.
Vec2 unit_direction(const std::array<double, 2>& d, double length, const std::string& owner) {
  const double norm = std::hypot(d[0], d[1]);
  if (!(norm > 0)) throw py::value_error(owner + ".direction must be non-zero");
  if (!(length > 0)) throw py::value_error(owner + ".length must be > 0");
  return {d[0] / norm, d[1] / norm};
}
}  // namespace

void bind_solver(py::module_& m) {
  py::register_exception<BlowUp>(m, "NumericalBlowUp", PyExc_RuntimeError);

  py::class_<Phase>(m, "Phase")
      .def(py::init([](double rho0, double c, double gamma, double mu, double sigma) {
             return Phase{rho0, c, gamma, mu, sigma};
           }),
           py::arg("rho0"), py::arg("c"), py::arg("gamma"), py::arg("mu"), py::arg("sigma") = 0.0)
      .def_readwrite("sigma", &Phase::sigma)
      .def_readwrite("rho0", &Phase::rho0)
      .def_readwrite("c", &Phase::c)
      .def_readwrite("gamma", &Phase::gamma)
      .def_readwrite("mu", &Phase::mu);

  py::enum_<terms::HoopCurvature>(m, "HoopCurvature")
      .value("OFF", terms::HoopCurvature::Off)
      .value("PAPER", terms::HoopCurvature::Paper)
      .value("CONSISTENT", terms::HoopCurvature::Consistent);

  py::enum_<ViscosityKind>(m, "ViscosityKind")
      .value("MACIA2011", ViscosityKind::Macia2011)
      .value("MORRIS1997", ViscosityKind::Morris1997);

  py::class_<TimeStepFactors>(m, "TimeStepFactors")
      .def(py::init<>())
      .def_readwrite("acoustic", &TimeStepFactors::acoustic)
      .def_readwrite("viscous", &TimeStepFactors::viscous)
      .def_readwrite("force", &TimeStepFactors::force)
      .def_readwrite("capillary", &TimeStepFactors::capillary)
      .def_readwrite("dt_max", &TimeStepFactors::dt_max);

  py::class_<boundary::DuctMouth>(m, "DuctMouth")
      .def(py::init([](std::int32_t group, double y_lo, double y_hi) {
             if (group <= 0) throw std::invalid_argument("DuctMouth.group = " + std::to_string(group) + ": allowed > 0");
             if (!(y_lo < y_hi)) throw std::invalid_argument("DuctMouth: y_lo must be below y_hi");
             boundary::DuctMouth d;
             d.group = group;
             d.y_lo = y_lo;
             d.y_hi = y_hi;
             return d;
           }),
           py::arg("group"), py::arg("y_lo"), py::arg("y_hi"))
      .def_readonly("group", &boundary::DuctMouth::group)
      .def_readonly("y_lo", &boundary::DuctMouth::y_lo)
      .def_readonly("y_hi", &boundary::DuctMouth::y_hi);

  py::class_<boundary::InflowBuffer>(m, "InflowBuffer")
      .def(py::init([](std::int32_t group, std::array<double, 2> origin, std::array<double, 2> direction, double length) {
             boundary::InflowBuffer b;
             b.group = group;
             b.origin = {origin[0], origin[1]};
             b.direction = unit_direction(direction, length, "InflowBuffer");
             b.length = length;
             return b;
           }),
           py::arg("group"), py::arg("origin"), py::arg("direction"), py::arg("length"))
      .def_readonly("group", &boundary::InflowBuffer::group)
      .def_readonly("length", &boundary::InflowBuffer::length);

  py::class_<boundary::Outlet>(m, "Outlet")
      .def(py::init([](std::array<double, 2> origin, std::array<double, 2> direction, double length, double min_speed,
                       bool characteristic, double relax_time) {
             boundary::Outlet o;
             o.enabled = true;
             o.origin = {origin[0], origin[1]};
             o.direction = unit_direction(direction, length, "Outlet");
             o.length = length;
             o.min_speed = min_speed;
             o.characteristic = characteristic;
             o.relax_time = relax_time;
             return o;
           }),
           py::arg("origin"), py::arg("direction"), py::arg("length"), py::arg("min_speed") = 0.0,
           py::arg("characteristic") = false, py::arg("relax_time") = 0.0);

  py::class_<SolverParams>(m, "SolverParams")
      .def(py::init<>())
      .def_property("domain_lo", [](const SolverParams& p) { return std::array<double, 2>{p.domain.lo.x(), p.domain.lo.y()}; },
                    [](SolverParams& p, std::array<double, 2> v) { p.domain.lo = {v[0], v[1]}; })
      .def_property("domain_hi", [](const SolverParams& p) { return std::array<double, 2>{p.domain.hi.x(), p.domain.hi.y()}; },
                    [](SolverParams& p, std::array<double, 2> v) { p.domain.hi = {v[0], v[1]}; })
      .def_property("periodic", [](const SolverParams& p) { return std::array<bool, 2>{p.domain.periodic_x, p.domain.periodic_y}; },
                    [](SolverParams& p, std::array<bool, 2> v) { p.domain.periodic_x = v[0]; p.domain.periodic_y = v[1]; })
      .def_property("body_force", [](const SolverParams& p) { return std::array<double, 2>{p.body_force.x(), p.body_force.y()}; },
                    [](SolverParams& p, std::array<double, 2> v) { p.body_force = {v[0], v[1]}; })
      .def_readwrite("dx", &SolverParams::dx)
      .def_readwrite("kernel", &SolverParams::kernel)
      .def_readwrite("support_over_dx", &SolverParams::support_over_dx)
      .def_readwrite("p_back", &SolverParams::p_back)
      .def_readwrite("viscosity", &SolverParams::viscosity)
      .def_readwrite("viscous_K", &SolverParams::viscous_K)
      .def_readwrite("eta_over_h", &SolverParams::eta_over_h)
      .def_readwrite("dt_factors", &SolverParams::dt_factors)
      .def_readwrite("shifting", &SolverParams::shifting)
      .def_readwrite("riemann_dissipation", &SolverParams::riemann_dissipation)
      .def_readwrite("riemann_switch", &SolverParams::riemann_switch)
      .def_readwrite("transport_velocity", &SolverParams::transport_velocity)
      .def_readwrite("pressure_difference", &SolverParams::pressure_difference)
      .def_readwrite("edac", &SolverParams::edac)
      .def_readwrite("reorder_interval", &SolverParams::reorder_interval)
      .def_readwrite("neighbor_skin", &SolverParams::neighbor_skin)
      .def_readwrite("max_speed", &SolverParams::max_speed)
      .def_readwrite("surface_tension_phase", &SolverParams::surface_tension_phase)
      .def_readwrite("weighted_interface_pressure", &SolverParams::weighted_interface_pressure)
      .def_readwrite("interface_threshold", &SolverParams::interface_threshold)
      .def_readwrite("normal_smoothing_passes", &SolverParams::normal_smoothing_passes)
      .def_readwrite("harmonic_viscosity", &SolverParams::harmonic_viscosity)
      .def_readwrite("hoop_curvature", &SolverParams::hoop_curvature)
      .def_readwrite("cylindrical_viscosity", &SolverParams::cylindrical_viscosity)
      .def_readwrite("axis_y", &SolverParams::axis_y)
      .def_readwrite("x_origin", &SolverParams::x_origin)
      .def_readwrite("hoop_length", &SolverParams::hoop_length)
      .def_readwrite("axis_damping_over_dx", &SolverParams::axis_damping_over_dx)
      .def_readwrite("visibility_groups", &SolverParams::visibility_groups)
      .def_property("inflows", [](const SolverParams& p) { return p.open_boundaries.inflows; },
                    [](SolverParams& p, std::vector<boundary::InflowBuffer> v) { p.open_boundaries.inflows = std::move(v); })
      .def_property("outlet", [](const SolverParams& p) { return p.open_boundaries.outlet; },
                    [](SolverParams& p, boundary::Outlet o) { p.open_boundaries.outlet = o; })
      .def_property("release_x", [](const SolverParams& p) { return p.open_boundaries.release_x; },
                    [](SolverParams& p, double x) { p.open_boundaries.release_x = x; })
      .def_property("mouths", [](const SolverParams& p) { return p.open_boundaries.mouths; },
                    [](SolverParams& p, std::vector<boundary::DuctMouth> v) { p.open_boundaries.mouths = std::move(v); })
      .def_property("return_depth", [](const SolverParams& p) { return p.open_boundaries.return_depth; },
                    [](SolverParams& p, double d) {
                      if (!(d >= 0)) throw std::invalid_argument("return_depth must be >= 0 m");
                      p.open_boundaries.return_depth = d;
                    })
      .def_property("remove_escaped", [](const SolverParams& p) { return p.open_boundaries.remove_escaped; },
                    [](SolverParams& p, bool v) { p.open_boundaries.remove_escaped = v; });

  py::class_<Solver> solver(m, "Solver");
  solver
      .def(py::init<SolverParams, std::vector<Phase>>(), py::arg("params"), py::arg("phases"))
      .def("add_particles",
           [](Solver& s, DArr pos, DArr vel, DArr mass, DArr vol, IArr phase, IArr kind, DArr wall_vel) {
             const py::ssize_t n = pos.ndim() == 2 ? pos.shape(0) : -1;
             require_shape(pos, n, 2, "pos");
             require_shape(vel, n, 2, "vel");
             require_shape(wall_vel, n, 2, "wall_vel");
             require_shape(mass, n, 1, "mass");
             require_shape(vol, n, 1, "vol");
             require_shape(phase, n, 1, "phase");
             require_shape(kind, n, 1, "kind");
             Particles& ps = s.particles();
             const Index first = ps.append(static_cast<Index>(n));
             for (py::ssize_t i = 0; i < n; ++i) {
               const Index k = first + static_cast<Index>(i);
               for (int d = 0; d < 2; ++d) {
                 ps.pos[2 * k + d] = pos.at(i, d);
                 ps.vel[2 * k + d] = vel.at(i, d);
                 ps.wall_vel[2 * k + d] = wall_vel.at(i, d);
               }
               ps.mass[k] = mass.at(i);
               ps.vol[k] = vol.at(i);
               ps.rho[k] = vol.at(i) > 0 ? mass.at(i) / vol.at(i) : 0.0;
               ps.phase[k] = phase.at(i);
               ps.kind[k] = kind.at(i);
             }
             s.particles_changed();
             return first;
           },
           py::arg("pos").noconvert(), py::arg("vel").noconvert(), py::arg("mass").noconvert(),
           py::arg("vol").noconvert(), py::arg("phase").noconvert(), py::arg("kind").noconvert(),
           py::arg("wall_vel").noconvert(), "Appends particles (float64 / int32 arrays); returns the first index.")
      .def("summation_volumes", &Solver::summation_volumes, py::call_guard<py::gil_scoped_release>())
      .def("remove_particles", [](Solver& s, py::array_t<bool, py::array::c_style> mask) {
             Particles& ps = s.particles();
             require_shape(mask, ps.size(), 1, "mask");
             std::vector<std::uint8_t> flag(mask.data(), mask.data() + mask.size());
             ps.remove_flagged(flag);
             s.particles_changed();
           }, py::arg("mask").noconvert(),
           "Removes the particles where mask is True, keeping the order of the others (no reallocation).")
      .def("reserve", [](Solver& s, Index n) { s.particles().reserve(n); }, py::arg("n"),
           "Reserves room for n particles, so that adding up to n does not reallocate (or move the views).")
      .def_property_readonly("capacity", [](const Solver& s) { return s.particles().rho.capacity(); })
      .def("particles_changed", &Solver::particles_changed,
           "Marks positions or the particle set as edited: the next step rebuilds neighbour lists and state.")
      .def("initialize", &Solver::initialize, py::call_guard<py::gil_scoped_release>())
      .def("step", &Solver::step, py::call_guard<py::gil_scoped_release>())
      .def("run", &Solver::run, py::arg("steps"), py::call_guard<py::gil_scoped_release>())
      .def("advance_to", &Solver::advance_to, py::arg("t_end"), py::call_guard<py::gil_scoped_release>())
      .def_property("time", &Solver::time, &Solver::set_time)
      .def_property_readonly("dt", &Solver::dt)
      .def_property_readonly("steps", &Solver::steps)
      .def_property_readonly("smoothing_length", &Solver::smoothing_length)
      .def_property_readonly("support", &Solver::support)
      .def_property_readonly("list_radius", &Solver::list_radius)
      .def_property_readonly("list_builds", &Solver::list_builds)
      .def_property_readonly("mean_neighbors", &Solver::mean_neighbors)
      .def_property_readonly("bytes_per_particle", &Solver::bytes_per_particle)
      .def_property_readonly("dt_limits", [](const Solver& s) {
        const auto& L = s.limits();
        py::dict d;
        d["acoustic"] = L.acoustic;
        d["viscous"] = L.viscous;
        d["force"] = L.force;
        d["capillary"] = L.capillary;
        d["binding"] = std::string(L.binding());
        return d;
      })
      .def("neighbors_of", &Solver::neighbors_of, py::arg("i"),
           "Particle i's neighbour list (support + skin); a wall particle's holds its fluid-like neighbours only.")
      .def_property_readonly("interface_particles", [](const Solver& s) {
        const auto& v = s.interface_particles();
        return py::array_t<Index>(static_cast<py::ssize_t>(v.size()), v.data());
      }, "Fluid particles within one support of another phase (a copy).")
      .def_property_readonly("interface_normals", [](const Solver& s) {
        const auto& v = s.interface_normals();
        return py::array_t<Real>({static_cast<py::ssize_t>(v.size() / 3), py::ssize_t{3}}, v.data());
      }, "(n, 3) interface normal (nx, ny) and delta = |grad C| [1/m] per particle (a copy).")
      .def_property_readonly("interface_valid", [](const Solver& s) {
        const auto& v = s.interface_valid();
        return py::array_t<std::uint8_t>(static_cast<py::ssize_t>(v.size()), v.data());
      }, "1 per particle whose own normal enters the curvature, 0 otherwise (a copy).")
      .def("timers", [](const Solver& s) {
        const auto& t = s.timers();
        py::dict d;
        d["neighbour_search"] = t.neighbours;
        d["density"] = t.density;
        d["walls"] = t.walls;
        d["forces"] = t.forces;
        d["integration"] = t.integration;
        return d;
      }, "Seconds spent in each phase of the step since the last reset_timers().")
      .def("reset_timers", &Solver::reset_timers)
      .def("kinetic_energy", &Solver::kinetic_energy)
      .def("max_fluid_speed", &Solver::max_fluid_speed)
      .def("total_fluid_mass", &Solver::total_fluid_mass)
      .def_property_readonly("size", [](const Solver& s) { return s.particles().size(); })
      .def("sample", [](Solver& s, DArr points, int liquid_phase) {
             require_shape(points, points.ndim() == 2 ? points.shape(0) : -1, 2, "points");
             std::vector<Real> pts(points.data(), points.data() + points.size());
             std::vector<Real> out;
             {
               py::gil_scoped_release release;
               out = s.sample(pts, liquid_phase);
             }
             py::array_t<Real> a({points.shape(0), static_cast<py::ssize_t>(kSampleColumns)});
             std::copy(out.begin(), out.end(), a.mutable_data());
             return a;
           }, py::arg("points").noconvert(), py::arg("liquid_phase"),
           "(m, 4) Shepard-interpolated weight, liquid fraction, u, v at (m, 2) points (a new array).")
      .def("force_on_walls", [](Solver& s, py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> body) {
             if (body.ndim() != 1 || body.shape(0) != s.particles().size())
               throw py::value_error("body must be a flag per particle, shape (" +
                                     std::to_string(s.particles().size()) + ",)");
             std::vector<std::uint8_t> flags(body.data(), body.data() + body.size());
             py::gil_scoped_release release;
             return s.force_on_walls(flags);
           }, py::arg("body"),
           "(F_px, F_py, F_vx, F_vy, F_tx, F_ty) [N/m]: the pressure, viscous and transport-velocity stress force "
           "of the fluid on the flagged wall particles.")
      .def_property_readonly("mass_in", &Solver::mass_in, "Mass that entered per phase [kg/m].")
      .def_property_readonly("mass_out", &Solver::mass_out, "Mass that left per phase [kg/m].")
      .def_property_readonly("mass_lost", &Solver::mass_lost, "Mass of fluid that escaped the domain per phase [kg/m].")
      .def("fluid_mass_by_phase", &Solver::fluid_mass_by_phase, "Fluid mass per phase [kg/m].")
      .def_property_readonly("positions_at_build", [](const Solver& s) {
        const auto& v = s.positions_at_build();
        return py::array_t<Real>({static_cast<py::ssize_t>(v.size() / 2), py::ssize_t{2}}, v.data());
      }, "(n, 2) positions the neighbour lists were last built at (a copy).")
      .def_property_readonly("travel_since_build", &Solver::travel_since_build)
      .def_property_readonly("last_reorder_step", &Solver::last_reorder_step)
      .def_property_readonly("next_id", [](const Solver& s) { return s.particles().next_id(); })
      .def("restore", [](Solver& s, double time, long steps, long list_builds, long last_reorder_step, double travel,
                         DArr pos_at_build, std::vector<Real> mass_in, std::vector<Real> mass_out,
                         std::vector<Real> mass_lost, std::int32_t next_id) {
             require_shape(pos_at_build, s.particles().size(), 2, "positions_at_build");
             std::vector<Real> pb(pos_at_build.data(), pos_at_build.data() + pos_at_build.size());
             py::gil_scoped_release release;
             s.restore(time, steps, list_builds, last_reorder_step, travel, pb, mass_in, mass_out, mass_lost, next_id);
           }, py::arg("time"), py::arg("steps"), py::arg("list_builds"), py::arg("last_reorder_step"),
           py::arg("travel_since_build"), py::arg("positions_at_build").noconvert(), py::arg("mass_in"),
           py::arg("mass_out"), py::arg("mass_lost"), py::arg("next_id"),
           "Resumes from a checkpoint: call after loading every particle field.")
      .def_property("outlet_mean_speed", &Solver::outlet_mean_speed, &Solver::set_outlet_mean_speed,
                    "Mean outward speed of the fluid at a characteristic outlet [m/s] (checkpointed state).")
      .def_property_readonly("list_stale", [](const Solver& s) { return !std::isfinite(s.travel_since_build()); });

  bind_field_view(solver, "pos", &Particles::pos, 2, "(n, 2) positions [m]");
  bind_field_view(solver, "vel", &Particles::vel, 2, "(n, 2) velocities [m/s]");
  bind_field_view(solver, "acc", &Particles::acc, 2, "(n, 2) accelerations [m/s^2]");
  bind_field_view(solver, "wall_vel", &Particles::wall_vel, 2, "(n, 2) prescribed wall velocities [m/s]");
  bind_field_view(solver, "rho", &Particles::rho, 1, "(n,) density [kg/m^3]");
  bind_field_view(solver, "p", &Particles::p, 1, "(n,) pressure [Pa]");
  bind_field_view(solver, "mass", &Particles::mass, 1, "(n,) mass per unit depth [kg/m]");
  bind_field_view(solver, "vol", &Particles::vol, 1, "(n,) volume per unit depth [m^2]");
  bind_field_view(solver, "shear_switch", &Particles::shear_switch, 1,
                  "(n,) Balsara's |div u| / (|div u| + |curl u|) of the last step (Riemann dissipation) [-]");
  bind_field_view(solver, "transport_acc", &Particles::transport_acc, 2,
                  "(n, 2) background-pressure push of the transport velocity, last step [m/s^2]");
  bind_field_view(solver, "phase", &Particles::phase, 1, "(n,) phase index");
  bind_field_view(solver, "kind", &Particles::kind, 1, "(n,) particle kind");
  bind_field_view(solver, "id", &Particles::id, 1, "(n,) particle id");
  bind_field_view(solver, "group", &Particles::group, 1, "(n,) visibility group (0: sees all fluid)");

}
