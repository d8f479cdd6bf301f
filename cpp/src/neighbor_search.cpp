#include "sphcore/neighbor_search.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "sphcore/simd.hpp"

namespace sphcore {

int CellGrid::cell_x(Real x) const {
  int cx = static_cast<int>(std::floor((x - domain_.lo.x()) / cell_w_));
  return std::clamp(cx, 0, nx_ - 1);
}
int CellGrid::cell_y(Real y) const {
  int cy = static_cast<int>(std::floor((y - domain_.lo.y()) / cell_h_));
  return std::clamp(cy, 0, ny_ - 1);
}
int CellGrid::cell_of(Real x, Real y) const { return cell_y(y) * nx_ + cell_x(x); }

void CellGrid::build(const Particles& ps, const Domain& domain, Real support) {
  domain_ = domain;
  // Periodic directions need a whole number of cells over the period; a cell never smaller
  // than the support keeps the 3x3 stencil complete.
  nx_ = std::max(1, static_cast<int>(std::floor(domain.length_x() / support)));
  ny_ = std::max(1, static_cast<int>(std::floor(domain.length_y() / support)));
  if ((domain.periodic_x && nx_ < 3) || (domain.periodic_y && ny_ < 3))
    throw std::invalid_argument("periodic domain must span at least 3 kernel supports");
  cell_w_ = domain.length_x() / nx_;
  cell_h_ = domain.length_y() / ny_;

  const Index n = ps.size();
  const int ncell = nx_ * ny_;
  cell_index_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) cell_index_[i] = cell_of(ps.pos[2 * i], ps.pos[2 * i + 1]);

  // Counting sort by cell: stable, so the order inside a cell is the particle order.
  cell_start_.assign(ncell + 1, 0);
  for (Index i = 0; i < n; ++i) ++cell_start_[cell_index_[i] + 1];
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  sorted_.resize(n);
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Index i = 0; i < n; ++i) sorted_[fill[cell_index_[i]]++] = i;
  sx_.resize(n);
  sy_.resize(n);
  sg_.resize(n);
  sk_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index s = 0; s < n; ++s) {
    const Index i = sorted_[s];
    sx_[s] = ps.pos[2 * i];
    sy_[s] = ps.pos[2 * i + 1];
    sg_[s] = ps.group[i];
    sk_[s] = ps.kind[i];
  }
}

namespace {

// The candidates s in [s0, s1) of one cell that particle i keeps, appended to out in cell
// order; returns how many. Branch-free: every candidate is written, and the count advances by
// the test's outcome (out has room for every candidate, plus simd::W). FluidOnly: keep only
// fluid-like candidates (the list of a wall particle).
template <bool UseGroups, bool FluidOnly>
int append_cell(const CellGrid& grid, const PeriodicWrap& wrap, Index i, Real xi, Real yi, std::int32_t gi,
                std::int32_t ki, Real r2max, Index s0, Index s1, Index* out) {
  const Real *sx = grid.sorted_x(), *sy = grid.sorted_y();
  const Index* sorted = grid.sorted().data();
  [[maybe_unused]] const std::int32_t *sg = grid.sorted_group(), *sk = grid.sorted_kind();
  int c = 0;
  Index s = s0;
#if SPHCORE_SIMD
  using namespace simd;
  const D xv(xi), yv(yi);
  const I iv = iset1(i);
  [[maybe_unused]] const I giv = iset1(gi), zero = iset1(0), wall = iset1(static_cast<std::int32_t>(Kind::Wall)),
                          slip = iset1(static_cast<std::int32_t>(Kind::SlipWall));
  for (; s < s1; s += W) {
    const int m = static_cast<int>(std::min<Index>(W, s1 - s));
    const M lanes_in = first(m);
    D dx = xv - load_first(sx + s, lanes_in), dy = yv - load_first(sy + s, lanes_in);
    wrap(dx, dy);
    const I j = load_first(sorted + s, lanes_in);
    M keep = lanes_in & (dx * dx + dy * dy < D(r2max)) & (j != iv);
    if constexpr (UseGroups || FluidOnly) {
      const I kj = load_first(sk + s, lanes_in);
      const M fluid_like_j = andnot((kj == wall) | (kj == slip), lanes_in);
      if constexpr (UseGroups) {
        // NeighborList::visible, lane by lane.
        const I gj = load_first(sg + s, lanes_in);
        M vis = (gj == giv);
        if (is_fluid_like(ki)) vis = vis | (fluid_like_j & ((giv == zero) | (gj == zero)));
        keep = keep & vis;
      }
      if constexpr (FluidOnly) keep = keep & fluid_like_j;
    }
    c += compress_store(out + c, j, keep);
  }
#else
  for (; s < s1; ++s) {
    const Index j = sorted[s];
    Real dx = xi - sx[s], dy = yi - sy[s];
    wrap(dx, dy);
    bool keep = (dx * dx + dy * dy < r2max) & (j != i);
    if constexpr (UseGroups) keep = keep & NeighborList::visible(gi, ki, sg[s], sk[s]);
    if constexpr (FluidOnly) keep = keep & is_fluid_like(sk[s]);
    out[c] = j;
    c += keep;
  }
#endif
  return c;
}

}  // namespace

template <bool UseGroups>
void NeighborList::build_impl(const Particles& ps, const CellGrid& grid, Real support, bool fluid_only_walls) {
  const Index n = ps.size();
  const Real r2max = support * support;
  const Domain& dom = grid.domain();
  const auto& start = grid.cell_start();
  if (stride_ <= 0) stride_ = 32;
  count_.resize(n);

  for (;;) {
    index_.resize(static_cast<std::size_t>(n) * stride_);
    int overflow = 0;
#pragma omp parallel reduction(max : overflow)
    {
      const PeriodicWrap wrap(dom);
      std::vector<Index> buf;  // this thread's candidates of one particle
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i) {
        const Real xi = ps.pos[2 * i], yi = ps.pos[2 * i + 1];
        const std::int32_t gi = UseGroups ? ps.group[i] : 0;
        const std::int32_t ki = ps.kind[i];
        const int cx = grid.cell_x(xi), cy = grid.cell_y(yi);
        std::size_t candidates = 0;
        grid.for_each_stencil_cell(cx, cy, [&](int cell) { candidates += start[cell + 1] - start[cell]; });
        if (buf.size() < candidates + 64) buf.resize(candidates + 64);
        // In a fixed cell order and, inside a cell, in cell order: the list does not depend on
        // the thread count.
        int c = 0;
        if (fluid_only_walls && !is_fluid_like(ki)) {
          grid.for_each_stencil_cell(cx, cy, [&](int cell) {
            c += append_cell<UseGroups, true>(grid, wrap, i, xi, yi, gi, ki, r2max, start[cell], start[cell + 1],
                                              buf.data() + c);
          });
        } else {
          grid.for_each_stencil_cell(cx, cy, [&](int cell) {
            c += append_cell<UseGroups, false>(grid, wrap, i, xi, yi, gi, ki, r2max, start[cell], start[cell + 1],
                                               buf.data() + c);
          });
        }
        std::copy(buf.begin(), buf.begin() + std::min(c, stride_), &index_[static_cast<std::size_t>(i) * stride_]);
        count_[i] = c;
        overflow = std::max(overflow, c);
      }
    }
    if (overflow <= stride_) break;
    stride_ = static_cast<int>(overflow * 1.25) + 4;  // grow and rebuild: rare
  }
}

void NeighborList::build(const Particles& ps, const CellGrid& grid, Real support, bool use_groups,
                         bool fluid_only_walls) {
  // Two compiled loops: a scene without groups does not pay for the visibility test.
  if (use_groups)
    build_impl<true>(ps, grid, support, fluid_only_walls);
  else
    build_impl<false>(ps, grid, support, fluid_only_walls);
}

double NeighborList::mean_count() const {
  if (count_.empty()) return 0.0;
  double s = 0.0;
  for (Index c : count_) s += c;
  return s / count_.size();
}

}  // namespace sphcore
