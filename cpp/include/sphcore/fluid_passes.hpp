// The neighbour passes over fluid particles, as templates on the kernel so that the kernel
// is inlined into the pair loop. One pass per data dependency: density (Eq. 5) and the
// equation of state (Eq. 8) need only positions; the fused force pass (Eqs. 6-7) needs the
// pressures of every neighbour, walls included, so it comes after the wall update.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>
#include "domain.hpp"
#include "eos.hpp"
#include "neighbor_search.hpp"
#include "particles.hpp"
#include "simd.hpp"
#include "terms/cylindrical_viscosity.hpp"
#include "terms/riemann_dissipation.hpp"
#include "terms/pressure_gradient.hpp"
#include "terms/viscosity_macia2011.hpp"
#include "terms/viscosity_morris1997.hpp"

namespace sphcore {

#if SPHCORE_SIMD
// The vector pair loops (simd.hpp): lane j of block k is the k W + j-th fluid particle, and
// walks that particle's neighbour list in list order, so it adds the same terms in the same
// order as the scalar loop below; the block's lanes advance together to the longest list, the
// lanes that have run out masked. Compiled where the target has AVX2 or AVX-512.
namespace lanes {

// The fluid particles in index order (the particles whose lanes the passes fill).
inline std::vector<Index> fluid_particles(const Particles& ps) {
  std::vector<Index> f;
  f.reserve(ps.size());
  for (Index i = 0; i < ps.size(); ++i)
    if (ps.is_fluid(i)) f.push_back(i);
  return f;
}

// The particles of block `blk` into a[0..W), the last block padded with copies of its last
// particle (their lanes compute that particle again; nothing of theirs is stored). Returns the
// number of lanes whose results are kept.
inline int block_particles(const std::vector<Index>& f, Index blk, std::int32_t* a) {
  const Index j0 = blk * simd::W;
  const int live = static_cast<int>(std::min<Index>(simd::W, static_cast<Index>(f.size()) - j0));
  for (int j = 0; j < simd::W; ++j) a[j] = f[j0 + std::min(j, live - 1)];
  return live;
}

inline int max_lane(const std::int32_t* c) {
  int m = 0;
  for (int j = 0; j < simd::W; ++j) m = std::max(m, c[j]);
  return m;
}

// density_and_pressure below, for the fluid particles, W at a time.
template <class Kernel, bool DetectInterface>
void density_and_pressure(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                          const std::vector<Phase>& phases, Real p_back, std::vector<std::uint8_t>* near_interface,
                          ActivePairs* active) {
  using namespace simd;
  const std::vector<Index> fl = fluid_particles(ps);
  const Index nblocks = (static_cast<Index>(fl.size()) + W - 1) / W;
  const Real W0 = kernel.W(0.0);
  const Real* pos = ps.pos.data();
  [[maybe_unused]] const std::int32_t *kind = ps.kind.data(), *phase = ps.phase.data();
  const Index *index = nl.index_data(), *count = nl.count_data();
  const std::int32_t stride = nl.stride();
  std::uint64_t* bits = active ? active->data() : nullptr;
  const int words = active ? active->words() : 0;
  [[maybe_unused]] constexpr auto fluid = static_cast<std::int32_t>(Kind::Fluid);
#pragma omp parallel
  {
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
    alignas(64) std::int32_t a_[W], c_[W];
    alignas(64) Real s_[W];
    alignas(64) std::uint64_t m_[W];
#pragma omp for schedule(static)
    for (Index blk = 0; blk < nblocks; ++blk) {
      const int live = block_particles(fl, blk, a_);
      const I a = iload(a_), a2 = a + a;
      const D xa = gather(pos, a2), ya = gather(pos + 1, a2);
      const I c = gather(count, a);
      istore(c_, c);
      const int cmax = max_lane(c_);
      const I row = a * iset1(stride);
      [[maybe_unused]] I pha{};
      if constexpr (DetectInterface) pha = gather(phase, a);
      [[maybe_unused]] M other = none();
      D s(W0);
      int w = 0;
      // Blocks of 64 entries, one word of the active mask each; each lane sums in list order.
      for (int k0 = 0; k0 < cmax; k0 += 64, ++w) {
        const int k1 = std::min(cmax, k0 + 64);
        Bits mask = Bits::zero();
        for (int k = k0; k < k1; ++k) {
          const M valid = iset1(k) < c;
          const I b = gather_if(valid, a, index, row + iset1(k)), b2 = b + b;
          D dx = xa - gather(pos, b2), dy = ya - gather(pos + 1, b2);
          wrap(dx, dy);
          const D r2 = dx * dx + dy * dy;
          const D r = sqrt(r2);
          s = add_if(valid, s, ker.W(r));  // skin pairs add W = 0, as in the scalar loop
          mask.set_bit_if(valid & ker.inside(r), k - k0);
          if constexpr (DetectInterface)
            other = other | (valid & (gather(phase, b) != pha) & (gather(kind, b) == iset1(fluid)) &
                             (r2 < D(ker.support2)));
        }
        if (bits) {
          mask.store(m_);
          for (int j = 0; j < live; ++j) bits[static_cast<std::size_t>(a_[j]) * words + w] = m_[j];
        }
      }
      if (bits)
        for (int j = 0; j < live; ++j)
          for (int ww = w; ww < words; ++ww) bits[static_cast<std::size_t>(a_[j]) * words + ww] = 0;
      store(s_, s);
      for (int j = 0; j < live; ++j) {
        const Index i = a_[j];
        if constexpr (DetectInterface) (*near_interface)[i] = lane(other, j);
        ps.vol[i] = 1.0 / s_[j];          // Eq. 5
        ps.rho[i] = ps.mass[i] * s_[j];   // Eq. 5
        ps.p[i] = tait_pressure(phases[ps.phase[i]], ps.rho[i], p_back);  // Eq. 8
      }
    }
  }
}

}  // namespace lanes
#endif

// Volume by summation, V_a = 1 / sum_b W_ab over every neighbour (walls included, which is
// what completes the kernel support at a wall), rho_a = m_a / V_a (Eq. 5), then p_a (Eq. 8).
// With `all_kinds` the volumes of wall particles are summed too (used to set initial masses).
// With `near_interface`, also flags each fluid particle that has a fluid neighbour of another
// phase within the support (the particles surface tension visits).
// With `active`, records for each fluid particle which list entries lie inside the support
// (ActivePairs), for the passes that follow in the same step.
template <class Kernel, bool DetectInterface = false>
void density_and_pressure(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                          const std::vector<Phase>& phases, Real p_back, bool all_kinds = false,
                          std::vector<std::uint8_t>* near_interface = nullptr, ActivePairs* active = nullptr) {
#if SPHCORE_SIMD
  if (!all_kinds) {
    lanes::density_and_pressure<Kernel, DetectInterface>(ps, nl, dom, kernel, phases, p_back, near_interface, active);
    return;
  }
#endif
  const Index n = ps.size();
  const Real W0 = kernel.W(0.0);
  const Real* pos = ps.pos.data();
#pragma omp parallel
  {
    // Per-thread copies: the compiler then keeps them in registers instead of reloading them
    // through the shared frame after every store.
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
#pragma omp for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (!all_kinds && !ps.is_fluid(a)) continue;
      const Real xa = pos[2 * a], ya = pos[2 * a + 1];
      Real s = W0;
      [[maybe_unused]] bool other = false;
      [[maybe_unused]] const std::int32_t pha = ps.phase[a];
      const Index* nb = nl.begin(a);
      std::uint64_t* act = active ? active->row(a) : nullptr;
      const Index c = nl.count(a);
      int w = 0;
      // Blocks of 64 entries, one word of the active mask each; the sum runs in list order.
      for (Index k0 = 0; k0 < c; k0 += 64, ++w) {
        const Index k1 = std::min<Index>(c, k0 + 64);
        std::uint64_t mask = 0;
        for (Index k = k0; k < k1; ++k) {
          const Index b = nb[k];
          Real dx = xa - pos[2 * b], dy = ya - pos[2 * b + 1];
          wrap(dx, dy);
          const Real r2 = dx * dx + dy * dy;
          const Real r = std::sqrt(r2);
          // Pairs in the list's skin (r >= support) add W = 0: no branch.
          s += ker.W(r);
          mask |= static_cast<std::uint64_t>(ker.inside(r)) << (k - k0);
          if constexpr (DetectInterface)
            other |= (ps.phase[b] != pha) & ps.is_fluid(b) & (r2 < ker.support2);
        }
        if (act) act[w] = mask;
      }
      if (act)
        for (const int nw = active->words(); w < nw; ++w) act[w] = 0;
      if constexpr (DetectInterface) (*near_interface)[a] = other && ps.is_fluid(a);
      ps.vol[a] = 1.0 / s;                  // Eq. 5
      if (!ps.is_fluid(a)) continue;
      ps.rho[a] = ps.mass[a] * s;           // Eq. 5
      ps.p[a] = tait_pressure(phases[ps.phase[a]], ps.rho[a], p_back);  // Eq. 8
    }
  }
}

// The viscous operator, chosen once per scene and compiled into the force pass.
// T: Real, or a vector of lanes (simd.hpp).
struct MaciaViscosity {  // paper Eq. 7, K = 8
  Real K;
  template <class T>
  void operator()(T Vb, T mu_bar, Real eta2, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) const {
    terms::viscosity_macia2011(K, Vb, mu_bar, eta2, dW_r, dx, dy, dux, duy, fx, fy);
  }
  template <class T>  // with 1 / (r^2 + eta^2) given
  void with_inverse(T Vb, T mu_bar, T inv_den, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) const {
    terms::viscosity_macia2011_inv(K, Vb, mu_bar, inv_den, dW_r, dx, dy, dux, duy, fx, fy);
  }
};
struct MorrisViscosity {  // Morris et al. 1997
  template <class T>
  void operator()(T Vb, T mu_bar, Real eta2, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) const {
    terms::viscosity_morris1997(Vb, mu_bar, eta2, dW_r, dx, dy, dux, duy, fx, fy);
  }
  template <class T>  // with 1 / (r^2 + eta^2) given
  void with_inverse(T Vb, T mu_bar, T inv_den, T dW_r, T dx, T dy, T dux, T duy, T& fx, T& fy) const {
    terms::viscosity_morris1997_inv(Vb, mu_bar, inv_den, dW_r, dx, dy, dux, duy, fx, fy);
  }
};

struct ForceParams {
  bool weighted_interface_pressure = true;  // Hu & Adams 2006 pressure across interfaces
  bool harmonic_viscosity = false;          // inter-particle viscosity: harmonic or the paper's
  Real eta2 = 0.0;   // eta^2 of the viscous term
  Vec2 g{0.0, 0.0};  // body force per unit mass
  // Slope eta of the Riemann dissipation's limiter (terms/riemann_dissipation.hpp), applied to
  // pairs of fluid particles of one phase; read only by the passes built with Dissipative.
  Real riemann_eta = 0.0;
  // Balsara's switch (1995, J. Comput. Phys. 121:357) for that dissipation, per particle:
  // f = |div u| / (|div u| + |curl u| + floor c), near 1 where the flow is compressed, near 0 in
  // a shear layer, about 1/2 in particle noise; the pair takes the mean of its two. Read from
  // riemann_switch (the last evaluation's, a particle field: null means 1) and written to
  // switch_out from this pass's velocity-gradient sums (Gradients), so that it costs no pass of
  // its own; floor = 1e-4 / h_s, Balsara's guard against 0 / 0 in a flow at rest.
  const Real* riemann_switch = nullptr;
  Real* switch_out = nullptr;
  Real switch_floor = 0.0;
  // The cylindrical viscosity of a 2D slice (Eqs. 11-12), fused into this pass; null: off.
  const terms::CylindricalViscosity* cylindrical = nullptr;
  // +1: the pair pressure p_a + p_b of Eq. 7 (momentum conserved pair by pair; a uniform
  // pressure acts through the lattice's residue sum_b V_b grad W_ab). -1: p_b - p_a, the
  // gradient that a uniform pressure does not enter (zeroth-order consistent, momentum not
  // conserved exactly). Scales p_a once per particle, so it costs no work per pair.
  Real own_pressure_sign = 1.0;
};

// With `Gradients`, the force pass also accumulates the zeroth-order residue
// grad C_a = sum_b V_b grad W_ab (zero on a uniform distribution) and the velocity gradient
// sum_b V_b (u_b - u_a) (x) grad W_ab: for particle shifting (stored in grad_c when given) and
// for the cylindrical viscosity (fp.cylindrical), which takes the d/dy column of the gradient
// and one sum more, so that it needs no neighbour pass of its own.
// The residue stored for shifting is zeroed for a particle with a wall or open-boundary buffer
// particle in its support: walls and buffers keep their own lattice (buffers move at a
// prescribed speed, slanted walls are stair cases), so the residue beside them measures the
// seam, not the fluid's disorder. Shifting on it flung a gas particle at the entrainment inlet
// to 3,500 m/s in 248 steps (atomizer PG6, smoke) and one beside the cavity's slanted slip wall
// in PL6 at 0.87 ms.

#if SPHCORE_SIMD
namespace lanes {

// pressure_viscous_forces below, for the fluid particles, W at a time. Each lane visits its
// particle's active entries (ActivePairs) in list order: the lowest bit left in its mask word.
template <class Kernel, class Viscosity, bool MultiPhase, bool Gradients, bool Dissipative>
void pressure_viscous_forces(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                             const Viscosity& viscosity, const std::vector<Phase>& phases, const ForceParams& fp,
                             const std::vector<Real>& ghost_vel, std::vector<Real>* grad_c,
                             const ActivePairs& active) {
  using namespace simd;
  const std::vector<Index> fl = fluid_particles(ps);
  const Index nblocks = (static_cast<Index>(fl.size()) + W - 1) / W;
  const Real *pos = ps.pos.data(), *vel = ps.vel.data(), *vol = ps.vol.data(), *prs = ps.p.data(),
             *rho = ps.rho.data(), *ghost = ghost_vel.data();
  const std::int32_t *kind = ps.kind.data(), *phase = ps.phase.data();
  const Index* index = nl.index_data();
  const std::int32_t stride = nl.stride();
  const std::uint64_t* bits = active.data();
  const int words = active.words();
  std::vector<Real> mu_of_phase(phases.size()), c_of_phase(phases.size());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    mu_of_phase[i] = phases[i].mu;
    c_of_phase[i] = phases[i].c;
  }
  const Real *mu = mu_of_phase.data(), *sound = c_of_phase.data();
  constexpr auto wall = static_cast<std::int32_t>(Kind::Wall);
  constexpr auto slip_wall = static_cast<std::int32_t>(Kind::SlipWall);
  constexpr auto fluid = static_cast<std::int32_t>(Kind::Fluid);
  [[maybe_unused]] const bool weighted = fp.weighted_interface_pressure, harmonic = fp.harmonic_viscosity;
#pragma omp parallel
  {
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
    const Viscosity visc = viscosity;
    const Real eta2 = fp.eta2;
    alignas(64) std::int32_t a_[W];
    alignas(64) Real out[9][W];
#pragma omp for schedule(static)
    for (Index blk = 0; blk < nblocks; ++blk) {
      const int live = block_particles(fl, blk, a_);
      const I a = iload(a_), a2 = a + a;
      const D xa = gather(pos, a2), ya = gather(pos + 1, a2);
      const D uxa = gather(vel, a2), uya = gather(vel + 1, a2);
      const D pa = gather(prs, a), rhoa = gather(rho, a);
      const D pa_pair = pa * D(fp.own_pressure_sign);  // p_a + p_b, or p_b - p_a (ForceParams)
      const I pha = gather(phase, a);
      const D mua = gather(mu, pha);
      [[maybe_unused]] D ca(0.0), eta_r(0.0), sw_a(1.0);
      if constexpr (Dissipative) {
        ca = gather(sound, pha);
        eta_r = D(fp.riemann_eta);
        if (fp.riemann_switch) sw_a = gather(fp.riemann_switch, a);
      }
      D fx(0.0), fy(0.0), gcx(0.0), gcy(0.0), gxx(0.0), gxy(0.0), gyx(0.0), gyy(0.0), norm_y(0.0);
      [[maybe_unused]] M beside_boundary = none();
      const I row = a * iset1(stride), bit_row = a * iset1(words);
      for (int w = 0; w < words; ++w) {
        Bits m = Bits::gather(bits, bit_row + iset1(w));
        const I row_w = row + iset1(64 * w);
        for (;;) {
          I k;
          const M valid = m.pop_lowest(k);
          if (!any(valid)) break;
          const I b = gather_if(valid, a, index, row_w + k), b2 = b + b;  // lanes run out: b = a
          D dx = xa - gather(pos, b2), dy = ya - gather(pos + 1, b2);
          wrap(dx, dy);
#if SPHCORE_MERGED_DIVIDES
          // One divide for the kernel gradient's 1/r and the viscous 1/(r^2 + eta^2):
          // 1/(r (r^2 + eta^2)) times the other factor. Where r = 0 (a lane run out, or two
          // particles at one point) the kernel masks the gradient to 0; r is taken as 1 there so
          // that no 0 * inf appears.
          const D r2 = dx * dx + dy * dy, r = sqrt(r2), den = r2 + D(eta2);
          const D rs = select(r > D(0.0), r, D(1.0));
          const D inv = D(1.0) / (rs * den);
          const D inv_den = inv * rs;
          const D dW_r = zero_unless(valid, ker.dW_over_r(r, inv * den));
#else
          const D dW_r = zero_unless(valid, ker.dW_over_r(sqrt(dx * dx + dy * dy)));
#endif
          const D Vb = gather(vol, b);
          D pb = gather(prs, b);
          const I kb = gather(kind, b);
          [[maybe_unused]] I phb{};
          [[maybe_unused]] D rhob(0.0);
          if constexpr (MultiPhase) {
            phb = gather(phase, b);
            rhob = gather(rho, b);
            if (weighted) {
              // Hu & Adams 2006 across an interface (see the scalar loop).
              const M cross = andnot((kb == iset1(wall)) | (kb == iset1(slip_wall)), phb != pha);
              if (any(cross)) pb = select(cross, D(2.0) * (rhob * pa + rhoa * pb) / (rhoa + rhob) - pa, pb);
            }
          }
          // A fluid neighbour brings its velocity, a wall or buffer particle its ghost velocity.
          const M boundary = andnot(kb == iset1(fluid), valid);
          D ubx = gather(vel, b2), uby = gather(vel + 1, b2);
          if constexpr (Dissipative) {
            // Before the ghost velocities replace the buffers' and walls': only fluid pairs of
            // one phase take part (see the scalar loop).
            M pair = andnot(boundary, valid);
            if constexpr (MultiPhase) pair = andnot(phb != pha, pair);
            else rhob = gather(rho, b);
#if SPHCORE_MERGED_DIVIDES
            const D inv_r = inv * den;  // 1 / r from the divide already made (1 where r = 0)
#else
            const D r2 = dx * dx + dy * dy;
            const D inv_r = D(1.0) / sqrt(select(r2 > D(0.0), r2, D(1.0)));
#endif
            const D closing = zero_unless(pair, -((uxa - ubx) * dx + (uya - uby) * dy) * inv_r);
            const D slope = eta_r * max(closing, D(0.0));
            D beta = select(slope < ca, slope, ca);
            if (fp.riemann_switch) beta = beta * D(0.5) * (sw_a + gather(fp.riemann_switch, b));
            pb = pb + D(2.0) * rhoa * rhob / (rhoa + rhob) * beta * closing;
          }
          terms::pressure_gradient(Vb, pa_pair, pb, dW_r, dx, dy, fx, fy);
          if (any(boundary)) {
            ubx = gather_if(boundary, ubx, ghost, b2);
            uby = gather_if(boundary, uby, ghost + 1, b2);
          }
          if constexpr (Gradients) {
            const D wx = Vb * dW_r * dx, wy = Vb * dW_r * dy;  // V_b grad_a W_ab
            gcx = gcx + wx;
            gcy = gcy + wy;
            gxx = gxx + (ubx - uxa) * wx;
            gxy = gxy + (ubx - uxa) * wy;
            gyx = gyx + (uby - uya) * wx;
            gyy = gyy + (uby - uya) * wy;
            norm_y = norm_y - dy * wy;
            beside_boundary = beside_boundary | boundary;
          }
          D mu_bar = mua;
          if constexpr (MultiPhase) {
            const D mub = gather(mu, phb);
            D pair;
            if (harmonic) {
              const D sum = mua + mub;
              pair = select(sum > D(0.0), D(2.0) * mua * mub / sum, D(0.0));
            } else {
              pair = (rhoa * mub + rhob * mua) / (rhoa + rhob);
            }
            mu_bar = select(kb != iset1(wall), pair, mua);
          }
          const D Vb_visc = select(kb == iset1(slip_wall), D(0.0), Vb);
#if SPHCORE_MERGED_DIVIDES
          visc.with_inverse(Vb_visc, mu_bar, inv_den, dW_r, dx, dy, uxa - ubx, uya - uby, fx, fy);
#else
          visc(Vb_visc, mu_bar, eta2, dW_r, dx, dy, uxa - ubx, uya - uby, fx, fy);
#endif
        }
      }
      store(out[0], fx);
      store(out[1], fy);
      if constexpr (Gradients) {
        store(out[2], gcx);
        store(out[3], gcy);
        store(out[4], gxx);
        store(out[5], gxy);
        store(out[6], gyx);
        store(out[7], gyy);
        store(out[8], norm_y);
      }
      for (int j = 0; j < live; ++j) {
        const Index i = a_[j];
        const Real rhoi = rho[i];
        ps.acc[2 * i] = out[0][j] / rhoi + fp.g.x();  // Eq. 6
        ps.acc[2 * i + 1] = out[1][j] / rhoi + fp.g.y();
        if constexpr (Gradients) {
          if (grad_c) {
            Real* g = &(*grad_c)[6 * static_cast<std::size_t>(i)];
            const bool beside = lane(beside_boundary, j);
            g[0] = beside ? 0.0 : out[2][j];
            g[1] = beside ? 0.0 : out[3][j];
            g[2] = out[4][j]; g[3] = out[5][j]; g[4] = out[6][j]; g[5] = out[7][j];
          }
          if constexpr (Dissipative) {
            if (fp.switch_out) {
              const Real div = std::abs(out[4][j] + out[7][j]), curl = std::abs(out[6][j] - out[5][j]);
              fp.switch_out[i] = div / (div + curl + fp.switch_floor * phases[phase[i]].c);
            }
          }
          if (const terms::CylindricalViscosity* cyl = fp.cylindrical) {
            Real dax, day;
            const Real yi = pos[2 * i + 1];
            terms::cylindrical_viscosity_increment(cyl->geo, yi - cyl->geo.axis_y, vel[2 * i + 1],
                                                   phases[phase[i]].mu / rhoi, out[5][j], out[7][j], out[8][j], dax,
                                                   day);
            cyl->apply(static_cast<std::size_t>(i), dax, day, ps.acc.data());
          }
        }
      }
    }
  }
}

}  // namespace lanes
#endif

// Fused pressure + viscous force (Eqs. 6-7) and body force: acc_a = (f_p + f_v) / rho_a + g.
// MultiPhase = false: every fluid particle has the same viscosity, so mu_bar = mu and the
// density-weighted mean (a division per pair) is compiled out.
template <class Kernel, class Viscosity, bool MultiPhase, bool Gradients, bool Dissipative>
void pressure_viscous_forces(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                             const Viscosity& viscosity, const std::vector<Phase>& phases, const ForceParams& fp,
                             const std::vector<Real>& ghost_vel, std::vector<Real>* grad_c,
                             const ActivePairs& active) {
#if SPHCORE_SIMD
  lanes::pressure_viscous_forces<Kernel, Viscosity, MultiPhase, Gradients, Dissipative>(ps, nl, dom, kernel, viscosity, phases, fp,
                                                                            ghost_vel, grad_c, active);
  return;
#endif
  const Index n = ps.size();
  // Raw pointers: the compiler then knows that no store in the pair loop changes them.
  const Real *pos = ps.pos.data(), *vel = ps.vel.data(), *vol = ps.vol.data(), *prs = ps.p.data(),
             *rho = ps.rho.data(), *ghost = ghost_vel.data();
  const std::int32_t *kind = ps.kind.data(), *phase = ps.phase.data();
  constexpr auto wall = static_cast<std::int32_t>(Kind::Wall);
  constexpr auto slip_wall = static_cast<std::int32_t>(Kind::SlipWall);
  constexpr auto fluid = static_cast<std::int32_t>(Kind::Fluid);
#pragma omp parallel
  {
    // Per-thread copies, kept in registers (see density_and_pressure).
    const Kernel ker = kernel;
    const PeriodicWrap wrap(dom);
    const Viscosity visc = viscosity;
    const Real eta2 = fp.eta2;
#pragma omp for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (!ps.is_fluid(a)) continue;
      const Real xa = pos[2 * a], ya = pos[2 * a + 1];
      const Real uxa = vel[2 * a], uya = vel[2 * a + 1];
      const Real pa = prs[a], rhoa = rho[a];
      const Real pa_pair = pa * fp.own_pressure_sign;  // p_a + p_b, or p_b - p_a (ForceParams)
      const Real mua = phases[phase[a]].mu;
      Real fx = 0, fy = 0, gcx = 0, gcy = 0, gxx = 0, gxy = 0, gyx = 0, gyy = 0, norm_y = 0;
      [[maybe_unused]] bool beside_boundary = false;
      // Only the entries inside the support (the density pass marked them): the skin's pairs
      // would add exactly zero.
      for_each_active(nl, active, a, [&](const Index b) {
        Real dx = xa - pos[2 * b], dy = ya - pos[2 * b + 1];
        wrap(dx, dy);
        const Real dW_r = ker.dW_over_r(std::sqrt(dx * dx + dy * dy));
        const Real Vb = vol[b];
        Real pb = prs[b];
        const std::int32_t kb = kind[b];
        if constexpr (MultiPhase) {
          // Across an interface, the pair sees the density-weighted pressure of Hu & Adams 2006
          // (J. Comput. Phys. 213:844), 2 (rho_b p_a + rho_a p_b) / (rho_a + rho_b), written as an
          // effective p_b so that the pair force stays antisymmetric. With the plain sum of
          // Eq. 7 a gas particle beside the liquid feels the liquid's pressure through 1 / rho_gas
          // and is flung off the interface (measured: 1000x larger spurious currents).
          if (fp.weighted_interface_pressure && phase[b] != phase[a] && is_fluid_like(kb)) {
            const Real rhob = rho[b];
            pb = 2.0 * (rhob * pa + rhoa * pb) / (rhoa + rhob) - pa;
          }
        }
        // A fluid neighbour brings its velocity; a wall or buffer particle its ghost velocity
        // (the wall's mirrored one, the buffer's prescribed one). A pointer select, not a jump.
        const Real* ub = (kb == fluid ? vel : ghost) + 2 * b;
        if constexpr (Dissipative) {
          // Fluid pairs of one phase only: a wall's ghost velocity is a mirror, not a state to
          // be solved against, a buffer's is prescribed, and across an interface the pair
          // pressure is already Hu & Adams'.
          if (kb == fluid && phase[b] == phase[a]) {
            const Real r = std::sqrt(dx * dx + dy * dy);
            if (r > 0) {
              const Real closing = -((uxa - ub[0]) * dx + (uya - ub[1]) * dy) / r;
              const Real sw = fp.riemann_switch ? 0.5 * (fp.riemann_switch[a] + fp.riemann_switch[b]) : 1.0;
              pb += sw * terms::riemann_pressure_increment(fp.riemann_eta, phases[phase[a]].c, rhoa, rho[b], closing);
            }
          }
        }
        terms::pressure_gradient(Vb, pa_pair, pb, dW_r, dx, dy, fx, fy);
        if constexpr (Gradients) {
          const Real wx = Vb * dW_r * dx, wy = Vb * dW_r * dy;  // V_b grad_a W_ab
          gcx += wx;
          gcy += wy;
          // grad u_a = sum_b V_b (u_b - u_a) (x) grad W_ab, for the shift's velocity correction
          // and the cylindrical viscosity's du/dy.
          const Real ubx = ub[0], uby = ub[1];
          gxx += (ubx - uxa) * wx;
          gxy += (ubx - uxa) * wy;
          gyx += (uby - uya) * wx;
          gyy += (uby - uya) * wy;
          norm_y -= dy * wy;  // the du/dy sum applied to the field y (cylindrical_viscosity.hpp)
          beside_boundary |= kb != fluid;  // active pairs only: inside the support
        }
        // Inter-particle viscosity of a fluid-like pair (the phase's own mu in a one-phase
        // scene); a no-slip wall takes the fluid's mu. A free-slip wall exerts no shear: its
        // volume enters the viscous term as 0, which adds exactly nothing.
        Real mu_bar = mua;
        if constexpr (MultiPhase) {
          if (kb != wall) {
            const Real mub = phases[phase[b]].mu;
            mu_bar = fp.harmonic_viscosity ? terms::harmonic_viscosity(mua, mub)
                                           : terms::mean_viscosity(rhoa, rho[b], mua, mub);
          }
        }
        const Real Vb_visc = kb == slip_wall ? 0.0 : Vb;
        visc(Vb_visc, mu_bar, eta2, dW_r, dx, dy, uxa - ub[0], uya - ub[1], fx, fy);
      });
      ps.acc[2 * a] = fx / rhoa + fp.g.x();      // Eq. 6
      ps.acc[2 * a + 1] = fy / rhoa + fp.g.y();
      if constexpr (Gradients) {
        if (grad_c) {
          Real* g = &(*grad_c)[6 * static_cast<std::size_t>(a)];
          if (beside_boundary) gcx = gcy = 0;
          g[0] = gcx; g[1] = gcy; g[2] = gxx; g[3] = gxy; g[4] = gyx; g[5] = gyy;
        }
        if constexpr (Dissipative) {
          if (fp.switch_out) {
            const Real div = std::abs(gxx + gyy), curl = std::abs(gyx - gxy);
            fp.switch_out[a] = div / (div + curl + fp.switch_floor * phases[phase[a]].c);
          }
        }
        if (const terms::CylindricalViscosity* cyl = fp.cylindrical) {
          Real dax, day;
          terms::cylindrical_viscosity_increment(cyl->geo, ya - cyl->geo.axis_y, uya, mua / rhoa, gxy, gyy, norm_y,
                                                 dax, day);
          cyl->apply(static_cast<std::size_t>(a), dax, day, ps.acc.data());
        }
      }
    }
  }
}

}  // namespace sphcore
