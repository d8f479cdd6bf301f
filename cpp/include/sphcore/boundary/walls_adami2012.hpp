// Generalised wall boundary condition of Adami, Hu & Adams 2012 (J. Comput. Phys. 231:7057).
//
// Wall (dummy) particles carry a pressure extrapolated from the fluid, including the
// hydrostatic and wall-acceleration part (their Eq. 27):
//   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf ] / sum_f W_wf
// and, for no-slip walls, a ghost velocity that mirrors the smoothed fluid velocity about the
// prescribed wall velocity (their Eqs. 22-23):  u~_w = 2 u_w - sum_f u_f W_wf / sum_f W_wf.
// Free-slip walls take part in the pressure force but not in the viscous force (their
// Section 2.3), so they exert no shear. A wall particle with no fluid neighbour keeps p_back.
// Buffer particles of open boundaries take part too: an inflow particle gets the same
// extrapolated pressure (a zero-gradient pressure at a velocity inlet) and its own prescribed
// velocity as ghost velocity; an outflow particle keeps the pressure it was given (p_back, a
// constant-pressure outlet) and its frozen velocity, or, at a characteristic outlet (`outlet`
// given), the pressure and velocity of the outgoing characteristic (open_boundaries.hpp).
#pragma once
#include <limits>
#include <vector>
#include "../domain.hpp"
#include "../neighbor_search.hpp"
#include "../particles.hpp"
#include "open_boundaries.hpp"

namespace sphcore::boundary {

template <class Kernel>
void update_walls_adami2012(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                            const Vec2& g, Real p_back, std::vector<Real>& ghost_vel,
                            OutletUpdate* outlet = nullptr) {
  const Index n = ps.size();
  ghost_vel.resize(2 * static_cast<std::size_t>(n));
  if (outlet) outlet->fluid_speed.assign(n, std::numeric_limits<Real>::quiet_NaN());
#pragma omp parallel for schedule(static)
  for (Index w = 0; w < n; ++w) {
    const std::int32_t kw = ps.kind[w];
    if (kw == static_cast<std::int32_t>(Kind::Fluid)) continue;
    const bool buffer = kw >= static_cast<std::int32_t>(Kind::Inflow);
    if (buffer) {
      ghost_vel[2 * w] = ps.wall_vel[2 * w];
      ghost_vel[2 * w + 1] = ps.wall_vel[2 * w + 1];
      if (kw == static_cast<std::int32_t>(Kind::Outflow) && !outlet) continue;
    }
    const Real xw = ps.pos[2 * w], yw = ps.pos[2 * w + 1];
    const PeriodicWrap wrap(dom);
    Real sW = 0, sp = 0, srx = 0, sry = 0, sux = 0, suy = 0;
    const Index* nb = nl.begin(w);
    for (Index k = 0, c = nl.count(w); k < c; ++k) {
      const Index f = nb[k];
      if (ps.kind[f] != static_cast<std::int32_t>(Kind::Fluid)) continue;
      Real dx = xw - ps.pos[2 * f], dy = yw - ps.pos[2 * f + 1];
      wrap(dx, dy);
      const Real r2 = dx * dx + dy * dy;
      if (r2 >= kernel.support2) continue;  // in the list's skin only
      const Real W = kernel.W(std::sqrt(r2));
      sW += W;
      sp += ps.p[f] * W;
      srx += ps.rho[f] * dx * W;
      sry += ps.rho[f] * dy * W;
      sux += ps.vel[2 * f] * W;
      suy += ps.vel[2 * f + 1] * W;
    }
    const Real uwx = ps.wall_vel[2 * w], uwy = ps.wall_vel[2 * w + 1];
    if (kw == static_cast<std::int32_t>(Kind::Outflow)) {
      // Characteristic outlet; with no fluid neighbour (deep in the buffer) the particle keeps
      // its last pressure and velocity.
      if (!(sW > 0)) continue;
      const Vec2& nrm = outlet->normal;
      const Real un = (sux * nrm.x() + suy * nrm.y()) / sW;
      const Real Z = outlet->impedance[ps.phase[w]];
      const Real J = Z * (un - outlet->u_mean) + (sp / sW - outlet->p_mean);
      const Real ub = outlet->u_mean + 0.5 * J / Z;
      ps.p[w] = outlet->p_mean + 0.5 * J;
      ps.vel[2 * w] = ps.wall_vel[2 * w] = ghost_vel[2 * w] = ub * nrm.x();
      ps.vel[2 * w + 1] = ps.wall_vel[2 * w + 1] = ghost_vel[2 * w + 1] = ub * nrm.y();
      outlet->fluid_speed[w] = un;
    } else if (buffer) {
      ps.p[w] = sW > 0 ? (sp + g.x() * srx + g.y() * sry) / sW : p_back;
    } else if (sW > 0) {
      // Walls move at a prescribed constant velocity here, so a_w = 0.
      ps.p[w] = (sp + g.x() * srx + g.y() * sry) / sW;  // Adami 2012 Eq. 27
      ghost_vel[2 * w] = 2.0 * uwx - sux / sW;           // Eq. 22-23
      ghost_vel[2 * w + 1] = 2.0 * uwy - suy / sW;
    } else {
      ps.p[w] = p_back;
      ghost_vel[2 * w] = uwx;
      ghost_vel[2 * w + 1] = uwy;
    }
  }
}

}  // namespace sphcore::boundary
