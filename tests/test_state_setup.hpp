#pragma once
// Helpers of the tests that build a State by hand (tests/test_pair_terms.cpp,
// test_density_corrections.cpp, test_kernel_correction.cpp) and run in 2D and 3D:
// - D2, D3: the dimensions as types for TEST_CASE_TEMPLATE (shown as "<D2>", "<D3>");
// - lattice_sites: the sites of an n^D lattice;
// - sort_and_list: the particles sorted into a cell grid and the fluid-fluid and
//   fluid-wall neighbour lists built, as the simulation does before a right-hand side;
// - replaced: a scene text with some of its pieces replaced (a 2D scene made 3D).
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "core/neighbours/neighbour_list.hpp"
#include "core/sim/state.hpp"

using D2 = std::integral_constant<int, 2>;
using D3 = std::integral_constant<int, 3>;
TYPE_TO_STRING(D2);
TYPE_TO_STRING(D3);

namespace sph::test {

// The sites (i, j[, k]) of an n^D lattice, the first axis slowest (2D: site i n + j).
template <int D>
std::vector<Vec<D>> lattice_sites(int n) {
  int total = 1;
  for (int d = 0; d < D; ++d) total *= n;
  std::vector<Vec<D>> out(static_cast<std::size_t>(total));
  for (int k = 0; k < total; ++k) {
    int rest = k;
    for (int d = D - 1; d >= 0; --d) {
      out[static_cast<std::size_t>(k)][d] = rest % n;
      rest /= n;
    }
  }
  return out;
}

// Grid cells of size `support` over [lo, hi]; lists of the neighbours within `support`.
template <int D>
void sort_and_list(State<D>& s, double support, const std::type_identity_t<Vec<D>>& lo,
                   const std::type_identity_t<Vec<D>>& hi) {
  s.grid.cover(lo, hi, support);
  s.fluid.gather(s.grid.sort(s.fluid.r, s.fluid_cells));
  s.walls.gather(s.grid.sort(s.walls.r, s.wall_cells));
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.fluid.r, s.fluid_cells, support, s.fluid_fluid);
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.walls.r, s.wall_cells, support, s.fluid_walls);
}

// The same over the bounding box of the fluid and wall particles.
template <int D>
void sort_and_list(State<D>& s, double support) {
  Vec<D> lo = Vec<D>::Constant(1e9), hi = Vec<D>::Constant(-1e9);
  for (const auto* set : {&s.fluid, &s.walls})
    for (const auto& x : set->r) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  sort_and_list(s, support, lo, hi);
}

// `text` with each `from` (which must occur) replaced by its `to`, first occurrence only.
inline std::string replaced(std::string text, const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, "no \"" << from << "\" in the scene text");
    text.replace(at, from.size(), to);
  }
  return text;
}

}  // namespace sph::test
