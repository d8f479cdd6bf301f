// Tait equation of state per phase (paper Eq. 8):
//   p = rho0 c^2 / gamma [ (rho / rho0)^gamma - 1 ] + p_back
// With gamma = 1 it reduces to the isothermal gas law p = c^2 (rho - rho0) + p_back.
#pragma once
#include <cmath>
#include "types.hpp"

namespace sphcore {

struct Phase {
  Real rho0 = 1000.0;  // reference density [kg/m^3]
  Real c = 10.0;       // (artificial) speed of sound [m/s]
  Real gamma = 7.0;    // polytropic exponent [-]
  Real mu = 1e-3;      // dynamic viscosity [Pa s]
  Real sigma = 0.0;    // surface tension against the other phases [N/m]
};

inline Real power_of(Real x, Real gamma) {
  // gamma = 1 and 7 are the paper's two phases: avoid pow() for them.
  if (gamma == 1.0) return x;
  // x^7 as x^3 x^4: the products the compiler formed when it was free to reassociate.
  if (gamma == 7.0) { const Real x2 = x * x; return (x * x2) * (x2 * x2); }
  return std::pow(x, gamma);
}

inline Real tait_pressure(const Phase& ph, Real rho, Real p_back) {  // Eq. 8
  return ph.rho0 * ph.c * ph.c / ph.gamma * (power_of(rho / ph.rho0, ph.gamma) - 1.0) + p_back;
}

// Inverse of Eq. 8: the density that gives pressure p (used to start a scene in equilibrium).
inline Real tait_density(const Phase& ph, Real p, Real p_back) {
  const Real base = 1.0 + ph.gamma * (p - p_back) / (ph.rho0 * ph.c * ph.c);
  return ph.rho0 * std::pow(base, 1.0 / ph.gamma);
}

}  // namespace sphcore
