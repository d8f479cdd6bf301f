// Viscous force of Morris, Fox & Zhu 1997 (J. Comput. Phys. 136:214, Eq. 8), volume form:
//   f_a,v = sum_b V_b 2 mu_bar (r_ab . grad W_ab) / (r_ab^2 + eta^2) u_ab
// It approximates div(mu grad u) with second moments of the neighbour positions only, which
// any lattice (square, hexagonal or sheared) makes isotropic. The paper's Eq. 7 form
// (viscosity_macia2011.hpp) needs isotropic fourth moments, which a lattice sliding in a
// laminar shear flow loses: its shear viscosity then drifts by a few per cent (see the
// poiseuille validation). Not pairwise central, so angular momentum is not conserved exactly.
#pragma once
#include "../types.hpp"

namespace sphcore::terms {

// T: Real, or a vector of lanes (simd.hpp).
template <class T>
inline void viscosity_morris1997(T Vb, T mu_bar, Real eta2, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) {
  const T r2 = dx * dx + dy * dy;
  const T s = 2.0 * Vb * mu_bar * r2 * dW_r / (r2 + eta2);  // r . grad W = r^2 dW_r
  fx += s * dux;
  fy += s * duy;
}

// The same with inv_den = 1 / (r_ab^2 + eta^2) given (see viscosity_macia2011_inv).
template <class T>
inline void viscosity_morris1997_inv(T Vb, T mu_bar, T inv_den, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) {
  const T r2 = dx * dx + dy * dy;
  const T s = (2.0 * Vb * mu_bar * r2 * dW_r) * inv_den;
  fx += s * dux;
  fy += s * duy;
}

}  // namespace sphcore::terms
