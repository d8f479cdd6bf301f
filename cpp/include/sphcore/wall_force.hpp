// The force that the fluid exerts on a set of wall particles (a body: a cylinder, a plate),
// per unit depth [N/m], split into its pressure and viscous parts.
//
// It is the reaction of the wall pairs of the force pass (fluid_passes.hpp): fluid particle a
// feels from wall particle b the force V_a f_ab, with f_ab the pair's share of Eq. 7, the
// wall's extrapolated pressure and, on a no-slip wall, its ghost velocity (Adami et al. 2012);
// the body feels -V_a f_ab. So the force is the momentum the scheme actually exchanges with the
// body, not a surface integral reconstructed afterwards, and it uses the last evaluation's
// pressures and ghost velocities (call after a step). A diagnostic, called at sample times: a
// plain loop, no vector lanes, no cost to the step.
//
// With the transport velocity (terms/transport_velocity.hpp) the wall pairs also carry the stress
// term's share, fluid a gaining (1/2)(V_a^2 + V_b^2) A_a . grad W_ab from wall b: the third part.
// Without it the reaction misses momentum the scheme does exchange: on the confined cylinder at
// n = 15 it is -0.64 of C_D 6.16, and only with it does the wall force agree with the momentum
// balance of a surface around the body (results/open_flow/cylinder_momentum_balance).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>
#include "domain.hpp"
#include "eos.hpp"
#include "neighbor_search.hpp"
#include "particles.hpp"
#include "terms/pressure_gradient.hpp"

namespace sphcore {

// body[b] != 0 marks the wall particles of the body. `transport_used` is the background
// acceleration a_b the last stress pass read and `half_dt` half the drift step it was read with
// (nullptr: no transport velocity). Returns {F_px, F_py, F_vx, F_vy, F_tx, F_ty}.
template <class Kernel, class Viscosity>
std::array<Real, 6> force_on_walls_of(const Particles& ps, const NeighborList& nl, const Domain& dom,
                                      const Kernel& kernel, const Viscosity& viscosity,
                                      const std::vector<Phase>& phases, Real eta2, Real own_pressure_sign,
                                      const std::vector<Real>& ghost_vel, const std::vector<std::uint8_t>& body,
                                      const std::vector<Real>* transport_used = nullptr, Real half_dt = 0.0) {
  const PeriodicWrap wrap(dom);
  const Real support = kernel.support;
  Real px = 0, py = 0, vx = 0, vy = 0, tx = 0, ty = 0;
  constexpr auto slip_wall = static_cast<std::int32_t>(Kind::SlipWall);
  for (Index a = 0; a < ps.size(); ++a) {
    if (!ps.is_fluid(a)) continue;
    const Real pa_pair = ps.p[a] * own_pressure_sign;
    const Real mua = phases[ps.phase[a]].mu;
    Real fpx = 0, fpy = 0, fvx = 0, fvy = 0, ftx = 0, fty = 0;
    // A_a = rho u (x) (u~ - u), row-major, as the stress pass forms it
    Real A[4] = {0, 0, 0, 0};
    if (transport_used) {
      const Real rx = ps.rho[a] * ps.vel[2 * a], ry = ps.rho[a] * ps.vel[2 * a + 1];
      const Real sx = half_dt * (*transport_used)[2 * a], sy = half_dt * (*transport_used)[2 * a + 1];
      A[0] = rx * sx; A[1] = rx * sy; A[2] = ry * sx; A[3] = ry * sy;
    }
    const Index* nb = nl.begin(a);
    for (Index k = 0; k < nl.count(a); ++k) {
      const Index b = nb[k];
      if (!body[b]) continue;
      Real dx = ps.pos[2 * a] - ps.pos[2 * b], dy = ps.pos[2 * a + 1] - ps.pos[2 * b + 1];
      wrap(dx, dy);
      const Real r = std::sqrt(dx * dx + dy * dy);
      if (!(r < support)) continue;
      const Real dW_r = kernel.dW_over_r(r);
      terms::pressure_gradient(ps.vol[b], pa_pair, ps.p[b], dW_r, dx, dy, fpx, fpy);
      const Real Vb_visc = ps.kind[b] == slip_wall ? 0.0 : ps.vol[b];
      viscosity(Vb_visc, mua, eta2, dW_r, dx, dy, ps.vel[2 * a] - ghost_vel[2 * b],
                ps.vel[2 * a + 1] - ghost_vel[2 * b + 1], fvx, fvy);
      if (transport_used) {
        const Real w = 0.5 * (ps.vol[a] * ps.vol[a] + ps.vol[b] * ps.vol[b]) * dW_r;
        ftx += w * (A[0] * dx + A[1] * dy);
        fty += w * (A[2] * dx + A[3] * dy);
      }
    }
    px -= ps.vol[a] * fpx;
    py -= ps.vol[a] * fpy;
    vx -= ps.vol[a] * fvx;
    vy -= ps.vol[a] * fvy;
    tx -= ftx;  // the stress term is a force on a, not a force per volume
    ty -= fty;
  }
  return {px, py, vx, vy, tx, ty};
}

}  // namespace sphcore
