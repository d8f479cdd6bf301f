// Pressure force, paper Eq. 7 (Monaghan 2005 symmetric form):
//   f_a,p = - sum_b V_b (p_a + p_b) grad W_ab
// F_ab = -F_ba pairwise, so linear momentum is conserved; the p_back part of p is the
// artificial term of Eq. 9 that keeps the particle lattice from opening holes.
#pragma once
#include "../types.hpp"

namespace sphcore::terms {

// dW_r = (1/r) dW/dr at r_ab; (dx, dy) = r_a - r_b, so grad_a W_ab = (dx, dy) dW_r.
// T: Real, or a vector of lanes (simd.hpp).
template <class T>
inline void pressure_gradient(T Vb, T pa, T pb, T dW_r, T dx, T dy, T& fx, T& fy) {
  const T s = -Vb * (pa + pb) * dW_r;  // Eq. 7
  fx += s * dx;
  fy += s * dy;
}

}  // namespace sphcore::terms
