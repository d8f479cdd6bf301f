// Adaptive time-step limits of an explicit weakly-compressible scheme (Monaghan 1992;
// Morris, Fox & Zhu 1997), each with its own safety factor. h_s is the kernel's smoothing
// length (support / 3 for the quintic spline, so h_s = dx at the paper's 3 dx support).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include "../types.hpp"

namespace sphcore {

struct TimeStepFactors {
  Real acoustic = 0.25;  // dt <= C_a h_s / (c_max + |u|_max)
  Real viscous = 0.125;  // dt <= C_v h_s^2 / nu_max
  Real force = 0.25;     // dt <= C_f sqrt(h_s / |a|_max)   (body force and all others)
  Real capillary = 0.25; // dt <= C_s sqrt(rho_mean h_s^3 / (2 pi sigma))  (Brackbill et al. 1992)
  Real dt_max = std::numeric_limits<Real>::infinity();
};

struct TimeStepLimits {
  Real acoustic, viscous, force, capillary;
  Real dt() const { return std::min({acoustic, viscous, force, capillary}); }
  const char* binding() const {
    const Real d = dt();
    return d == acoustic ? "acoustic" : (d == viscous ? "viscous" : (d == force ? "force" : "capillary"));
  }
};

// rho_sigma: mean density of the phases that meet at an interface; sigma = 0: no interface.
inline TimeStepLimits time_step_limits(const TimeStepFactors& f, Real h_s, Real c_max, Real u_max, Real nu_max,
                                       Real a_max, Real sigma = 0.0, Real rho_sigma = 0.0) {
  const Real inf = std::numeric_limits<Real>::infinity();
  TimeStepLimits L;
  L.acoustic = f.acoustic * h_s / (c_max + u_max);
  L.viscous = nu_max > 0 ? f.viscous * h_s * h_s / nu_max : inf;
  L.force = a_max > 0 ? f.force * std::sqrt(h_s / a_max) : inf;
  L.capillary = sigma > 0 ? f.capillary * std::sqrt(rho_sigma * h_s * h_s * h_s / (2.0 * M_PI * sigma)) : inf;
  L.acoustic = std::min(L.acoustic, f.dt_max);
  return L;
}

}  // namespace sphcore
