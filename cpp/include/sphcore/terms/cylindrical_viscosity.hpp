// The cylindrical corrections of the viscous Laplacian for the centre slice of an axisymmetric
// flow (paper Eqs. 11-12), with y the distance from the axis:
//   axial:  Lap_cyl(U_x) = Lap_cart(U_x) + (1/y) dU_x/dy
//   radial: Lap_cyl(U_y) = Lap_cart(U_y) + (1/y) dU_y/dy - U_y / y^2
// each extra term multiplied by eps_y = 1 - exp(-y^2 / h^2) (the paper's h = 3 dx by default)
// to remove the singularity on the axis. dU/dy is the SPH gradient
// sum_b V_b (u_b - u_a) dW_ab/dy_a, normalised by its response to the field y so that it is
// exact for a linear field even where the support is cut (walls take their ghost velocity,
// so a no-slip wall completes the support as in the viscous term).
#pragma once
#include <cmath>
#include <vector>
#include "../domain.hpp"
#include "../eos.hpp"
#include "../neighbor_search.hpp"
#include "../particles.hpp"

namespace sphcore::terms {

struct SliceGeometry {
  Real axis_y = 0.0;     // y of the axis [m]
  Real x_origin = 0.0;   // x of the nozzle exit, where eps_x = 1 [m]
  Real hoop_length = 0;  // L_c of eps_x [m]; <= 0: eps_x = 1 everywhere
  Real h_damp = 0;       // h of eps_y [m]
  Real eps_y(Real y) const { return 1.0 - std::exp(-y * y / (h_damp * h_damp)); }
  Real eps_x(Real x) const {
    if (hoop_length <= 0) return 1.0;
    const Real s = (x - x_origin) / hoop_length;
    return (s >= 0 && s <= 1) ? std::pow(1.0 - s, 0.2) : 0.0;  // paper Eq. 10
  }
};

template <class Kernel>
void cylindrical_viscosity(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                           const std::vector<Phase>& phases, const std::vector<Real>& ghost_vel,
                           const SliceGeometry& geo, const ActivePairs& active) {
  const Index n = ps.size();
#pragma omp parallel for schedule(static)
  for (Index a = 0; a < n; ++a) {
    if (!ps.is_fluid(a)) continue;
    const Real y = ps.pos[2 * a + 1] - geo.axis_y;
    const Real eps = geo.eps_y(y);
    if (eps < 1e-12) continue;
    const Real xa = ps.pos[2 * a], ya = ps.pos[2 * a + 1];
    const PeriodicWrap wrap(dom);
    const Real uxa = ps.vel[2 * a], uya = ps.vel[2 * a + 1];
    Real gx = 0, gy = 0, norm = 0;
    // Only the entries inside the support: the skin's pairs add exactly zero.
    for_each_active(nl, active, a, [&](const Index b) {
      Real dx = xa - ps.pos[2 * b], dy = ya - ps.pos[2 * b + 1];
      wrap(dx, dy);
      const Real w = ps.vol[b] * kernel.dW_over_r(std::sqrt(dx * dx + dy * dy)) * dy;  // V_b dW_ab/dy_a
      const bool fluid_b = ps.is_fluid(b);
      const Real uxb = fluid_b ? ps.vel[2 * b] : ghost_vel[2 * b];
      const Real uyb = fluid_b ? ps.vel[2 * b + 1] : ghost_vel[2 * b + 1];
      gx += (uxb - uxa) * w;
      gy += (uyb - uya) * w;
      norm -= dy * w;  // the same sum applied to the field y
    });
    if (norm <= 0) continue;
    const Real dux_dy = gx / norm, duy_dy = gy / norm;
    const Real nu = phases[ps.phase[a]].mu / ps.rho[a];
    ps.acc[2 * a] += eps * nu * dux_dy / y;                      // Eq. 12
    ps.acc[2 * a + 1] += eps * nu * (duy_dy / y - uya / (y * y));  // Eq. 11
  }
}

}  // namespace sphcore::terms
