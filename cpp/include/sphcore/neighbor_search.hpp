// Cell-linked list (cell edge >= kernel support) and the neighbour lists built from it.
//
// Lists are stored with a fixed stride per particle (CSR would need a second pass over the
// cells): the stride starts at 1.4x the lattice neighbour count and grows when a particle
// overflows it, so compressed regions cost a rebuild, never a wrong answer. Each particle's
// list is built by the thread that owns the particle, in a fixed cell order: the result does
// not depend on the thread count. A particle is not in its own list.
#pragma once
#include <cstdint>
#include <vector>
#include "domain.hpp"
#include "particles.hpp"

namespace sphcore {

class CellGrid {
 public:
  void build(const Particles& ps, const Domain& domain, Real support);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int cell_of(Real x, Real y) const;
  const std::vector<Index>& cell_start() const { return cell_start_; }
  const std::vector<Index>& sorted() const { return sorted_; }
  // Particle order that makes each cell contiguous in memory (for Particles::permute).
  const std::vector<Index>& order() const { return sorted_; }
  int cell_x(Real x) const;
  int cell_y(Real y) const;
  const Domain& domain() const { return domain_; }
  // The particles' positions, groups and kinds in cell order (entry s is particle sorted()[s]),
  // so that the list build streams through a cell instead of gathering.
  const Real* sorted_x() const { return sx_.data(); }
  const Real* sorted_y() const { return sy_.data(); }
  const std::int32_t* sorted_group() const { return sg_.data(); }
  const std::int32_t* sorted_kind() const { return sk_.data(); }
  std::size_t bytes_per_particle() const { return 2 * sizeof(Index) + 2 * sizeof(Real) + 2 * sizeof(std::int32_t); }
  // Calls f(cell) for the 3x3 block of cells around (cx, cy), wrapped where the domain is
  // periodic and clipped where it is not.
  template <class F>
  void for_each_stencil_cell(int cx, int cy, F&& f) const {
    for (int oy = -1; oy <= 1; ++oy) {
      int y = cy + oy;
      if (y < 0 || y >= ny_) {
        if (!domain_.periodic_y) continue;
        y = (y + ny_) % ny_;
      }
      for (int ox = -1; ox <= 1; ++ox) {
        int x = cx + ox;
        if (x < 0 || x >= nx_) {
          if (!domain_.periodic_x) continue;
          x = (x + nx_) % nx_;
        }
        // With fewer than 3 cells in a periodic direction a cell would be visited twice;
        // build() forbids that.
        f(y * nx_ + x);
      }
    }
  }

 private:
  Domain domain_;
  int nx_ = 0, ny_ = 0;
  Real cell_w_ = 1.0, cell_h_ = 1.0;
  std::vector<Index> cell_start_, sorted_, cell_index_;
  std::vector<Real> sx_, sy_;
  std::vector<std::int32_t> sg_, sk_;
};

class NeighborList {
 public:
  // Builds the lists of every particle within `support` (strictly closer than it).
  // With `use_groups`, a pair is kept only if it is visible (see `visible`). With
  // `fluid_only_walls`, a wall particle (Wall, SlipWall) lists only its fluid-like neighbours,
  // the only ones the walls pass reads; the wall-wall pairs are wanted only when the walls'
  // own volumes are summed (Solver::summation_volumes).
  void build(const Particles& ps, const CellGrid& grid, Real support, bool use_groups = false,
             bool fluid_only_walls = false);
  // Two particles interact if they are in the same group, or if both are fluid-like and one of
  // them is in group 0 (the open cavity). So a duct's fluid sees only its own walls and the
  // free fluid beyond the nozzle exit, never another duct through a separator thinner than the
  // support; walls are seen only by fluid of their own group.
  static bool visible(std::int32_t ga, std::int32_t ka, std::int32_t gb, std::int32_t kb) {
    return ga == gb || (is_fluid_like(ka) && is_fluid_like(kb) && (ga == 0 || gb == 0));
  }
  Index count(Index i) const { return count_[i]; }
  const Index* begin(Index i) const { return &index_[static_cast<std::size_t>(i) * stride_]; }
  int stride() const { return stride_; }
  // Row i starts at index_data() + i * stride(); count_data()[i] entries are used.
  const Index* index_data() const { return index_.data(); }
  const Index* count_data() const { return count_.data(); }
  double mean_count() const;
  std::size_t bytes_per_particle() const { return (stride_ + 1) * sizeof(Index); }
  void set_initial_stride(int s) { stride_ = s; }

 private:
  template <bool UseGroups>
  void build_impl(const Particles& ps, const CellGrid& grid, Real support, bool fluid_only_walls);
  int stride_ = 0;
  std::vector<Index> count_, index_;
};

// The entries of each list that lie inside the kernel support, one bit per entry (bit k of a
// particle's row is entry k of its list). The density pass sets them; the passes after it in
// the same step (forces, surface tension, slice terms) visit only those entries, in list
// order, and so skip the skin's pairs, which would add exactly zero. 8 bytes per particle for
// lists of up to 64 entries.
class ActivePairs {
 public:
  void resize(Index n, int stride) {
    words_ = (stride + 63) / 64;
    bits_.assign(static_cast<std::size_t>(n) * words_, 0);
  }
  int words() const { return words_; }
  std::uint64_t* row(Index i) { return &bits_[static_cast<std::size_t>(i) * words_]; }
  const std::uint64_t* row(Index i) const { return &bits_[static_cast<std::size_t>(i) * words_]; }
  std::size_t bytes_per_particle() const { return words_ * sizeof(std::uint64_t); }
  // Row i starts at data() + i * words().
  std::uint64_t* data() { return bits_.data(); }
  const std::uint64_t* data() const { return bits_.data(); }

 private:
  int words_ = 0;
  std::vector<std::uint64_t> bits_;
};

// Calls f(b) for each active neighbour b of particle a, in list order.
template <class F>
inline void for_each_active(const NeighborList& nl, const ActivePairs& ap, Index a, F&& f) {
  const Index* nb = nl.begin(a);
  const std::uint64_t* row = ap.row(a);
  for (int w = 0, nw = ap.words(); w < nw; ++w, nb += 64) {
    for (std::uint64_t m = row[w]; m != 0; m &= m - 1) f(nb[__builtin_ctzll(m)]);
  }
}

}  // namespace sphcore
