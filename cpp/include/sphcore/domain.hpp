// The rectangular domain and its periodic directions.
#pragma once
#include <cmath>
#include "select.hpp"
#include "types.hpp"

namespace sphcore {

struct Domain {
  Vec2 lo{0.0, 0.0}, hi{1.0, 1.0};
  bool periodic_x = false, periodic_y = false;

  Real length_x() const { return hi.x() - lo.x(); }
  Real length_y() const { return hi.y() - lo.y(); }

  // Minimum-image displacement r_a - r_b. The branch is taken the same way for every pair of
  // a scene, so it predicts perfectly and costs next to nothing where nothing is periodic.
  void wrap_displacement(Real& dx, Real& dy) const {
    if (periodic_x) {
      const Real L = length_x();
      if (dx > 0.5 * L) dx -= L; else if (dx < -0.5 * L) dx += L;
    }
    if (periodic_y) {
      const Real L = length_y();
      if (dy > 0.5 * L) dy -= L; else if (dy < -0.5 * L) dy += L;
    }
  }
  // Brings a position back into [lo, hi) along periodic directions.
  void wrap_position(Real& x, Real& y) const {
    if (periodic_x) { const Real L = length_x(); x = lo.x() + (x - lo.x()) - L * std::floor((x - lo.x()) / L); }
    if (periodic_y) { const Real L = length_y(); y = lo.y() + (y - lo.y()) - L * std::floor((y - lo.y()) / L); }
  }
  bool contains(Real x, Real y) const {
    return x >= lo.x() && x <= hi.x() && y >= lo.y() && y <= hi.y();
  }
};

// The minimum-image displacement of Domain::wrap_displacement for pair loops: the periods and
// half-periods are computed once, and the wrap is two masked adds instead of jumps taken at
// random (a pair across the seam is rare but not predictable). Same bits as
// wrap_displacement: d - L, d + L or d. Make one per thread, inside the parallel region, so
// that its fields are the thread's own registers rather than loads through the shared frame.
struct PeriodicWrap {
  bool px, py;
  Real Lx, hLx, Ly, hLy;
  explicit PeriodicWrap(const Domain& d)
      : px(d.periodic_x), py(d.periodic_y), Lx(d.length_x()), hLx(0.5 * d.length_x()), Ly(d.length_y()),
        hLy(0.5 * d.length_y()) {}
  // T: Real, or a vector of lanes (simd.hpp).
  template <class T>
  void operator()(T& dx, T& dy) const {
    // The flags are the same for every pair of a scene: these branches predict perfectly.
    if (px) dx = (dx - select_gt(dx, T(hLx), T(Lx))) + select_gt(T(-hLx), dx, T(Lx));
    if (py) dy = (dy - select_gt(dy, T(hLy), T(Ly))) + select_gt(T(-hLy), dy, T(Ly));
  }
};

}  // namespace sphcore
