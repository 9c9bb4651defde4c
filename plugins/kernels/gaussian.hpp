#pragma once
// Gaussian kernel truncated at q = 2 as SPHysics does, and renormalised for the
// truncation (SPHysics keeps the untruncated constant, which integrates to 0.995 in 2D):
//   W = alpha_D exp(-q^2), q = r/h < 2,
//   alpha_1 = 1 / (sqrt(pi) erf(2) h),  alpha_2 = 1 / (pi (1 - e^-4) h^2),
//   alpha_3 = 1 / ((pi^(3/2) erf(2) - 4 pi e^-4) h^3)
// (SEED-SUMMARY kernel table, with the thesis' 3D typo corrected). grad_a W_ab = F r_ab,
// F = -2 W / h^2. W jumps by alpha_D e^-4 at q = 2 (1.8% of its peak), as in SPHysics.
#include <cmath>
#include <numbers>

namespace sph {

template <int D>
struct GaussianKernel {
  static constexpr const char* kName = "gaussian";
  double h = 0, inv_h = 0, norm = 0, support = 0, support2 = 0;

  static double alpha_unit() {
    const double pi = std::numbers::pi, e4 = std::exp(-4.0), erf2 = std::erf(2.0);
    if constexpr (D == 1)
      return 1.0 / (std::sqrt(pi) * erf2);
    else if constexpr (D == 2)
      return 1.0 / (pi * (1.0 - e4));
    else
      return 1.0 / (std::pow(pi, 1.5) * erf2 - 4.0 * pi * e4);
  }

  GaussianKernel() : GaussianKernel(1.0) {}
  explicit GaussianKernel(double h_) : h(h_), inv_h(1.0 / h_), support(2.0 * h_), support2(4.0 * h_ * h_) {
    norm = alpha_unit() * std::pow(inv_h, D);
  }

  double w(double r) const {
    const double q = r * inv_h;
    return q >= 2.0 ? 0.0 : norm * std::exp(-q * q);
  }
  double grad_factor(double r) const {
    const double q = r * inv_h;
    return q >= 2.0 ? 0.0 : -2.0 * norm * std::exp(-q * q) * inv_h * inv_h;
  }
};

}  // namespace sph
