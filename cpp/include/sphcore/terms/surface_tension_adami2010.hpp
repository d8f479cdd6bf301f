// Surface tension as a continuum surface force, after Adami, Hu & Adams 2010 (J. Comput.
// Phys. 229:5011); paper Eq. 7, f_a,st = -sigma kappa delta n.
//
// The colour C is 1 in the surface-tension phase (the liquid) and 0 elsewhere. Its gradient
// uses the density-weighted inter-particle colour of Adami 2010 (their Eq. 24-25):
//   grad C_a = (1 / V_a) sum_b (V_a^2 + V_b^2) c~_ab grad W_ab,
//   c~_ab = (rho_b c_a + rho_a c_b) / (rho_a + rho_b),
// which at a density ratio of 1000 puts the interface (and so the force) on the liquid side:
// delta = |grad C|. The normal n comes from the same sum with the plain mean colour
// (c_a + c_b) / 2: that one-sided, density-weighted gradient is noisy in direction (9 degrees on
// average on a lattice droplet at R = 10 dx, enough to bias the curvature by 50 %), while the
// plain one is smooth and defined on both sides, so its band of normals is centred on the
// interface. n points into the liquid on both sides,
// and the curvature is the divergence of n over the neighbours that have a normal (Adami's
// phi_ab). Their reproducing divergence (Eq. 29),
//   div n_a = d sum_b (n_b - n_a) . grad W_ab V_b / sum_b r_ab |grad W_ab| V_b,
// assumes those neighbours are spread isotropically; at a density ratio of 1000 only the thin
// liquid-side band has normals, and that formula then returns 1.85 / R on a droplet (measured).
// We use its tensor form, exact for a linear field on any non-degenerate neighbour set:
//   grad n = G A^-1,  G = sum_b V_b (n_b - n_a) (x) grad W_ab,  A = sum_b V_b (r_b - r_a) (x) grad W_ab,
// which reduces to Eq. 29 when A is isotropic. For a droplet n = -r^, div n = -1/R and the
// force -sigma (div n) delta n points into the droplet, as it must.
//
// Only particles within one support of another phase are visited; walls count as the
// colour of the particle looking at them (no wetting model).
#pragma once
#include <cmath>
#include <vector>
#include "../domain.hpp"
#include "../neighbor_search.hpp"
#include "../particles.hpp"
#include "cylindrical_viscosity.hpp"

namespace sphcore::terms {

// The second principal curvature of a 2D slice of an axisymmetric interface (paper Eq. 10).
enum class HoopCurvature : std::int32_t {
  Off = 0,
  Paper = 1,       // f += eps_x eps_y (sigma / |y|) delta n   (n into the liquid), the paper's
  Consistent = 2,  // f += -eps_x eps_y sigma (n_y / y) delta n: the hoop curvature n_r / r
};

struct InterfaceField {
  std::vector<Index> particles;  // fluid particles within one support of another phase
  std::vector<Real> normal;      // (nx, ny, delta) per particle; n = 0: no normal
  // 1 where the particle's own colour gradient is above the noise threshold: only these
  // normals are smoothed and differentiated for the curvature. The others near the interface
  // (the second row of the liquid, two spacings from the gas, whose plain gradient comes from
  // the support's edge alone and is 0.037 / h on a flat lattice) keep their share of the delta,
  // 7.4 % of its integral on a flat interface, and take the smoothed normal and the curvature
  // of their valid neighbours: dropping that share made the delta integrate to 0.926.
  std::vector<std::uint8_t> valid;
};

inline Real colour(const Particles& ps, Index i, std::int32_t phase) { return ps.phase[i] == phase ? 1.0 : 0.0; }

template <class Kernel>
void interface_normals_adami2010(const Particles& ps, const NeighborList& nl, const Domain& dom,
                                 const Kernel& kernel, std::int32_t phase, InterfaceField& itf,
                                 const ActivePairs& active, Real threshold_h = 0.05) {
  const Index n = ps.size();
  itf.normal.assign(3 * static_cast<std::size_t>(n), 0.0);
  itf.valid.assign(static_cast<std::size_t>(n), 0);
  // A plain |grad C| below this is too few neighbours of the other phase for a direction.
  const Real threshold = threshold_h / kernel.h;
  const Index m = static_cast<Index>(itf.particles.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Index a = itf.particles[k];
    const Real xa = ps.pos[2 * a], ya = ps.pos[2 * a + 1];
    const PeriodicWrap wrap(dom);
    const Real Va = ps.vol[a], rhoa = ps.rho[a], ca = colour(ps, a, phase);
    Real gx = 0, gy = 0, ux = 0, uy = 0;
    // Only the entries inside the support: the skin's pairs add exactly zero.
    for_each_active(nl, active, a, [&](const Index b) {
      Real dx = xa - ps.pos[2 * b], dy = ya - ps.pos[2 * b + 1];
      wrap(dx, dy);
      const Real dW_r = kernel.dW_over_r(std::sqrt(dx * dx + dy * dy));
      const bool fluid_b = ps.is_fluid(b);
      const Real rhob = fluid_b ? ps.rho[b] : rhoa;
      const Real cb = fluid_b ? colour(ps, b, phase) : ca;
      const Real ct = (rhob * ca + rhoa * cb) / (rhoa + rhob);
      const Real vv = (Va * Va + ps.vol[b] * ps.vol[b]) * dW_r;
      gx += vv * ct * dx;
      gy += vv * ct * dy;
      const Real cm = 0.5 * (ca + cb);
      ux += vv * cm * dx;
      uy += vv * cm * dy;
    });
    const Real plain = std::hypot(ux, uy) / Va;
    Real* out = &itf.normal[3 * static_cast<std::size_t>(a)];
    out[2] = std::hypot(gx, gy) / Va;
    if (plain > threshold) {
      out[0] = ux / (plain * Va);
      out[1] = uy / (plain * Va);
      itf.valid[static_cast<std::size_t>(a)] = 1;
    }
  }
}

// One kernel-weighted average of the normals over neighbours with a valid one, renormalised;
// the solver applies it SolverParams::normal_smoothing_passes times. The colour gradient of
// particles on a lattice has a direction noise of about 8 degrees whatever the resolution (5.4
// after one pass), and the divergence of that noise grows as 1 / dx. It does not average out:
// it is correlated with the delta (a particle at a convex step of the staircase has more
// neighbours of the other phase and a normal that turns faster), so the delta-weighted
// curvature of a lattice droplet is biased, by +4.5, +7.0 and +10 % at R = 10, 20 and 40 dx
// after one pass and +0.6, +1.3, +1.4 % after four. The cost of a pass: it multiplies the
// curvature of an interface wave of wavelength 10 dx by 0.91 and of 16 dx by 0.96 (the
// kernel's transfer function on the lattice).
template <class Kernel>
void smooth_normals(const Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                    InterfaceField& itf, std::vector<Real>& scratch, const ActivePairs& active) {
  const Index m = static_cast<Index>(itf.particles.size());
  scratch = itf.normal;
  const Real* src = scratch.data();
  const Real W0 = kernel.W(0.0);
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Index a = itf.particles[k];
    const Real* na = &src[3 * static_cast<std::size_t>(a)];
    if (na[2] == 0.0) continue;  // no delta, no force: its normal is never used
    const Real xa = ps.pos[2 * a], ya = ps.pos[2 * a + 1];
    const PeriodicWrap wrap(dom);
    const Real self = itf.valid[static_cast<std::size_t>(a)] ? ps.vol[a] * W0 : 0.0;
    Real sx = self * na[0], sy = self * na[1];
    // Only the entries inside the support: the skin's pairs add exactly zero.
    for_each_active(nl, active, a, [&](const Index b) {
      if (!itf.valid[static_cast<std::size_t>(b)]) return;  // a borrowed normal is not passed on
      const Real* nbv = &src[3 * static_cast<std::size_t>(b)];
      Real dx = xa - ps.pos[2 * b], dy = ya - ps.pos[2 * b + 1];
      wrap(dx, dy);
      const Real w = ps.vol[b] * kernel.W(std::sqrt(dx * dx + dy * dy));
      sx += w * nbv[0];
      sy += w * nbv[1];
    });
    const Real len = std::hypot(sx, sy);
    if (len > 0) {
      Real* out = &itf.normal[3 * static_cast<std::size_t>(a)];
      out[0] = sx / len;
      out[1] = sy / len;
    }
  }
}

// Adds -sigma kappa delta n / rho_a to the acceleration of every interface particle, and the
// hoop term of a 2D slice when asked. The two hoop forms agree where the normal is radial
// (n_y / y = -1 / |y| on a straight jet) and differ where it is not: on a droplet centred on the
// axis n_y / y = -1 / R everywhere (the sphere's 2 sigma / R), while 1 / |y| grows towards the axis.
template <class Kernel>
void surface_tension_adami2010(Particles& ps, const NeighborList& nl, const Domain& dom, const Kernel& kernel,
                               Real sigma, const InterfaceField& itf, const ActivePairs& active,
                               HoopCurvature hoop = HoopCurvature::Off, const SliceGeometry& geo = SliceGeometry{}) {
  const Index m = static_cast<Index>(itf.particles.size());
  const Real* nrm = itf.normal.data();
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Index a = itf.particles[k];
    const Real* na = &nrm[3 * static_cast<std::size_t>(a)];
    if (na[0] == 0.0 && na[1] == 0.0) continue;
    const Real xa = ps.pos[2 * a], ya = ps.pos[2 * a + 1];
    const PeriodicWrap wrap(dom);
    Real g00 = 0, g01 = 0, g10 = 0, g11 = 0;  // G
    Real a00 = 0, a01 = 0, a11 = 0;          // A (symmetric)
    // Only the entries inside the support: the skin's pairs add exactly zero.
    for_each_active(nl, active, a, [&](const Index b) {
      if (!itf.valid[static_cast<std::size_t>(b)]) return;  // only neighbours with a valid normal (phi_ab)
      const Real* nbv = &nrm[3 * static_cast<std::size_t>(b)];
      Real dx = xa - ps.pos[2 * b], dy = ya - ps.pos[2 * b + 1];
      wrap(dx, dy);
      const Real w = kernel.dW_over_r(std::sqrt(dx * dx + dy * dy)) * ps.vol[b];
      const Real gx = w * dx, gy = w * dy;  // V_b grad_a W_ab
      const Real dnx = nbv[0] - na[0], dny = nbv[1] - na[1];
      g00 += dnx * gx; g01 += dnx * gy;
      g10 += dny * gx; g11 += dny * gy;
      a00 -= dx * gx; a01 -= dx * gy; a11 -= dy * gy;  // (r_b - r_a) = -(dx, dy)
    });
    const Real det = a00 * a11 - a01 * a01;
    if (!(det > 1e-12 * (a00 * a00 + a11 * a11))) continue;  // degenerate neighbour set
    // trace(G A^-1) with A^-1 = [a11 -a01; -a01 a00] / det.
    Real kappa = (g00 * a11 - g01 * a01 - g10 * a01 + g11 * a00) / det;  // div n
    if (hoop != HoopCurvature::Off) {
      const Real y = ya - geo.axis_y;
      const Real eps = geo.eps_x(xa) * geo.eps_y(y);
      if (eps > 0 && y != 0) {
        // Both written as a curvature added to div n, so that f = -sigma kappa delta n.
        kappa += hoop == HoopCurvature::Paper ? -eps / std::abs(y) : eps * na[1] / y;  // Eq. 10
      }
    }
    const Real s = -sigma * kappa * na[2] / ps.rho[a];  // Eq. 7 per unit mass
    ps.acc[2 * a] += s * na[0];
    ps.acc[2 * a + 1] += s * na[1];
  }
}

}  // namespace sphcore::terms
