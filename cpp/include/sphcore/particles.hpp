// Structure-of-arrays particle set with a dynamic count.
//
// Every field is one contiguous std::vector so that a pass streams through memory and Python
// sees each field as a NumPy view. Capacity grows geometrically, so adding particles at an
// inflow does not reallocate every step; removing compacts in place. A view taken from Python
// is valid only until the count changes (or capacity grows): take it again after that.
#pragma once
#include <string>
#include <vector>
#include "types.hpp"

namespace sphcore {

struct Particles {
  // Per-particle fields. Vectors are stored interleaved (x0, y0, x1, y1, ...) so that Python
  // sees an (n, 2) C-contiguous array.
  std::vector<Real> pos, vel, acc;
  std::vector<Real> wall_vel;  // prescribed velocity of wall particles (zero for fluid)
  std::vector<Real> rho, p, mass, vol;
  // Balsara's factor |div u| / (|div u| + |curl u|) of the last force evaluation, which scales
  // the Riemann dissipation of the next (fluid_passes.hpp); a field so that it follows the
  // particle through reorderings, inflows and outflows. Zero until the first evaluation.
  std::vector<Real> shear_switch;
  // Background-pressure acceleration of the transport-velocity formulation from the last force
  // evaluation (terms/transport_velocity.hpp), interleaved: the next drift moves a particle at
  // u + (dt/2) transport_acc. Zero when the formulation is off.
  std::vector<Real> transport_acc;
  std::vector<std::int32_t> phase, kind, id;
  // Visibility group (see NeighborList::build): 0 for particles that see everything, k > 0 for
  // those that belong to duct k of a nozzle, so that fluids on the two sides of a wall thinner
  // than the kernel support do not interact through it.
  std::vector<std::int32_t> group;

  Index size() const { return static_cast<Index>(rho.size()); }

  // Appends n particles; fields not given are zero. Returns the index of the first one.
  Index append(Index n);
  // Removes the particles whose flag is non-zero, keeping the order of the others.
  void remove_flagged(const std::vector<std::uint8_t>& flag);
  // Reorders all fields so that particle i of the result is particle order[i] of before.
  void permute(const std::vector<Index>& order);
  void reserve(Index n);
  std::size_t bytes_per_particle() const;

  Vec2 position(Index i) const { return {pos[2 * i], pos[2 * i + 1]}; }
  Vec2 velocity(Index i) const { return {vel[2 * i], vel[2 * i + 1]}; }
  bool is_fluid(Index i) const { return kind[i] == static_cast<std::int32_t>(Kind::Fluid); }
  std::int32_t next_id() const { return next_id_; }
  void set_next_id(std::int32_t n) { next_id_ = n; }

 private:
  std::int32_t next_id_ = 0;
  std::vector<Real> scratch_real_;
  std::vector<std::int32_t> scratch_int_;
};

}  // namespace sphcore
