#pragma once
// Monaghan (1992) artificial viscosity, SEED-SUMMARY (5.3):
//   Pi_ab = (-alpha c_ab mu_ab + beta mu_ab^2) / rho_ab  if v_ab . r_ab < 0, else 0,
//   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2), eta^2 = 0.01 h^2,
// with c_ab, rho_ab the pair means. Its acceleration on a: -m_b Pi_ab grad_a W_ab.
// alpha, beta dimensionless; h in m.
#include "core/particles/particle_set.hpp"

namespace sph {

struct ArtificialViscosity {
  static constexpr const char* kName = "artificial";
  static constexpr bool kPi = true, kLaminar = false, kSps = false;  // see viscosity.hpp
  double alpha = 0.3, beta = 0.0, h = 0, eta2 = 0;

  // Pi_ab given v_ab . r_ab, mu_ab (computed once per pair by the loop, which also
  // needs it for the time step), the pair mean of c and the inverse pair mean of rho.
  double pi(double vr, double mu, double c_mean, double inv_rho_mean) const {
    const double pi = (-alpha * c_mean * mu + beta * mu * mu) * inv_rho_mean;
    return vr < 0.0 ? pi : 0.0;  // a select, not a branch: the pair loop vectorises
  }
};

}  // namespace sph
