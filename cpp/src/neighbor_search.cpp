#include "sphcore/neighbor_search.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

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
}

template <bool UseGroups>
void NeighborList::build_impl(const Particles& ps, const CellGrid& grid, Real support) {
  const Index n = ps.size();
  const Real r2max = support * support;
  const Domain& dom = grid.domain();
  const auto& start = grid.cell_start();
  const auto& sorted = grid.sorted();
  if (stride_ <= 0) stride_ = 32;
  count_.resize(n);

  for (;;) {
    index_.resize(static_cast<std::size_t>(n) * stride_);
    int overflow = 0;
#pragma omp parallel for schedule(static) reduction(max : overflow)
    for (Index i = 0; i < n; ++i) {
      const Real xi = ps.pos[2 * i], yi = ps.pos[2 * i + 1];
      const PeriodicWrap wrap(dom);
      [[maybe_unused]] const std::int32_t gi = UseGroups ? ps.group[i] : 0, ki = ps.kind[i];
      const int cx = grid.cell_x(xi), cy = grid.cell_y(yi);
      Index* out = &index_[static_cast<std::size_t>(i) * stride_];
      int c = 0;
      grid.for_each_stencil_cell(cx, cy, [&](int cell) {
        for (Index s = start[cell]; s < start[cell + 1]; ++s) {
          const Index j = sorted[s];
          if (j == i) continue;
          Real dx = xi - ps.pos[2 * j], dy = yi - ps.pos[2 * j + 1];
          wrap(dx, dy);
          bool keep = dx * dx + dy * dy < r2max;
          if constexpr (UseGroups) keep = keep && visible(gi, ki, ps.group[j], ps.kind[j]);
          if (keep) {
            if (c < stride_) out[c] = j;
            ++c;
          }
        }
      });
      count_[i] = c;
      overflow = std::max(overflow, c);
    }
    if (overflow <= stride_) break;
    stride_ = static_cast<int>(overflow * 1.25) + 4;  // grow and rebuild: rare
  }
}

void NeighborList::build(const Particles& ps, const CellGrid& grid, Real support, bool use_groups) {
  // Two compiled loops: a scene without groups does not pay for the visibility test.
  if (use_groups)
    build_impl<true>(ps, grid, support);
  else
    build_impl<false>(ps, grid, support);
}

double NeighborList::mean_count() const {
  if (count_.empty()) return 0.0;
  double s = 0.0;
  for (Index c : count_) s += c;
  return s / count_.size();
}

}  // namespace sphcore
