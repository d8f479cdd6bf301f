// Viscous force, paper Eq. 7 with the prefactor K = 2 (d + 2) = 8 in 2D (Macia et al. 2011,
// Prog. Theor. Phys. 125:1091):
//   f_a,v = K sum_b V_b mu_bar (u_ab . r_ab) / (r_ab^2 + eta^2) grad W_ab,   eta = 0.1 h
// For a divergence-free field this sum approximates mu_bar Laplacian(u). The inter-particle
// viscosity is the density-weighted mean mu_bar = (rho_a mu_b + rho_b mu_a) / (rho_a + rho_b).
#pragma once
#include "../select.hpp"
#include "../types.hpp"

namespace sphcore::terms {

inline Real mean_viscosity(Real rho_a, Real rho_b, Real mu_a, Real mu_b) {
  return (rho_a * mu_b + rho_b * mu_a) / (rho_a + rho_b);
}

// Harmonic mean 2 mu_a mu_b / (mu_a + mu_b) (Cleary 1998): the series resistance of two layers,
// which keeps the shear stress continuous across an interface. The density-weighted mean above
// gives a gas particle beside the liquid mu_g + mu_l rho_g / rho_l, 12 mu_g for Table 1, and
// drags the first gas rows with the liquid (layered_couette: 7 % error against 0.4 %).
inline Real harmonic_viscosity(Real mu_a, Real mu_b) {
  const Real s = mu_a + mu_b;
  return s > 0 ? 2.0 * mu_a * mu_b / s : 0.0;
}

// T: Real, or a vector of lanes (simd.hpp).
template <class T>
inline void viscosity_macia2011(Real K, T Vb, T mu_bar, Real eta2, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) {
  const T r2 = dx * dx + dy * dy;
  // Eq. 7, multiplied in the order the compiler chose when it was free to reassociate.
  const T s = ((dot2(dux, dx, duy, dy) * Vb) * (mu_bar * K)) / (r2 + eta2) * dW_r;  // Eq. 7
  fx += s * dx;
  fy += s * dy;
}

// The same with inv_den = 1 / (r_ab^2 + eta^2) given (the vector force pass shares one divide
// between it and the kernel gradient's 1/r).
template <class T>
inline void viscosity_macia2011_inv(Real K, T Vb, T mu_bar, T inv_den, T dW_r, T dx, T dy, T dux, T duy, T& fx,
                                    T& fy) {
  const T s = (((dot2(dux, dx, duy, dy) * Vb) * (mu_bar * K)) * inv_den) * dW_r;  // Eq. 7
  fx += s * dx;
  fy += s * dy;
}

}  // namespace sphcore::terms
