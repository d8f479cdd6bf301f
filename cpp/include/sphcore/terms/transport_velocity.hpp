// The transport-velocity formulation of Adami, Hu & Adams 2013 (J. Comput. Phys. 241:292):
// particles are advected with u~ = u + (dt/2) a_b instead of u, where
//   a_b,a = -(p_b / m_a) sum_b (V_a^2 + V_b^2) grad W_ab                       (their Eq. 13)
// is the push of a uniform background pressure p_b, so that a particle moves away from
// where its neighbours crowd and the distribution stays regular however the flow strains it.
// The momentum equation gains the divergence of the stress A = rho u (x) (u~ - u) that this
// relative motion carries:
//   du_a/dt += (1 / m_a) sum_b (V_a^2 + V_b^2) (A_a + A_b) / 2 . grad W_ab     (their Eq. 8)
// Unlike the background pressure of the paper's Eq. 9, p_b never enters the momentum: the
// lattice is held without a force on the flow.
//
// Here p_b = F rho0 c^2 of the particle's phase (F the scene's factor; Adami et al. take the
// reference pressure rho0 c0^2 for the Taylor-Green vortex, F = 1). Walls and buffers enter
// the background sum with their volumes (a fluid particle is kept off a wall's lattice as off
// another particle) and carry no stress (A_b = 0: they do not move relative to the flow).
#pragma once
#include <cmath>
#include <vector>
#include "../domain.hpp"
#include "../eos.hpp"
#include "../neighbor_search.hpp"
#include "../particles.hpp"

namespace sphcore::terms {

// Adds the stress term to ps.acc of every fluid particle and writes the new background
// acceleration a_b to accel_out (interleaved x, y; zero for walls). `dt_drift` is the step
// whose drift used ps.transport_acc, so that u~ - u = (dt_drift / 2) ps.transport_acc.
template <class Kernel>
void transport_velocity_terms(Particles& ps, const NeighborList& nl, const ActivePairs& active, const Domain& dom,
                              const Kernel& kernel, const std::vector<Phase>& phases, Real factor, Real dt_drift,
                              std::vector<Real>& accel_out) {
  const Index n = ps.size();
  accel_out.assign(2 * static_cast<std::size_t>(n), 0.0);
  const Real *pos = ps.pos.data(), *vel = ps.vel.data(), *vol = ps.vol.data(), *rho = ps.rho.data(),
             *mass = ps.mass.data(), *tacc = ps.transport_acc.data();
  const Real half_dt = 0.5 * dt_drift;
  // A = rho u (x) (u~ - u) of particle i, row-major.
  const auto stress = [&](Index i, Real* A) {
    const Real rx = rho[i] * vel[2 * i], ry = rho[i] * vel[2 * i + 1];
    const Real dx = half_dt * tacc[2 * i], dy = half_dt * tacc[2 * i + 1];
    A[0] = rx * dx; A[1] = rx * dy; A[2] = ry * dx; A[3] = ry * dy;
  };
#pragma omp parallel
  {
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
#pragma omp for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (!ps.is_fluid(a)) continue;
      const Real xa = pos[2 * a], ya = pos[2 * a + 1];
      const Real Va2 = vol[a] * vol[a];
      Real Aa[4];
      stress(a, Aa);
      Real bx = 0, by = 0, sx = 0, sy = 0;
      for_each_active(nl, active, a, [&](const Index b) {
        Real dx = xa - pos[2 * b], dy = ya - pos[2 * b + 1];
        wrap(dx, dy);
        const Real dW_r = ker.dW_over_r(std::sqrt(dx * dx + dy * dy));
        const Real w = (Va2 + vol[b] * vol[b]) * dW_r;  // (V_a^2 + V_b^2) |grad W| / r
        const Real gx = w * dx, gy = w * dy;
        bx += gx;
        by += gy;
        Real A[4] = {Aa[0], Aa[1], Aa[2], Aa[3]};
        if (ps.is_fluid(b)) {
          Real Ab[4];
          stress(b, Ab);
          for (int k = 0; k < 4; ++k) A[k] += Ab[k];
        }
        sx += 0.5 * (A[0] * gx + A[1] * gy);
        sy += 0.5 * (A[2] * gx + A[3] * gy);
      });
      const Phase& ph = phases[ps.phase[a]];
      const Real inv_m = 1.0 / mass[a];
      const Real p_b = factor * ph.rho0 * ph.c * ph.c;
      ps.acc[2 * a] += sx * inv_m;
      ps.acc[2 * a + 1] += sy * inv_m;
      accel_out[2 * a] = -p_b * inv_m * bx;
      accel_out[2 * a + 1] = -p_b * inv_m * by;
    }
  }
}

}  // namespace sphcore::terms
