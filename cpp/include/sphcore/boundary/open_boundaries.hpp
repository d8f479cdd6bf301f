// Open boundaries with buffer layers: velocity inlets that create particles and a
// constant-pressure outlet that removes them.
//
// An inflow buffer is a band of Kind::Inflow particles, at least one kernel support deep, that
// move with their prescribed velocity and complete the support of the fluid beside the inlet.
// When one crosses the buffer's edge plane it becomes fluid and a copy re-enters the buffer one
// buffer length upstream, so the buffer keeps its lattice and the inflow rate is exactly the
// prescribed one. A fluid particle that crosses the outlet plane becomes Kind::Outflow: its
// pressure is set to p_back (the paper's constant-pressure outlet), its velocity is frozen to
// its outward component (no less than a least outward speed, so that it cannot drift back or
// sideways), and it is removed once it is one buffer length beyond the plane. The mass that enters and leaves is counted per phase.
//
// With `characteristic` set, the outlet is instead non-reflecting and bidirectional (after the
// "hybrid" outlet of Negi, Ramachandran & Haftu 2020, Comput. Methods Appl. Mech. Eng.
// 367:113119, and Lastiwka, Basa & Quinlan 2009): every step, each outflow particle with fluid
// neighbours takes the outgoing characteristic of the fluid beside it,
//   J = rho0 c (u_n - u_mean) + (p - p_mean),  p_buffer = p_mean + J / 2,
//   u_buffer = (u_mean + J / (2 rho0 c)) n,
// with u, p Shepard-interpolated from the fluid, p_mean = p_back and u_mean the mean outward
// speed of that fluid, relaxed over `relax_time`. An outgoing sound wave (p' = rho0 c u') then
// passes with J = 2 p' and the buffer carries it on; nothing comes back. The buffer moves with
// the fluid, so it neither runs ahead (leaving a gap that p_back fills by suction) nor lags;
// an outflow particle that moves back across the plane becomes fluid again.
//
// The update runs when the neighbour lists are rebuilt (every few steps, when particles may
// have moved half the Verlet skin), so a scene with open boundaries keeps the skin's saving;
// a particle is then at most skin / 2 past a plane before it is converted.
#pragma once
#include <limits>
#include <vector>
#include "../eos.hpp"
#include "../particles.hpp"

namespace sphcore::boundary {

struct InflowBuffer {
  std::int32_t group = 0;  // the visibility group of its particles (one buffer per group)
  Vec2 origin{0, 0};       // a point of the edge plane between buffer and fluid [m]
  Vec2 direction{1, 0};    // unit inflow direction, normal to the edge plane
  Real length = 0;         // buffer depth along `direction` [m]
};

struct Outlet {
  bool enabled = false;
  Vec2 origin{0, 0};     // a point of the outlet plane [m]
  Vec2 direction{1, 0};  // unit outward normal
  Real length = 0;       // depth of the outflow buffer [m]
  Real min_speed = 0;    // least outward speed of an outflow particle [m/s] (constant-pressure outlet)
  bool characteristic = false;  // non-reflecting, bidirectional outlet (see above)
  Real relax_time = 0;   // relaxation time of u_mean [s] (characteristic outlet)
};

// What the wall update needs for a characteristic outlet, and what it returns: the outward
// speed of the fluid beside each outflow particle (NaN where it has no fluid neighbour), summed
// afterwards in index order so that u_mean does not depend on the thread count.
struct OutletUpdate {
  Vec2 normal{1, 0};
  Real p_mean = 0, u_mean = 0;
  std::vector<Real> impedance;     // rho0 c per phase [kg/(m^2 s)]
  std::vector<Real> fluid_speed;   // per particle, written by update_walls_adami2012
};

// A duct's span on the release plane: open-cavity fluid that moves back behind the plane within
// it takes the duct's group again (OpenBoundaryParams::mouths).
struct DuctMouth {
  std::int32_t group = 0;
  Real y_lo = 0, y_hi = 0;  // [m]
};

struct OpenBoundaryParams {
  std::vector<InflowBuffer> inflows;
  Outlet outlet;
  // Fluid of a duct (group > 0) joins the open cavity (group 0) once x > release_x [m].
  Real release_x = std::numeric_limits<Real>::infinity();
  // Fluid of the open cavity (group 0) deeper than return_depth [m] behind the release plane,
  // within a mouth's span, takes that duct's group, and so sees the duct's walls again: the
  // cavity's own walls reach only one support behind the plane, and gas the start-up draws
  // further into a duct would otherwise see no wall there. Empty: group 0 stays group 0.
  std::vector<DuctMouth> mouths;
  Real return_depth = 0;
  // With open boundaries a fluid particle that leaves the domain (one that broke through a
  // wall) is removed and its mass counted as lost, instead of stopping the run.
  bool remove_escaped = false;
  bool active() const { return !inflows.empty() || outlet.enabled || release_x < std::numeric_limits<Real>::infinity(); }
};

// Mass per unit depth [kg/m] that entered and left the fluid, per phase.
struct MassCounters {
  std::vector<Real> in, out, lost;
};

// Applies the conversions above; returns true when the particle set or a group changed.
bool update_open_boundaries(Particles& ps, const OpenBoundaryParams& ob, const std::vector<Phase>& phases, Real p_back,
                            MassCounters& mass);

}  // namespace sphcore::boundary
