// Entropically damped artificial compressibility (EDAC, Ramachandran & Puri 2019, Comput.
// Fluids 179:579): the pressure of a fluid particle is a state of its own, evolved by
//   dp/dt = -rho c^2 div u + nu_e lap p,      nu_e = alpha h_s c / 8
// instead of read from the summation density through the equation of state. Summation on a
// lattice the flow has stretched errs (the quintic's kernel sum is 1.25 % high on a square
// lattice stretched 1.5-fold at constant area, 11 % at 1.9-fold), and rho0 c^2 turns that into
// a pressure many times the flow's; div u and lap p do not depend on that sum's level.
//   div u_a = sum_b V_b (u_b - u_a) . grad_a W_ab
//   lap p_a = 2 sum_b V_b (p_a - p_b) (r_ab . grad_a W_ab) / (r_ab^2 + eta^2)   (Morris et al.)
// A wall or buffer neighbour brings its ghost velocity (walls_adami2012.hpp) to div u and its
// pressure to lap p. The diffusion stays within a phase, so that it does not smear the
// capillary pressure jump of an interface.
#pragma once
#include <cmath>
#include <vector>
#include "../domain.hpp"
#include "../eos.hpp"
#include "../neighbor_search.hpp"
#include "../particles.hpp"

namespace sphcore::terms {

// Writes dp/dt of every fluid particle to rate (zero for walls). alpha: the EDAC coefficient.
template <class Kernel>
void edac_pressure_rate(const Particles& ps, const NeighborList& nl, const ActivePairs& active, const Domain& dom,
                        const Kernel& kernel, const std::vector<Phase>& phases, Real alpha, Real eta2,
                        const std::vector<Real>& ghost_vel, std::vector<Real>& rate) {
  const Index n = ps.size();
  rate.assign(static_cast<std::size_t>(n), 0.0);
  const Real *pos = ps.pos.data(), *vel = ps.vel.data(), *vol = ps.vol.data(), *prs = ps.p.data(),
             *rho = ps.rho.data(), *ghost = ghost_vel.data();
  const std::int32_t* phase = ps.phase.data();
#pragma omp parallel
  {
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
#pragma omp for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (!ps.is_fluid(a)) continue;
      const Real xa = pos[2 * a], ya = pos[2 * a + 1], uxa = vel[2 * a], uya = vel[2 * a + 1], pa = prs[a];
      Real div = 0, lap = 0;
      for_each_active(nl, active, a, [&](const Index b) {
        Real dx = xa - pos[2 * b], dy = ya - pos[2 * b + 1];
        wrap(dx, dy);
        const Real r2 = dx * dx + dy * dy;
        const Real dW_r = ker.dW_over_r(std::sqrt(r2));
        const Real* ub = (ps.is_fluid(b) ? vel : ghost) + 2 * b;
        const Real Vb = vol[b];
        div += Vb * ((ub[0] - uxa) * dx + (ub[1] - uya) * dy) * dW_r;
        if (!ps.is_fluid(b) || phase[b] == phase[a]) lap += 2.0 * Vb * (pa - prs[b]) * r2 * dW_r / (r2 + eta2);
      });
      const Phase& ph = phases[phase[a]];
      const Real nu_e = alpha * ker.h * ph.c / 8.0;
      rate[a] = -rho[a] * ph.c * ph.c * div + nu_e * lap;
    }
  }
}

}  // namespace sphcore::terms
