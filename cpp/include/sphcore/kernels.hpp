// Smoothing kernels as value objects: no static state, so several solvers can live in one
// process. Each is parameterised by its support radius R (the paper's "h = 3 dx" is this
// cut-off radius) and gives W(r) and (1/r) dW/dr, the form every gradient pass needs.
// Both are branch-free (select.hpp): a pair loop over a disordered list would otherwise
// mispredict the jumps the compiler makes of the max(., 0) terms and of the r -> 0 guard.
// They are templates on the number type T: Real, or a vector of lanes (simd.hpp), for which
// `inside` gives a lane mask.
#pragma once
#include <cmath>
#include "select.hpp"
#include "simd.hpp"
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

  // True wherever W or dW can be non-zero (ActivePairs): the max(3 - q, 0) term's test with a
  // margin of 1e-9, since another pass may round r one ulp differently. Pairs in the margin
  // add exactly zero.
  template <class T>
  auto inside(T r) const { return r * inv_h < T(3.0 * (1.0 + 1e-9)); }

  template <class T>
  T W(T r) const {
    const T q = r * inv_h;
    const T t3 = relu_sub(3.0, q), t2 = relu_sub(2.0, q), t1 = relu_sub(1.0, q);
    const T s3 = t3 * t3, s2 = t2 * t2, s1 = t1 * t1;
    // t^5 as t^4 t, summed in this order: the order the compiler chose when it was free to
    // reassociate (-fassociative-math), kept so that results did not move when it was dropped.
    // The two scaled terms come first so that, with FMA contraction, they are the products fused
    // into the sums (again as before).
    const T m2 = (s2 * s2) * (6.0 * t2), m1 = (s1 * s1) * (15.0 * t1);
    return sigma * (((s3 * s3) * t3 - m2) + m1);
  }
  // (1/r) dW/dr, finite at r -> 0 (the q^4 terms vanish with r).
  template <class T>
  T dW_over_r(T r) const {
    const T q = r * inv_h;
    const T t3 = relu_sub(3.0, q), t2 = relu_sub(2.0, q), t1 = relu_sub(1.0, q);
    const T s3 = t3 * t3, s2 = t2 * t2, s1 = t1 * t1;
    const T m2 = (s2 * s2) * 6.0, m1 = (s1 * s1) * 15.0;
    const T d = -5.0 * (((s3 * s3) - m2) + m1);
    // dW/dr = sigma * d / h; divide by r = q h. At r = 0 the quotient is 0 / 0: masked to 0.
    return select_gt(q, 1e-12, (sigma * inv_h) * d / r);
  }
  // The same with 1/r given, from a divide the caller shares with another term (the vector
  // force pass): one divide less per pair, and 1/r rounded differently by an ulp or two.
  template <class T>
  T dW_over_r(T r, T inv_r) const {
    const T q = r * inv_h;
    const T t3 = relu_sub(3.0, q), t2 = relu_sub(2.0, q), t1 = relu_sub(1.0, q);
    const T s3 = t3 * t3, s2 = t2 * t2, s1 = t1 * t1;
    const T m2 = (s2 * s2) * 6.0, m1 = (s1 * s1) * 15.0;
    const T d = -5.0 * (((s3 * s3) - m2) + m1);
    return select_gt(q, 1e-12, ((sigma * inv_h) * d) * inv_r);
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

  // True wherever W or dW can be non-zero: the max(1 - q/2, 0) term's test with a margin of 1e-9
  // (see QuinticSpline::inside).
  template <class T>
  auto inside(T r) const { return T(0.5) * (r * inv_h) < T(1.0 + 1e-9); }

  template <class T>
  T W(T r) const {
    const T q = r * inv_h;
    const T t = relu_sub(1.0, 0.5 * q);
    const T t2 = t * t;
    return sigma * t2 * t2 * (2.0 * q + 1.0);
  }
  // dW/dr = sigma * (-5 q) (1 - q/2)^3 / h, so (1/r) dW/dr = -5 sigma (1 - q/2)^3 / h^2.
  template <class T>
  T dW_over_r(T r) const {
    const T q = r * inv_h;
    const T t = relu_sub(1.0, 0.5 * q);
    return -5.0 * sigma * t * t * t * inv_h * inv_h;
  }
  template <class T>
  T dW_over_r(T r, T /*inv_r: not needed*/) const {
    return dW_over_r(r);
  }
};

enum class KernelKind : std::int32_t { Quintic = 0, WendlandC2 = 1 };

}  // namespace sphcore
