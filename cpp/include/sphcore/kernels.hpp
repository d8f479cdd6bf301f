// Smoothing kernels as value objects: no static state, so several solvers can live in one
// process. Each is parameterised by its support radius R (the paper's "h = 3 dx" is this
// cut-off radius) and gives W(r) and (1/r) dW/dr, the form every gradient pass needs.
#pragma once
#include <cmath>
#include "types.hpp"

namespace sphcore {

// Quintic spline (Morris, Fox & Zhu 1997), 2D. q = r / h_s with h_s = R / 3:
//   W = 7 / (478 pi h_s^2) [ (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5 ], each bracket only where positive.
struct QuinticSpline {
  static constexpr const char* name = "quintic";
  static constexpr Real support_over_h = 3.0;
  Real support, h, inv_h, sigma, support2;

  explicit QuinticSpline(Real support_radius)
      : support(support_radius), h(support_radius / support_over_h), inv_h(1.0 / h),
        sigma(7.0 / (478.0 * M_PI * h * h)), support2(support_radius * support_radius) {}

  Real W(Real r) const {
    const Real q = r * inv_h;
    const Real t3 = std::max<Real>(3.0 - q, 0.0), t2 = std::max<Real>(2.0 - q, 0.0),
               t1 = std::max<Real>(1.0 - q, 0.0);
    const Real p3 = t3 * t3 * t3 * t3 * t3, p2 = t2 * t2 * t2 * t2 * t2, p1 = t1 * t1 * t1 * t1 * t1;
    return sigma * (p3 - 6.0 * p2 + 15.0 * p1);
  }
  // (1/r) dW/dr, finite at r -> 0 (the q^4 terms vanish with r).
  Real dW_over_r(Real r) const {
    const Real q = r * inv_h;
    const Real t3 = std::max<Real>(3.0 - q, 0.0), t2 = std::max<Real>(2.0 - q, 0.0),
               t1 = std::max<Real>(1.0 - q, 0.0);
    const Real d = -5.0 * (t3 * t3 * t3 * t3 - 6.0 * t2 * t2 * t2 * t2 + 15.0 * t1 * t1 * t1 * t1);
    // dW/dr = sigma * d / h; divide by r = q h.
    return (q > 1e-12) ? sigma * d * inv_h / r : 0.0;
  }
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation), 2D. q = r / h_s, h_s = R / 2:
//   W = 7 / (4 pi h_s^2) (1 - q/2)^4 (2 q + 1).
struct WendlandC2 {
  static constexpr const char* name = "wendland_c2";
  static constexpr Real support_over_h = 2.0;
  Real support, h, inv_h, sigma, support2;

  explicit WendlandC2(Real support_radius)
      : support(support_radius), h(support_radius / support_over_h), inv_h(1.0 / h),
        sigma(7.0 / (4.0 * M_PI * h * h)), support2(support_radius * support_radius) {}

  Real W(Real r) const {
    const Real q = r * inv_h;
    const Real t = std::max<Real>(1.0 - 0.5 * q, 0.0);
    const Real t2 = t * t;
    return sigma * t2 * t2 * (2.0 * q + 1.0);
  }
  // dW/dr = sigma * (-5 q) (1 - q/2)^3 / h, so (1/r) dW/dr = -5 sigma (1 - q/2)^3 / h^2.
  Real dW_over_r(Real r) const {
    const Real q = r * inv_h;
    const Real t = std::max<Real>(1.0 - 0.5 * q, 0.0);
    return -5.0 * sigma * t * t * t * inv_h * inv_h;
  }
};

enum class KernelKind : std::int32_t { Quintic = 0, WendlandC2 = 1 };

}  // namespace sphcore
