#pragma once
// The loop shared by the repulsive wall models: for every own fluid particle a, the force
// per unit mass force(a, k) of each wall particle k it lists in s.fluid_repulsive is added
// to dv_a/dt, and s.max_accel is raised to the largest resulting |dv_a/dt|. A gather over
// a (a writes only to a): the same bits for any thread count. `force` is a lambda inlined
// into the loop (no std::function).
#include <algorithm>
#include <cmath>

#include "core/sim/state.hpp"

namespace sph {

template <int D, class Force>
void add_repulsion(State<D>& s, Force force) {
  ParticleSet<D>& f = s.fluid;
  const auto n = static_cast<long>(s.fluid_owned());
  const NeighbourList& list = s.fluid_repulsive;
  double max_acc2 = s.max_accel * s.max_accel;
#pragma omp parallel for schedule(dynamic, 128) reduction(max : max_acc2)
  for (long i = 0; i < n; ++i) {
    const auto a = static_cast<std::size_t>(i);
    if (list.begin(a) == list.end(a)) continue;  // no wall within reach: dv/dt unchanged
    Vec<D> acc = Vec<D>::Zero();
    for (std::uint32_t q = list.begin(a), e = list.end(a); q < e; ++q) acc += force(a, list.at(a, q));
    f.dvdt[a] += acc;
    max_acc2 = std::max(max_acc2, f.dvdt[a].squaredNorm());
  }
  s.max_accel = std::sqrt(max_acc2);
}

}  // namespace sph
