#pragma once
// The total force of the fluid on the wall particles inside a box: minus the sum over
// fluid particles a of m_a times the acceleration their wall neighbours b in the box give
// them, from the fluid pass's own pair terms (core/physics/rhs.hpp: pressure, artificial
// or laminar viscosity, tensile term; no kernel correction, walls carry no SPS stress).
// With dynamic boundary particles those terms are antisymmetric, so this is exactly the
// momentum the fluid gives the walls. Per-particle shares are summed in index order:
// the same bits on any thread count.
#include <array>
#include <vector>

#include "core/physics/rhs.hpp"
#include "core/sim/state.hpp"

namespace sph {

// in_box[b] != 0 for the wall particles of the region. Needs the lists of the current
// positions (fluid_walls) and derived p_rho2, c of both sets. N (2D: N per m of width).
template <int D>
std::array<double, 3> wall_force(const State<D>& s, const Kernel<D>& kernel, const Viscosity& viscosity,
                                 const TensileCorrection& tensile, const std::vector<char>& in_box) {
  const ParticleSet<D>& f = s.fluid;
  const auto n = static_cast<long>(s.fluid_owned());
  std::vector<double> share(3 * static_cast<std::size_t>(n), 0.0);
  std::visit(
      [&](const auto& k, const auto& visc, const auto& tens) {
        using K = std::decay_t<decltype(k)>;
        using V = std::decay_t<decltype(visc)>;
        using Tn = std::decay_t<decltype(tens)>;
        const detail::PairSource<D> walls(s.walls);
        const NoDiffusion diff;
        double inv_wdp = 0;
        if constexpr (Tn::kActive) inv_wdp = 1.0 / k.w(tens.dp);
#pragma omp parallel
        {
          // The neighbours in the box, padded like a list (NeighbourList::kPadding) with a valid index.
          std::vector<std::uint32_t> mine;
#pragma omp for schedule(dynamic, 128)
          for (long i = 0; i < n; ++i) {
            mine.clear();
            for (std::uint32_t q = s.fluid_walls.begin(i), e = s.fluid_walls.end(i); q < e; ++q)
              if (in_box[s.fluid_walls.index[q]]) mine.push_back(s.fluid_walls.index[q]);
            if (mine.empty()) continue;
            const auto count = static_cast<std::uint32_t>(mine.size());
            mine.resize(mine.size() + NeighbourList::kPadding, mine.front());
            detail::PairSums<D> a = detail::own_values(f, static_cast<std::size_t>(i));
            detail::add_pairs<D, K, V, NoDiffusion, Tn, false, false, false>(
                k, visc, diff, tens, inv_wdp, static_cast<std::uint32_t>(i), a, walls, mine.data(), count);
            for (int d = 0; d < 3; ++d)
              share[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(d)] = -f.m[i] * a.acc[d];
          }
        }
      },
      kernel, viscosity, tensile);
  std::array<double, 3> force{0, 0, 0};
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      force[static_cast<std::size_t>(d)] += share[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(d)];
  return force;
}

}  // namespace sph
