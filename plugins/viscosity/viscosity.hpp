#pragma once
// The viscosity slot: a closed set of per-pair models, visited once per pair loop.
// Each provides pi(v_ab . r_ab, mu_ab, c_mean, 1/rho_mean), the term Pi_ab that joins
// the pressure term of the momentum equation (SEED-SUMMARY 4.1).
#include <variant>

#include "plugins/viscosity/artificial.hpp"
#include "plugins/viscosity/none.hpp"

namespace sph {

using Viscosity = std::variant<NoViscosity, ArtificialViscosity>;

}  // namespace sph
