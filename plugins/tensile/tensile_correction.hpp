#pragma once
// Tensile correction of Monaghan (2000), SEED-SUMMARY (5.20-5.22): an extra term in the
// momentum equation,
//   dv_a/dt += -sum_b m_b R_ab f_ab^n grad_a W_ab,  f_ab = W(r_ab) / W(dp),  n = 4,
//   R_ab = R_a + R_b,  R_a = eps_neg |P_a| / rho_a^2 if P_a < 0, else eps_pos P_a / rho_a^2,
// with dp the initial nearest-particle spacing (dx on a cubic lattice, dx / sqrt 2 on a
// 2D bcc one), eps_neg = 0.2 and eps_pos = 0.01 (Monaghan's fluid values, as SPHysics).
// It adds a short-range repulsion that grows where particles come closer than dp, which
// stops them clumping in pairs under tension. R_a comes from p / rho^2, which every
// particle carries: no extra array. Antisymmetric in a, b: momentum is conserved.
#include <variant>

namespace sph {

struct NoTensile {
  static constexpr bool kActive = false;
};

struct MonaghanTensile {
  static constexpr bool kActive = true;
  double dp = 0;          // m
  double eps_neg = 0.2;   // for negative pressure
  double eps_pos = 0.01;  // for positive pressure
  long n = 4;

  double r_of(double p_rho2) const { return p_rho2 < 0.0 ? -eps_neg * p_rho2 : eps_pos * p_rho2; }
  // (W(r) / W(dp))^n given W(r) and 1 / W(dp).
  double f_n(double w, double inv_wdp) const {
    const double x = w * inv_wdp;
    if (n == 4) {
      const double x2 = x * x;
      return x2 * x2;
    }
    double out = 1;
    for (long i = 0; i < n; ++i) out *= x;
    return out;
  }
};

using TensileCorrection = std::variant<NoTensile, MonaghanTensile>;

}  // namespace sph
