#pragma once
// Free-surface particles: the divergence of position, div r_a = -sum_b V_b F_ab r_ab^2
// over fluid and wall neighbours (V_b = m_b / rho_b, grad W = F r), is D inside the fluid
// and falls to about D/2 at a free surface; below D - 0.5 a particle is on the surface
// (Lee et al. 2008, the usual detector of delta-SPH codes). Walls count as filled space,
// so the fluid along a wall is not surface.
#include <vector>

#include "core/sim/state.hpp"
#include "plugins/kernels/kernel.hpp"

namespace sph {

// Indices of the own fluid particles on the free surface, ascending. Needs the lists of
// the current positions (fluid_fluid, fluid_walls).
template <int D>
std::vector<std::uint32_t> free_surface_particles(const State<D>& s, const Kernel<D>& kernel) {
  const auto n = static_cast<long>(s.fluid_owned());
  std::vector<char> surface(static_cast<std::size_t>(n), 0);
  std::visit(
      [&](const auto& k) {
        auto div_over = [&](long i, const Vec<D>& ri, const NeighbourList& list, const ParticleSet<D>& set) {
          double div = 0;
          for (std::uint32_t q = list.begin(i), e = list.end(i); q < e; ++q) {
            const std::uint32_t j = list.at(i, q);
            const double r2 = (ri - set.r[j]).squaredNorm();
            if (r2 >= k.support2 || r2 == 0.0) continue;
            div -= set.m[j] / set.rho[j] * k.grad_factor(std::sqrt(r2)) * r2;
          }
          return div;
        };
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) {
          const Vec<D> ri = s.fluid.r[i];
          const double div = div_over(i, ri, s.fluid_fluid, s.fluid) + div_over(i, ri, s.fluid_walls, s.walls);
          surface[static_cast<std::size_t>(i)] = div < D - 0.5 ? 1 : 0;
        }
      },
      kernel);
  std::vector<std::uint32_t> out;
  for (long i = 0; i < n; ++i)
    if (surface[static_cast<std::size_t>(i)]) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

}  // namespace sph
