// Scalar and index types shared by the whole core.
#pragma once
#include <cstdint>
#include <Eigen/Core>

namespace sphcore {

using Real = double;
using Index = std::int32_t;  // particle indices: 2^31 particles is far beyond a 2D slice
using Vec2 = Eigen::Matrix<Real, 2, 1>;

// What a particle is. Fluid particles move and carry the physics; Wall (no-slip) and SlipWall
// (free-slip) particles are Adami 2012 dummies; buffer kinds are for the open boundaries.
enum class Kind : std::int32_t { Fluid = 0, Wall = 1, SlipWall = 2, Inflow = 3, Outflow = 4 };

// Fluid and the buffer particles of open boundaries carry a fluid's velocity and phase; walls
// do not.
inline bool is_fluid_like(std::int32_t kind) {
  return kind == static_cast<std::int32_t>(Kind::Fluid) || kind >= static_cast<std::int32_t>(Kind::Inflow);
}

}  // namespace sphcore
