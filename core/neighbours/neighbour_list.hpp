#pragma once
// Neighbour lists (CSR): for each query particle i, the indices of the particles of one
// set within `radius` = support + skin, in cell order. Built from the cell grid and kept
// over steps (Verlet lists, core/sim/simulation_impl.hpp: rebuilt once the particles have
// moved far enough to use up the skin), read by every right-hand side and pass, which
// still test r < support. Each pass over a list visits ~1.2x the true neighbours instead
// of the ~3x candidates of the 3^D cells. 4 bytes per neighbour.
// Deterministic for any thread count: a query's list is in cell order whoever builds it.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/config/errors.hpp"
#include "core/neighbours/cell_grid.hpp"

namespace sph {

struct NeighbourList {
  // `index` holds kPadding valid entries past the last list, so a vectorised reader may
  // round a list's length up to whole vectors (the extra lanes masked off) and never
  // run a scalar remainder loop (core/physics/rhs.hpp).
  static constexpr std::uint32_t kPadding = 8;
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> index;

  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t bytes() const { return (offset.capacity() + index.capacity()) * sizeof(std::uint32_t); }
};

namespace detail {

// |x - y|^2 with explicit fused multiply-adds: the counting pass (vectorised) and the
// writing pass (scalar) must agree bit for bit on every candidate at the radius, or a
// list would overrun its slot; left to itself the compiler may contract one and not the other.
template <int D>
inline double distance2(const double* x, const double* y) {
  const double d0 = x[0] - y[0];
  double r2 = d0 * d0;
  if constexpr (D > 1) r2 = std::fma(x[1] - y[1], x[1] - y[1], r2);
  if constexpr (D > 2) r2 = std::fma(x[2] - y[2], x[2] - y[2], r2);
  return r2;
}

// How many of the particles [begin, end) of the cell order (set[map[q]] if kMapped, else
// set[q]; positions as D consecutive doubles) lie within sqrt(r2max) of x. A pure count:
// it vectorises (contiguous loads when not mapped), unlike the compaction that follows.
template <int D, bool kMapped>
std::uint32_t count_within(const double* x, const double* set, const std::uint32_t* map, std::uint32_t begin,
                           std::uint32_t end, double r2max) {
  double xl[3] = {x[0], D > 1 ? x[1] : 0.0, D > 2 ? x[2] : 0.0};
  std::uint32_t count = 0;
#pragma omp simd reduction(+ : count)
  for (std::uint32_t q = begin; q < end; ++q) {
    std::size_t j = q;
    if constexpr (kMapped) j = map[q];
    count += distance2<D>(xl, set + D * j) < r2max ? 1u : 0u;
  }
  return count;
}

// Two passes over the candidates of the 3^D cells around each query: one counts the
// neighbours (the offsets, by a prefix sum), one writes them in place. No per-thread
// copy of the lists: the memory is the lists themselves (docs/performance.md), for twice
// the distance tests of one pass, paid only when the lists are rebuilt.
template <int D, bool kMapped>
void build_neighbour_list(const CellGrid<D>& grid, const VecArray<D>& query, std::size_t nquery, const VecArray<D>& set,
                          const typename CellGrid<D>::Index& cells, double radius, NeighbourList& out,
                          const std::uint32_t* map) {
  const double r2max = radius * radius;
  out.offset.assign(nquery + 1, 0);
  const auto nq = static_cast<long>(nquery);
  // Branch-free compaction of the candidates of query i into dst (room for all of them):
  // every candidate is written, the kept ones advance the end. About a third of the
  // candidates are kept, so an `if` would mispredict often. Returns the count kept.
  auto compact = [&](long i, std::uint32_t* dst) {
    const Vec<D> xi = query[static_cast<std::size_t>(i)];
    std::uint32_t kept = 0;
    for (const auto& rg : grid.ranges(xi, cells))
      for (std::uint32_t q = rg.begin; q < rg.end; ++q) {
        std::uint32_t j = q;
        if constexpr (kMapped) j = map[q];
        dst[kept] = j;
        kept += distance2<D>(xi.data(), set[j].data()) < r2max ? 1u : 0u;
      }
    return kept;
  };
  auto candidates = [&](long i) {
    std::size_t c = 0;
    for (const auto& rg : grid.ranges(query[static_cast<std::size_t>(i)], cells)) c += rg.end - rg.begin;
    return c;
  };
  bool disagree = false;
#pragma omp parallel
  {
    std::vector<std::uint32_t> scratch;  // one query's candidates
#pragma omp for schedule(static)
    for (long i = 0; i < nq; ++i) {
      const double* xi = query[static_cast<std::size_t>(i)].data();
      std::uint32_t count = 0;
      for (const auto& rg : grid.ranges(query[static_cast<std::size_t>(i)], cells))
        count += count_within<D, kMapped>(xi, flat_data<D>(set), map, rg.begin, rg.end, r2max);
      out.offset[static_cast<std::size_t>(i) + 1] = count;
    }
#pragma omp single
    {
      for (std::size_t i = 0; i < nquery; ++i) out.offset[i + 1] += out.offset[i];
      const std::size_t total = out.offset[nquery];
      out.index.resize(total + NeighbourList::kPadding);
      std::fill(out.index.begin() + static_cast<long>(total), out.index.end(), 0u);  // 0: valid in a non-empty set
    }
#pragma omp for schedule(static)
    for (long i = 0; i < nq; ++i) {
      const std::size_t c = candidates(i);
      if (scratch.size() < c + 1) scratch.resize(2 * c + 1);
      const std::uint32_t kept = compact(i, scratch.data());
      if (kept != out.offset[static_cast<std::size_t>(i) + 1] - out.offset[static_cast<std::size_t>(i)]) {
#pragma omp atomic write
        disagree = true;  // a bug, never a result (see distance2): reported below, nothing overrun
        continue;
      }
      std::copy(scratch.data(), scratch.data() + kept, out.index.data() + out.offset[static_cast<std::size_t>(i)]);
    }
  }
  if (disagree)
    throw RuntimeFailure("neighbour list: the counting and writing passes disagree on a distance (internal error)");
}

}  // namespace detail

// Lists, for queries [0, nquery) of `query`, the particles of `set` (binned in `cells`)
// within `radius`. `radius` must not exceed the grid's cell size. If `map` is given,
// `set` is not in cell order and map[q] is the particle at sorted position q (the
// cells' order): the list then holds particle indices (periodic halos).
template <int D>
void build_neighbour_list(const CellGrid<D>& grid, const VecArray<D>& query, std::size_t nquery, const VecArray<D>& set,
                          const typename CellGrid<D>::Index& cells, double radius, NeighbourList& out,
                          const std::uint32_t* map = nullptr) {
  if (map)
    detail::build_neighbour_list<D, true>(grid, query, nquery, set, cells, radius, out, map);
  else
    detail::build_neighbour_list<D, false>(grid, query, nquery, set, cells, radius, out, nullptr);
}

}  // namespace sph
