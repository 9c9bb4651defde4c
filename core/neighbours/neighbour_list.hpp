#pragma once
// Neighbour lists (CSR): for each query particle i, the particles of one set within
// `radius` = support + skin, in cell order. A set's list against itself leaves i out of
// i's list: no pass has a pair term at r = 0, and one entry fewer per particle fills
// whole 8-lane vectors more often (docs/performance.md, "A particle is not its own
// neighbour"). Built from the cell grid and kept over steps (Verlet lists,
// core/sim/simulation_impl.hpp: rebuilt once the particles have moved far enough to use
// up the skin), read by every right-hand side and pass, which still test r < support.
// Each pass over a list visits ~1.2x the true neighbours instead of the ~3x candidates of
// the 3^D cells.
// A list of a set against itself is stored relative (j - i in 2 bytes) when every pair
// fits: in cell order a neighbour is at most two rows (2D) or planes (3D) of cells away,
// a few thousand places, so the lists take half the memory (docs/performance.md); else,
// and for lists between two sets, absolute (4 bytes per neighbour). A list that did not
// fit stays absolute for its next kRetryRelative builds: each is then written once, in
// the array it has, instead of twice with both arrays freed and allocated again.
// Deterministic for any thread count: a query's list is in cell order whoever builds it.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <vector>

#include "core/config/errors.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/neighbours/within_avx512.hpp"

namespace sph {

struct NeighbourList {
  // The entries hold kPadding valid values past the last list, so a vectorised reader
  // may round a list's length up to whole vectors (the extra lanes masked off) and never
  // run a scalar remainder loop (core/physics/rhs.hpp).
  static constexpr std::uint32_t kPadding = 8;
  static constexpr long kMaxDelta = 32767;  // |j - i| of a relative list
  std::vector<std::uint32_t> offset;        // size n + 1; empty: no list at all (every range empty)
  std::vector<std::uint32_t> index;         // absolute lists: j
  std::vector<std::int16_t> delta;          // relative lists: j - i
  bool relative = false;
  static constexpr int kRetryRelative = 64;  // builds a list stays absolute after it did not fit
  int absolute_builds = 0;                   // of those, left before relative entries are tried again

  std::uint32_t begin(std::size_t i) const { return offset.empty() ? 0u : offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset.empty() ? 0u : offset[i + 1]; }
  // The q-th entry (begin(i) <= q < end(i)) of query i's list.
  std::uint32_t at(std::size_t i, std::uint32_t q) const {
    return relative ? static_cast<std::uint32_t>(static_cast<long>(i) + delta[q]) : index[q];
  }
  std::size_t entries() const { return offset.empty() ? 0 : offset.back(); }  // over all queries
  // Drops every list: begin(i) = end(i) = 0 for any i, no memory held.
  void clear() {
    std::vector<std::uint32_t>().swap(offset);
    std::vector<std::uint32_t>().swap(index);
    std::vector<std::int16_t>().swap(delta);
    relative = false;
    absolute_builds = 0;
  }
  std::size_t bytes() const {
    return (offset.capacity() + index.capacity()) * sizeof(std::uint32_t) + delta.capacity() * sizeof(std::int16_t);
  }
};

// Particle i's relative list d[0, n) (core/neighbours/neighbour_list.hpp) as particle
// indices in `out`, to whole 8-lane vectors (the lanes past n hold i), for a vectorised pair loop
// (core/physics/rhs.hpp, add_pairs): with 2-byte entries in its own loop GCC 12 vectorises the pair loop in 16-byte
// vectors, 2 doubles to a vector instead of 4 (40% slower, docs/performance.md).
inline const std::uint32_t* absolute_list(const std::int16_t* d, std::uint32_t n, std::uint32_t i,
                                          std::vector<std::uint32_t>& out) {
  const std::uint32_t n_vec = (n + 7u) & ~7u;
  if (out.size() < n_vec) out.resize(2 * n_vec);
  const auto base = static_cast<std::int32_t>(i);
  std::uint32_t* o = out.data();
#pragma omp simd
  for (std::uint32_t q = 0; q < n_vec; ++q) o[q] = static_cast<std::uint32_t>(base + (q < n ? d[q] : 0));
  return o;
}

// Query i's list as absolute indices, to whole 8-lane vectors (the lanes past its length
// hold valid indices, which a vectorised reader masks off): an absolute list's own entries
// (kPadding valid values past the last list), a relative one decoded into `scratch`.
inline const std::uint32_t* padded_indices(const NeighbourList& list, std::size_t i,
                                           std::vector<std::uint32_t>& scratch) {
  const std::uint32_t b = list.begin(i), n = list.end(i) - b;
  if (n == 0) return nullptr;  // nothing read
  return list.relative ? absolute_list(list.delta.data() + b, n, static_cast<std::uint32_t>(i), scratch)
                       : list.index.data() + b;
}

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
                           std::uint32_t end, std::uint32_t skip, double r2max) {
  double xl[3] = {x[0], D > 1 ? x[1] : 0.0, D > 2 ? x[2] : 0.0};
  std::uint32_t count = 0;
#pragma omp simd reduction(+ : count)
  for (std::uint32_t q = begin; q < end; ++q) {
    std::size_t j = q;
    if constexpr (kMapped) j = map[q];
    const std::uint32_t near = distance2<D>(xl, set + D * j) < r2max ? 1u : 0u;
    count += near & (j != skip ? 1u : 0u);
  }
  return count;
}

// Entries sized to their length plus 3% (no growth by doubling), kPadding zeros past `total`.
// The entries before `total` are left as they are: the writing pass writes every one, and
// zeroing them first was a serial pass over the whole list at every rebuild.
template <class T>
void size_entries(std::vector<T>& v, std::size_t total) {
  const std::size_t n = total + NeighbourList::kPadding;
  if (v.capacity() < n || v.capacity() > n + n / 8) {
    std::vector<T>().swap(v);  // empty first: a reserve on the old entries would copy them
    v.reserve(n + n / 32);     // a little room: a developing flow lengthens the lists slowly
  }
  v.resize(n);
  std::fill(v.begin() + static_cast<std::ptrdiff_t>(total), v.end(), T{0});  // 0: valid (j = 0, or j = i)
}

// Two passes over the candidates of the 3^D cells around each query: one counts the
// neighbours (the offsets, by a prefix sum), one writes them in place (relative entries
// if `self` and they all fit, else a second writing pass in absolute ones). No per-thread
// copy of the lists: the memory is the lists themselves (docs/performance.md), for twice
// the distance tests of one pass, paid only when the lists are rebuilt.
template <int D, bool kMapped>
void build_neighbour_list(const CellGrid<D>& grid, const VecArray<D>& query, std::size_t nquery, const VecArray<D>& set,
                          const typename CellGrid<D>::Index& cells, double radius, NeighbourList& out,
                          const std::uint32_t* map, bool self) {
  const double r2max = radius * radius;
  out.offset.assign(nquery + 1, 0);
  const auto nq = static_cast<long>(nquery);
  // A query is not its own neighbour: in a list of a set against itself, query i (a
  // particle index, also when mapped) is left out of its list. Every pass over the lists
  // tests r > 0 or has no term at r = 0, except the sums that take the particle's own
  // W(0), which add it themselves (kernel_sum, the Shepard and MLS filters).
  auto skip_of = [self](long i) { return self ? static_cast<std::uint32_t>(i) : ~std::uint32_t{0}; };
  // Branch-free compaction of the candidates of query i into dst (room for all of them):
  // every candidate is written, the kept ones advance the end. About a third of the
  // candidates are kept, so an `if` would mispredict often. Returns the count kept.
  auto compact = [&](long i, std::uint32_t* dst) {
    const Vec<D> xi = query[static_cast<std::size_t>(i)];
    const std::uint32_t skip = skip_of(i);
    std::uint32_t kept = 0;
    for (const auto& rg : grid.ranges(xi, cells))
      for (std::uint32_t q = rg.begin; q < rg.end; ++q) {
        std::uint32_t j = q;
        if constexpr (kMapped) j = map[q];
        dst[kept] = j;
        const std::uint32_t near = distance2<D>(xi.data(), set[j].data()) < r2max ? 1u : 0u;
        kept += near & (j != skip ? 1u : 0u);
      }
    return kept;
  };
  auto candidates = [&](long i) {
    std::size_t c = 0;
    for (const auto& rg : grid.ranges(query[static_cast<std::size_t>(i)], cells)) c += rg.end - rg.begin;
    return c;
  };
  bool disagree = false, too_far = false, no_memory = false;
#ifdef SPH_LISTS_AVX512
  // 16 candidates at a time (core/neighbours/within_avx512.hpp), straight into the entries;
  // periodic halos (mapped sets) and 1D take the portable passes.
  constexpr bool kSimd = !kMapped && D >= 2;
  // Query i's entries; relative ones widen d_min / d_max to their j - i.
  auto write_simd = [&](long i, bool relative, __m512i& d_min, __m512i& d_max) {
    const double* xi = query[static_cast<std::size_t>(i)].data();
    const std::uint32_t at = out.offset[static_cast<std::size_t>(i)];
    const std::uint32_t room = out.offset[static_cast<std::size_t>(i) + 1] - at;
    std::uint32_t kept = 0;
    for (const auto& rg : grid.ranges(query[static_cast<std::size_t>(i)], cells)) {
      if (relative)
        kept = write_within_avx512<D>(xi, flat_data<D>(set), rg.begin, rg.end, skip_of(i), r2max, out.delta.data() + at,
                                      kept, room, static_cast<std::int32_t>(i), d_min, d_max);
      else
        kept = write_within_avx512<D>(xi, flat_data<D>(set), rg.begin, rg.end, skip_of(i), r2max, out.index.data() + at,
                                      kept, room, 0, d_min, d_max);
    }
    if (kept != room) {
#pragma omp atomic write
      disagree = true;  // a bug, never a result: reported below, nothing written past the slot
    }
  };
#endif
  // Relative entries only for a set against itself in its own cell order, and not while
  // the last overflow's absolute builds last.
  const bool may_be_relative = self && !kMapped;
  out.relative = may_be_relative && out.absolute_builds == 0;
  if (may_be_relative && out.absolute_builds > 0) --out.absolute_builds;
  if (out.relative)
    std::vector<std::uint32_t>().swap(out.index);
  else
    std::vector<std::int16_t>().swap(out.delta);
#pragma omp parallel
  {
    std::vector<std::uint32_t> scratch;  // one query's candidates
#pragma omp for schedule(static)
    for (long i = 0; i < nq; ++i) {
      const double* xi = query[static_cast<std::size_t>(i)].data();
      std::uint32_t count = 0;
      for (const auto& rg : grid.ranges(query[static_cast<std::size_t>(i)], cells)) {
#ifdef SPH_LISTS_AVX512
        if constexpr (kSimd) {
          count += count_within_avx512<D>(xi, flat_data<D>(set), rg.begin, rg.end, skip_of(i), r2max);
          continue;
        }
#endif
        count += count_within<D, kMapped>(xi, flat_data<D>(set), map, rg.begin, rg.end, skip_of(i), r2max);
      }
      out.offset[static_cast<std::size_t>(i) + 1] = count;
    }
#pragma omp single
    {
      for (std::size_t i = 0; i < nquery; ++i) out.offset[i + 1] += out.offset[i];
      try {  // an exception cannot leave the parallel region: thrown after it
        if (out.relative)
          size_entries(out.delta, out.offset[nquery]);
        else
          size_entries(out.index, out.offset[nquery]);
      } catch (const std::bad_alloc&) {
        no_memory = true;
      }
    }
    // Writes every query's entries; false if a relative one does not fit in 2 bytes.
    auto write = [&](bool relative) {
      bool fits = true;
#ifdef SPH_LISTS_AVX512
      __m512i d_min = _mm512_setzero_si512(), d_max = _mm512_setzero_si512();  // this thread's j - i
#endif
#pragma omp for schedule(static)
      for (long i = 0; i < nq; ++i) {
#ifdef SPH_LISTS_AVX512
        if constexpr (kSimd) {
          write_simd(i, relative, d_min, d_max);
          continue;
        }
#endif
        const std::size_t c = candidates(i);
        if (scratch.size() < c + 1) {
          try {
            scratch.resize(2 * c + 1);
          } catch (const std::bad_alloc&) {
#pragma omp atomic write
            no_memory = true;
            continue;
          }
        }
        const std::uint32_t kept = compact(i, scratch.data());
        const std::uint32_t at = out.offset[static_cast<std::size_t>(i)];
        if (kept != out.offset[static_cast<std::size_t>(i) + 1] - at) {
#pragma omp atomic write
          disagree = true;  // a bug, never a result (see distance2): reported below, nothing overrun
          continue;
        }
        if (!relative) {
          std::copy(scratch.data(), scratch.data() + kept, out.index.data() + at);
          continue;
        }
        for (std::uint32_t e = 0; e < kept; ++e) {
          const long d = static_cast<long>(scratch[e]) - i;
          fits = fits && d >= -NeighbourList::kMaxDelta && d <= NeighbourList::kMaxDelta;
          out.delta[at + e] = static_cast<std::int16_t>(d);
        }
      }
#ifdef SPH_LISTS_AVX512
      if constexpr (kSimd) fits = within_limit(d_min, d_max, static_cast<std::int32_t>(NeighbourList::kMaxDelta));
#endif
      return fits;
    };
    // no_memory is set before the single's barrier: every thread takes the same branch.
    if (!no_memory && !write(out.relative)) {
#pragma omp atomic write
      too_far = true;
    }
#pragma omp barrier
    if (too_far && !no_memory) {  // some pair too far apart in the order: every list absolute
#pragma omp single
      {
        std::vector<std::int16_t>().swap(out.delta);
        out.relative = false;
        out.absolute_builds = NeighbourList::kRetryRelative;
        try {
          size_entries(out.index, out.offset[nquery]);
        } catch (const std::bad_alloc&) {
          no_memory = true;
        }
      }
      if (!no_memory) write(false);
    }
  }
  if (no_memory) throw std::bad_alloc();
  if (disagree)
    throw RuntimeFailure("neighbour list: the counting and writing passes disagree on a distance (internal error)");
}

}  // namespace detail

// Lists, for queries [0, nquery) of `query`, the particles of `set` (binned in `cells`)
// within `radius`. `radius` must not exceed the grid's cell size. If `map` is given,
// `set` is not in cell order and map[q] is the particle at sorted position q (the
// cells' order): the list then holds particle indices (periodic halos). The list is
// relative (NeighbourList::relative) when `query` is `set` and every pair fits.
template <int D>
void build_neighbour_list(const CellGrid<D>& grid, const VecArray<D>& query, std::size_t nquery, const VecArray<D>& set,
                          const typename CellGrid<D>::Index& cells, double radius, NeighbourList& out,
                          const std::uint32_t* map = nullptr) {
  const bool self = &query == &set;
  if (map)
    detail::build_neighbour_list<D, true>(grid, query, nquery, set, cells, radius, out, map, self);
  else
    detail::build_neighbour_list<D, false>(grid, query, nquery, set, cells, radius, out, nullptr, self);
}

}  // namespace sph
