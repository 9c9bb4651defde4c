#pragma once
// Water-level gauges (measurements.gauges): the depth of fluid above a foot point, read
// as the fluid volume per unit area on the vertical line through it,
//   h = sum_b V_b W_line(s_b),  W_line(s) = integral of W(sqrt(s^2 + z^2)) dz over the line,
// s_b the particle's horizontal distance from the line, V_b = m_b / rho_b. W_line is the
// kernel projected onto the plane across the line (it integrates to 1 over that plane),
// so a lattice of N layers dx apart reads N dx, a still tank its depth, and a thin sheet
// of one layer about dx: unlike a search for the surface (where a kernel sum falls to
// 1/2), a film thinner than the kernel support still reads wet. Only fluid above the foot
// counts. A resistance wave gauge measures the same wetted length.
#include <array>
#include <cmath>
#include <vector>

#include "core/particles/particle_set.hpp"

namespace sph {

// W_line(s) by 16-point Gauss-Legendre quadrature over z in [0, a], a = sqrt(R^2 - s^2),
// doubled (the kernel is even in z); 0 beyond the support R.
template <class Kernel>
double line_kernel(const Kernel& k, double s) {
  static constexpr std::array<double, 8> x{0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                           0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                           0.9445750230732326, 0.9894009349916499};
  static constexpr std::array<double, 8> w{0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                           0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                           0.0622535239386479, 0.0271524594117541};
  const double a2 = k.support * k.support - s * s;
  if (a2 <= 0) return 0;
  const double half = 0.5 * std::sqrt(a2);  // [0, a] mapped from [-1, 1]
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (double sign : {-1.0, 1.0}) {
      const double z = half * (1.0 + sign * x[i]);
      sum += w[i] * k.w(std::sqrt(s * s + z * z));
    }
  return 2.0 * half * sum;
}

// The level at a gauge whose foot is `foot` (m), over the first n particles of the fluid
// set f (the owned ones: no periodic halo copy counted twice); up = D - 1.
template <int D, class Kernel>
double water_level(const ParticleSet<D>& f, std::size_t n, const Kernel& k, const Vec<D>& foot) {
  constexpr int up = D - 1;
  double h = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(f.r[j][up] >= foot[up])) continue;
    double s2 = 0;
    for (int d = 0; d < up; ++d) s2 += (f.r[j][d] - foot[d]) * (f.r[j][d] - foot[d]);
    if (s2 >= k.support2) continue;
    h += f.m[j] / f.rho[j] * line_kernel(k, std::sqrt(s2));
  }
  return h;
}

}  // namespace sph
