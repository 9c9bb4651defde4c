#pragma once
// Quadratic kernel (Johnson et al. 1996), SEED-SUMMARY kernel table:
//   W = alpha_D (3/16 q^2 - 3/4 q + 3/4), q = r/h in [0, 2],
//   alpha_D = 1/h (1D; the thesis prints 3/(4h)), 2/(pi h^2) (2D), 5/(4 pi h^3) (3D).
// grad_a W_ab = F r_ab, F = alpha_D (3/8 - 3/(4q)) / h^2: the kernel has a cusp at
// r = 0, where the pair loops skip the self term.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace sph {

template <int D>
struct QuadraticKernel {
  static constexpr const char* kName = "quadratic";
  double h = 0, inv_h = 0, norm = 0, support = 0, support2 = 0;

  static constexpr double alpha_unit() {
    if constexpr (D == 1)
      return 1.0;
    else if constexpr (D == 2)
      return 2.0 / std::numbers::pi;
    else
      return 5.0 / (4.0 * std::numbers::pi);
  }

  QuadraticKernel() : QuadraticKernel(1.0) {}
  explicit QuadraticKernel(double h_) : h(h_), inv_h(1.0 / h_), support(2.0 * h_), support2(4.0 * h_ * h_) {
    norm = alpha_unit() * std::pow(inv_h, D);
  }

  double w(double r) const {
    const double q = r * inv_h;
    return q >= 2.0 ? 0.0 : norm * (0.1875 * q * q - 0.75 * q + 0.75);
  }
  double grad_factor(double r) const {
    const double q = r * inv_h;
    const double f = norm * (0.375 - 0.75 / std::max(q, 1e-300)) * inv_h * inv_h;
    return q >= 2.0 || q <= 0.0 ? 0.0 : f;
  }
};

}  // namespace sph
