#pragma once
// Cubic spline (Monaghan & Lattanzio 1985), SEED-SUMMARY kernel table:
//   W = alpha_D (1 - 3/2 q^2 + 3/4 q^3)   for q < 1,
//   W = alpha_D 1/4 (2 - q)^3             for 1 <= q < 2,
//   alpha_D = 2/(3h) (1D), 10/(7 pi h^2) (2D), 1/(pi h^3) (3D).
// grad_a W_ab = F r_ab, F = alpha_D (-3 + 9/4 q) / h^2 (q < 1), -3/4 alpha_D (2 - q)^2 / (q h^2).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace sph {

template <int D>
struct CubicSplineKernel {
  static constexpr const char* kName = "cubic_spline";
  double h = 0, inv_h = 0, norm = 0, support = 0, support2 = 0;

  static constexpr double alpha_unit() {
    if constexpr (D == 1)
      return 2.0 / 3.0;
    else if constexpr (D == 2)
      return 10.0 / (7.0 * std::numbers::pi);
    else
      return 1.0 / std::numbers::pi;
  }

  CubicSplineKernel() : CubicSplineKernel(1.0) {}
  explicit CubicSplineKernel(double h_) : h(h_), inv_h(1.0 / h_), support(2.0 * h_), support2(4.0 * h_ * h_) {
    norm = alpha_unit() * std::pow(inv_h, D);
  }

  double w(double r) const {
    const double q = r * inv_h;
    const double t = std::max(0.0, 2.0 - q);
    return q < 1.0 ? norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q) : norm * 0.25 * t * t * t;
  }
  double grad_factor(double r) const {
    const double q = r * inv_h;
    const double t = std::max(0.0, 2.0 - q);
    const double outer = -0.75 * norm * t * t / std::max(q, 1.0) * inv_h * inv_h;
    return q < 1.0 ? norm * (-3.0 + 2.25 * q) * inv_h * inv_h : outer;
  }
};

}  // namespace sph
