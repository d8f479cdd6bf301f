// Fields at arbitrary points (probes, the LDA line, camera pixels): Shepard interpolation
// over fluid-like particles, f(x) = sum_b V_b W(x - x_b) f_b / sum_b V_b W(x - x_b).
// Walls are left out, so a point beside a wall sees the fluid only.
#pragma once
#include <cmath>
#include <vector>
#include "domain.hpp"
#include "neighbor_search.hpp"
#include "particles.hpp"

namespace sphcore {

// Columns of the result, one row per point.
enum SampleColumn { kSampleWeight = 0, kSampleLiquid = 1, kSampleU = 2, kSampleV = 3, kSampleColumns = 4 };

// `grid` must have been built from the current particle order with cells at least one support
// plus twice the largest displacement since the build wide (the solver's list grid is).
// Weight is sum_b V_b W (1 inside the fluid, 0 far from it); liquid is the volume fraction of
// `liquid_phase`; a point with weight below `min_weight` gets zeros.
template <class Kernel>
void sample_points(const Particles& ps, const CellGrid& grid, const Domain& dom, const Kernel& kernel,
                   const std::vector<Real>& points, int liquid_phase, Real min_weight, std::vector<Real>& out) {
  const Index m = static_cast<Index>(points.size() / 2);
  out.assign(static_cast<std::size_t>(m) * kSampleColumns, 0.0);
  const auto& start = grid.cell_start();
  const auto& sorted = grid.sorted();
#pragma omp parallel for schedule(static)
  for (Index q = 0; q < m; ++q) {
    const Real xq = points[2 * q], yq = points[2 * q + 1];
    const int cx = grid.cell_x(xq), cy = grid.cell_y(yq);
    Real sw = 0, sl = 0, su = 0, sv = 0;
    grid.for_each_stencil_cell(cx, cy, [&](int cell) {
      for (Index s = start[cell]; s < start[cell + 1]; ++s) {
        const Index b = sorted[s];
        if (!is_fluid_like(ps.kind[b])) continue;
        Real dx = xq - ps.pos[2 * b], dy = yq - ps.pos[2 * b + 1];
        dom.wrap_displacement(dx, dy);
        const Real r2 = dx * dx + dy * dy;
        if (r2 >= kernel.support2) continue;
        const Real w = ps.vol[b] * kernel.W(std::sqrt(r2));
        sw += w;
        if (ps.phase[b] == liquid_phase) sl += w;
        su += w * ps.vel[2 * b];
        sv += w * ps.vel[2 * b + 1];
      }
    });
    Real* o = &out[static_cast<std::size_t>(q) * kSampleColumns];
    o[kSampleWeight] = sw;
    if (sw > min_weight) {
      o[kSampleLiquid] = sl / sw;
      o[kSampleU] = su / sw;
      o[kSampleV] = sv / sw;
    }
  }
}

}  // namespace sphcore
