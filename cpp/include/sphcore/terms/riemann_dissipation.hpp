// Acoustic dissipation of a pair: the dissipative part of the pressure of the linearised
// Riemann problem between particles a and b, with the low-dissipation limiter of Zhang, Hu &
// Adams 2017 (J. Comput. Phys. 335:605, Eqs. 15-20):
//   P*_diss = rho_a rho_b / (rho_a + rho_b) beta dU,   beta = min(eta max(dU, 0), c),
// dU = -(u_a - u_b) . (r_a - r_b) / r the speed at which the pair closes. It acts only on a
// closing pair and grows with dU^2 while the limiter holds, so it removes the particle-scale
// pressure noise (neighbours closing at a few m/s) and hardly touches a smooth flow or a
// long sound wave, whose neighbours close at a speed of order dx / wavelength of its amplitude.
// It needs no density equation: it works with the summation density of Eq. 5.
//
// The increment returned is 2 P*_diss: the pair pressure of Eq. 7 is p_a + p_b, which is
// 2 P* for equal densities. It is symmetric in a and b, so the pair force stays antisymmetric
// and linear momentum is conserved; it is >= 0 on a closing pair, so it only removes energy.
#pragma once
#include <algorithm>
#include "../select.hpp"
#include "../types.hpp"

namespace sphcore::terms {

// closing = dU [m/s]; eta the limiter's slope (Zhang et al.: 3); c the phase's sound speed.
inline Real riemann_pressure_increment(Real eta, Real c, Real rhoa, Real rhob, Real closing) {
  const Real beta = std::min(eta * relu(closing), c);
  return 2.0 * rhoa * rhob / (rhoa + rhob) * beta * closing;
}

}  // namespace sphcore::terms
