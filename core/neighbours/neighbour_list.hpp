#pragma once
// Per-step neighbour lists (CSR): for each query particle i, the indices of the
// particles of one set within `radius` = support + skin, in cell order. Built once per
// step from the cell grid, then read by both right-hand sides of the predictor-corrector
// (and any other pass), which still test r < support: the skin covers the relative
// motion of two particles during the step, so no pair that comes within the support
// before the next rebuild is missed. Building costs the candidate tests of one cell
// sweep; each pass over the list then visits ~1.2x the true neighbours instead of the
// ~3x candidates of the 3^D cells. 4 bytes per neighbour.
// Deterministic for any thread count: each thread lists a contiguous chunk of queries
// and the chunks are concatenated in order.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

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

  // Per-thread buffers kept between builds (they only grow): no allocation per step.
  std::vector<std::vector<std::uint32_t>> chunk_buffer;
  std::vector<std::size_t> chunk_begin, chunk_used;
};

namespace detail {

template <int D, bool kMapped>
void build_neighbour_list(const CellGrid<D>& grid, const VecArray<D>& query, std::size_t nquery, const VecArray<D>& set,
                          const typename CellGrid<D>::Index& cells, double radius, NeighbourList& out,
                          const std::uint32_t* map) {
  const double r2max = radius * radius;
  out.offset.assign(nquery + 1, 0);
  auto& chunks = out.chunk_buffer;
  auto& chunk_begin = out.chunk_begin;
  auto& chunk_used = out.chunk_used;
  const auto max_threads = static_cast<std::size_t>(omp_get_max_threads());
  if (chunks.size() < max_threads) chunks.resize(max_threads);
  chunk_begin.assign(max_threads + 1, nquery);
  chunk_used.assign(max_threads, 0);
#pragma omp parallel
  {
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = nquery * t / nt, hi = nquery * (t + 1) / nt;
    chunk_begin[t] = lo;
    auto& mine = chunks[t];
    std::size_t used = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      const Vec<D> xi = query[i];
      const auto ranges = grid.ranges(xi, cells);
      std::size_t candidates = 0;
      for (const auto& rg : ranges) candidates += rg.end - rg.begin;
      if (mine.size() < used + candidates) mine.resize(2 * (used + candidates));
      // Branch-free compaction: every candidate is written, kept ones advance the end.
      // About a third of the candidates are kept, so an `if` would mispredict often.
      std::uint32_t* dst = mine.data() + used;
      for (const auto& rg : ranges)
        for (std::uint32_t q = rg.begin; q < rg.end; ++q) {
          std::uint32_t j = q;
          if constexpr (kMapped) j = map[q];
          *dst = j;
          dst += (xi - set[j]).squaredNorm() < r2max ? 1 : 0;
        }
      used = static_cast<std::size_t>(dst - mine.data());
      out.offset[i + 1] = static_cast<std::uint32_t>(used);  // local count, fixed below
    }
    chunk_used[t] = used;
#pragma omp barrier
#pragma omp single
    {
      std::size_t total = 0;
      for (std::size_t c = 0; c < nt; ++c) {
        const std::size_t lo_c = chunk_begin[c], hi_c = c + 1 < nt ? chunk_begin[c + 1] : nquery;
        for (std::size_t i = lo_c; i < hi_c; ++i) out.offset[i + 1] += static_cast<std::uint32_t>(total);
        total += chunk_used[c];
      }
      out.index.resize(total + NeighbourList::kPadding);
      std::fill(out.index.begin() + static_cast<long>(total), out.index.end(), 0u);  // 0: valid in a non-empty set
    }
    std::copy(mine.begin(), mine.begin() + static_cast<long>(used), out.index.begin() + out.offset[lo]);
  }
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
