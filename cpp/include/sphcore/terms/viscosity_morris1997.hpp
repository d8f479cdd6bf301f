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

inline void viscosity_morris1997(Real Vb, Real mu_bar, Real eta2, Real dW_r, Real dx, Real dy, Real dux, Real duy,
                                 Real& fx, Real& fy) {
  const Real r2 = dx * dx + dy * dy;
  const Real s = 2.0 * Vb * mu_bar * r2 * dW_r / (r2 + eta2);  // r . grad W = r^2 dW_r
  fx += s * dux;
  fy += s * duy;
}

}  // namespace sphcore::terms
