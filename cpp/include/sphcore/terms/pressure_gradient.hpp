// Pressure force, paper Eq. 7 (Monaghan 2005 symmetric form):
//   f_a,p = - sum_b V_b (p_a + p_b) grad W_ab
// F_ab = -F_ba pairwise, so linear momentum is conserved; the p_back part of p is the
// artificial term of Eq. 9 that keeps the particle lattice from opening holes.
#pragma once
#include "../types.hpp"

namespace sphcore::terms {

// dW_r = (1/r) dW/dr at r_ab; (dx, dy) = r_a - r_b, so grad_a W_ab = (dx, dy) dW_r.
inline void pressure_gradient(Real Vb, Real pa, Real pb, Real dW_r, Real dx, Real dy, Real& fx, Real& fy) {
  const Real s = -Vb * (pa + pb) * dW_r;  // Eq. 7
  fx += s * dx;
  fy += s * dy;
}

}  // namespace sphcore::terms
