#pragma once
// The total force of the fluid on wall particles (a box's, or a rigid body's, with its
// torque): minus the sum over fluid particles a of m_a times the acceleration their wall
// neighbours b there give them, from the fluid pass's own pair terms (core/physics/rhs.hpp:
// pressure, artificial or laminar viscosity, tensile term; no kernel correction, walls
// carry no SPS stress) and the wall friction's drag (plugins/friction).
// With dynamic boundary particles those terms are antisymmetric, so this is exactly the
// momentum the fluid gives the walls. Summed in fixed blocks of particles in index order:
// the same bits on any thread count.
#include <algorithm>
#include <array>
#include <vector>

#include "core/physics/rhs.hpp"
#include "core/sim/state.hpp"
#include "plugins/friction/wall_friction.hpp"

namespace sph {

// Force and torque of the fluid on each of `centre.size()` rigid bodies: body[b] is the
// body of wall particle b (-1: none), the torque taken about centre[k]. Each fluid-wall
// pair's force is applied at the wall particle, so viscous forces that are not along the
// pair's line (laminar viscosity) turn the body too. Per-pair terms as wall_force's.
// loads[k] = {F_x, F_y, F_z, T_x, T_y, T_z}: N and N m (2D: per m of width, F_y = 0, only
// T_y, about the x-z plane's normal, positive turning +z towards +x). Summed in blocks of
// kLoadBlock fluid particles by index, each block in index order, the blocks in order: the
// same bits on any thread count, without a per-particle array (6 nb doubles per fluid
// particle, allocated and zeroed at every series sample and every floating body's step).
constexpr long kLoadBlock = 256;

template <int D>
std::vector<std::array<double, 6>> body_loads(const State<D>& s, const Kernel<D>& kernel, const Viscosity& viscosity,
                                              const TensileCorrection& tensile, const std::vector<int>& body,
                                              const VecArray<D>& centre) {
  const ParticleSet<D>& f = s.fluid;
  const auto n = static_cast<long>(s.fluid_owned());
  const std::size_t nb = centre.size();
  const long blocks = (n + kLoadBlock - 1) / kLoadBlock;
  std::vector<double> share(6 * nb * static_cast<std::size_t>(blocks), 0.0);
  std::visit(
      [&](const auto& k, const auto& visc, const auto& tens) {
        using K = std::decay_t<decltype(k)>;
        using V = std::decay_t<decltype(visc)>;
        using Tn = std::decay_t<decltype(tens)>;
        const detail::PairSource<D> walls(s.walls);
        const NoDiffusion diff;
        const bool friction = !s.wall_friction.empty(), moving = s.has_wall_motion();
        double inv_wdp = 0;
        if constexpr (Tn::kActive) inv_wdp = 1.0 / k.w(tens.dp);
#pragma omp parallel
        {
          std::uint32_t one[1 + NeighbourList::kPadding];
#pragma omp for schedule(dynamic, 1)
          for (long block = 0; block < blocks; ++block) {
            double* sum = &share[6 * nb * static_cast<std::size_t>(block)];
            for (long i = block * kLoadBlock, end = std::min(n, i + kLoadBlock); i < end; ++i) {
              for (std::uint32_t q = s.fluid_walls.begin(i), e = s.fluid_walls.end(i); q < e; ++q) {
                const std::uint32_t b = s.fluid_walls.at(i, q);
                const int kb = body[b];
                if (kb < 0) continue;
                std::fill(std::begin(one), std::end(one), b);
                detail::PairSums<D> a = detail::own_values(f, static_cast<std::size_t>(i));
                detail::add_pairs<D, K, V, NoDiffusion, Tn, false, false, false>(
                    k, visc, diff, tens, inv_wdp, static_cast<std::uint32_t>(i), a, walls, one, 1);
                if (friction) {  // the wall function's drag of element b (plugins/friction)
                  const auto ui = static_cast<std::size_t>(i);
                  const Vec<D> drag = moving ? wall_drag<D, K, true, false>(k, s, f.r[ui], f.v[ui], one, 1).acc
                                             : wall_drag<D, K, false, false>(k, s, f.r[ui], f.v[ui], one, 1).acc;
                  for (int d = 0; d < D; ++d) a.acc[d] += drag[d];
                }
                // The pair's force on b, applied at r_b; 2D vectors embedded as (x, 0, z).
                double F[3] = {0, 0, 0}, r[3] = {0, 0, 0};
                for (int d = 0; d < D; ++d) {
                  const int e3 = D == 2 && d == 1 ? 2 : d;
                  F[e3] = -f.m[i] * a.acc[d];
                  r[e3] = s.walls.r[b][d] - centre[static_cast<std::size_t>(kb)][d];
                }
                double* out = sum + 6 * static_cast<std::size_t>(kb);
                out[0] += F[0];
                out[1] += F[1];
                out[2] += F[2];
                out[3] += r[1] * F[2] - r[2] * F[1];
                out[4] += r[2] * F[0] - r[0] * F[2];
                out[5] += r[0] * F[1] - r[1] * F[0];
              }
            }
          }
        }
      },
      kernel, viscosity, tensile);
  std::vector<std::array<double, 6>> loads(nb, std::array<double, 6>{0, 0, 0, 0, 0, 0});
  for (long block = 0; block < blocks; ++block)
    for (std::size_t kb = 0; kb < nb; ++kb)
      for (std::size_t c = 0; c < 6; ++c) loads[kb][c] += share[6 * (static_cast<std::size_t>(block) * nb + kb) + c];
  // 2D: report the force as (F_x, F_z, 0) like wall_force, the torque about y.
  if constexpr (D == 2)
    for (auto& l : loads) {
      l[1] = l[2];
      l[2] = 0;
    }
  return loads;
}

// in_box[b] != 0 for the wall particles of the region. Needs the lists of the current
// positions (fluid_walls) and derived p_rho2, c of both sets. N (2D: N per m of width).
template <int D>
std::array<double, 3> wall_force(const State<D>& s, const Kernel<D>& kernel, const Viscosity& viscosity,
                                 const TensileCorrection& tensile, const std::vector<char>& in_box) {
  std::vector<int> body(in_box.size());
  for (std::size_t i = 0; i < in_box.size(); ++i) body[i] = in_box[i] ? 0 : -1;
  const auto loads = body_loads<D>(s, kernel, viscosity, tensile, body, VecArray<D>(1, Vec<D>::Zero()));
  return {loads[0][0], loads[0][1], loads[0][2]};
}

}  // namespace sph
