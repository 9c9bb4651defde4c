#pragma once
// Dynamic boundary particles (DBC), Dalrymple & Knio (2001), as in SPHysics and
// DualSPHysics: wall particles sit on the lattice (two staggered layers in SPHysics'
// Case1), take part in every fluid pair loop with their own density and pressure, and
// evolve their density by the continuity equation (4.4) with the equation of state;
// their positions are fixed. With `clamp_density_to_rho0`, wall density is kept
// >= rho0 after every update so walls never pull fluid in (both codes do this).
// SPHysics integrates wall density only every `density_every` steps (Case1: 15); in
// the steps between, the walls keep their density.
#include <algorithm>

#include "core/physics/slots.hpp"

namespace sph {

template <int D>
class DynamicBoundary final : public BoundaryModel<D> {
 public:
  DynamicBoundary(bool clamp, long density_every) : clamp_(clamp), every_(density_every) {}
  bool walls_evolve_density(const State<D>& s) const override { return (s.step + 1) % every_ == 0; }
  bool walls_may_evolve_density() const override { return true; }
  void after_update(State<D>& s, const Kernel<D>&) const override {
    if (!clamp_) return;
    for (double& rho : s.walls.rho) rho = std::max(rho, s.rho0);
  }

 private:
  bool clamp_;
  long every_;
};

}  // namespace sph
