// The cylindrical corrections of the viscous Laplacian for the centre slice of an axisymmetric
// flow (paper Eqs. 11-12), with y the distance from the axis:
//   axial:  Lap_cyl(U_x) = Lap_cart(U_x) + (1/y) dU_x/dy
//   radial: Lap_cyl(U_y) = Lap_cart(U_y) + (1/y) dU_y/dy - U_y / y^2
// each extra term multiplied by eps_y = 1 - exp(-y^2 / h^2) (the paper's h = 3 dx by default)
// to remove the singularity on the axis. dU/dy is the SPH gradient
// sum_b V_b (u_b - u_a) dW_ab/dy_a, normalised by its response to the field y so that it is
// exact for a linear field even where the support is cut (walls take their ghost velocity,
// so a no-slip wall completes the support as in the viscous term).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>
#include "../types.hpp"

namespace sphcore::terms {

struct SliceGeometry {
  Real axis_y = 0.0;     // y of the axis [m]
  Real x_origin = 0.0;   // x of the nozzle exit, where eps_x = 1 [m]
  Real hoop_length = 0;  // L_c of eps_x [m]; <= 0: eps_x = 1 everywhere
  Real h_damp = 0;       // h of eps_y [m]
  Real eps_y(Real y) const { return 1.0 - std::exp(-y * y / (h_damp * h_damp)); }
  Real eps_x(Real x) const {
    if (hoop_length <= 0) return 1.0;
    const Real s = (x - x_origin) / hoop_length;
    return (s >= 0 && s <= 1) ? std::pow(1.0 - s, 0.2) : 0.0;  // paper Eq. 10
  }
};

// The sums over the neighbours are made by the force pass (fluid_passes.hpp), which has every
// factor of them at hand: with w_ab = V_b dW_ab/dy_a (walls with their ghost velocity),
//   gx = sum_b (u_b,x - u_a,x) w_ab,  gy = sum_b (u_b,y - u_a,y) w_ab,  norm = -sum_b dy_ab w_ab.
// This closes them for one particle at distance y from the axis: the increments of its
// acceleration (zero where eps_y < 1e-12 or the normalisation is not positive).
inline void cylindrical_viscosity_increment(const SliceGeometry& geo, Real y, Real uya, Real nu, Real gx, Real gy,
                                            Real norm, Real& dax, Real& day) {
  dax = 0;
  day = 0;
  const Real eps = geo.eps_y(y);
  if (eps < 1e-12 || norm <= 0) return;
  const Real dux_dy = gx / norm, duy_dy = gy / norm;
  dax = eps * nu * dux_dy / y;                      // Eq. 12
  day = eps * nu * (duy_dy / y - uya / (y * y));    // Eq. 11
}

// The force pass's part of the term: where to add the increments. A particle that surface
// tension visits gets them after that pass (in `deferred`, in the order the separate passes
// added them), every other one at once.
struct CylindricalViscosity {
  SliceGeometry geo;
  const std::uint8_t* defer = nullptr;  // per particle: add later (near an interface)
  Real* deferred = nullptr;             // (dax, day) per particle, written where defer is set

  // Particle i's increment goes to its acceleration now, or is kept for later where deferred.
  void apply(std::size_t i, Real dax, Real day, Real* acc) const {
    if (defer && defer[i]) {
      deferred[2 * i] = dax;
      deferred[2 * i + 1] = day;
    } else {
      acc[2 * i] += dax;
      acc[2 * i + 1] += day;
    }
  }
};

}  // namespace sphcore::terms
