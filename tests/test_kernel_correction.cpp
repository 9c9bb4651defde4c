// The kernel gradient correction matrix L_a (SEED-SUMMARY 5.12-5.18) on a perturbed block
// with free surfaces all round, every check in 2D (20 x 12 and 16 x 10 blocks) and in 3D
// (10 x 8 x 6 and 8 x 7 x 6 blocks):
// - in the difference form sum_b V_b (f_b - f_a) L_a grad W_ab it gives the exact
//   gradient of a linear field (in 3D one varying along all three axes), at the free
//   surface as in the interior, where the uncorrected sum is off by tens of percent at the
//   surface;
// - the renormalised density gradient of delta-SPH (Antuono et al. 2010) is therefore
//   exact for a linear density field;
// - a particle with a single neighbour (singular sum) falls back to L = I, counted.
// The tests are templates over the dimension (TEST_CASE_TEMPLATE, D2 and D3).
#include <array>
#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "core/physics/kernel_correction.hpp"
#include "plugins/kernels/kernel.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

constexpr double kDx = 0.02, kH = 1.3 * kDx, kRho0 = 1000.0;

template <int D>
constexpr double volume() {
  return D == 2 ? kDx * kDx : kDx * kDx * kDx;
}

// n[0] x ... x n[D-1] particles, the first axis fastest, positions +-0.15 dx, masses and
// densities +-5%.
template <int D>
State<D> block(const std::array<std::size_t, D>& n) {
  State<D> s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.15, 0.15), mass(0.95, 1.05);
  std::size_t total = 1;
  for (std::size_t m : n) total *= m;
  s.fluid.resize(total);
  Vec<D> hi;
  for (int d = 0; d < D; ++d) hi[d] = 0.1 + kDx * static_cast<double>(n[d]);
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t rest = k;
    for (int d = 0; d < D; ++d) {
      s.fluid.r[k][d] = (static_cast<double>(rest % n[d]) + u(rng)) * kDx;
      rest /= n[d];
    }
    s.fluid.m[k] = kRho0 * volume<D>() * mass(rng);
    s.fluid.rho[k] = kRho0 * mass(rng);
  }
  s.h = kH;
  s.rho0 = kRho0;
  test::sort_and_list(s, 2 * kH, Vec<D>::Constant(-0.1), hi);
  return s;
}

// The block's particles per axis in dimension D.
template <int D>
std::array<std::size_t, D> sizes(const std::array<std::size_t, 2>& n2, const std::array<std::size_t, 3>& n3) {
  if constexpr (D == 2)
    return n2;
  else
    return n3;
}

// The gradient of the linear test fields: every component non-zero.
template <int D>
Vec<D> gradient(double gx, double gy, double gz) {
  if constexpr (D == 2)
    return {gx, gz};
  else
    return {gx, gy, gz};
}

}  // namespace

TEST_CASE_TEMPLATE("kernel gradient correction: exact gradient of a linear field at a free surface", T, D2, D3) {
  constexpr int D = T::value;
  const auto n = sizes<D>({20, 12}, {10, 8, 6});
  State<D> s = block<D>(n);
  const WendlandQuintic<D> k(kH);
  std::vector<Mat<D>> L;
  CHECK(correction_matrices<D>(s, k, false, 1e-3, L) == 0);
  const Vec<D> G = gradient<D>(3.0, 1.5, -2.0);  // f = 5 + G . x
  auto f = [&](const Vec<D>& x) { return 5.0 + G.dot(x); };
  const double top = static_cast<double>(n[D - 1] - 1) * kDx;
  double worst_corrected = 0, worst_plain_surface = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    Vec<D> plain = Vec<D>::Zero();
    for (std::uint32_t q = s.fluid_fluid.begin(i); q < s.fluid_fluid.end(i); ++q) {
      const std::uint32_t j = s.fluid_fluid.at(i, q);
      const Vec<D> dr = s.fluid.r[i] - s.fluid.r[j];
      if (dr.squaredNorm() == 0.0 || dr.squaredNorm() >= k.support2) continue;
      plain += (s.fluid.m[j] / s.fluid.rho[j] * (f(s.fluid.r[j]) - f(s.fluid.r[i])) * k.grad_factor(dr.norm())) * dr;
    }
    const Vec<D> corrected = L[i] * plain;
    worst_corrected = std::max(worst_corrected, (corrected - G).norm() / G.norm());
    if (s.fluid.r[i][D - 1] > top - 0.5 * kDx)  // top layer: half a support of neighbours
      worst_plain_surface = std::max(worst_plain_surface, (plain - G).norm() / G.norm());
  }
  MESSAGE(D, "D relative gradient error: corrected ", worst_corrected, " anywhere; uncorrected ", worst_plain_surface,
          " at the free surface");
  // Exact up to round-off: L_a inverts the very moment matrix the plain sum carries.
  CHECK(worst_corrected < 1e-12);
  CHECK(worst_plain_surface > 0.2);
}

TEST_CASE_TEMPLATE("renormalised density gradient of delta-SPH is exact for a linear density", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(sizes<D>({16, 10}, {8, 7, 6}));
  const Vec<D> G = gradient<D>(40.0, 120.0, -250.0);  // kg/m^4
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.rho[i] = kRho0 + G.dot(s.fluid.r[i]);
  const WendlandQuintic<D> k(kH);
  std::vector<Mat<D>> L;
  CHECK(correction_matrices<D>(s, k, false, 1e-3, L) == 0);
  VecArray<D> grad;
  renormalised_density_gradient<D>(s, k, L, grad);
  double worst = 0;
  for (const auto& g : grad) worst = std::max(worst, (g - G).norm() / G.norm());
  CHECK(worst < 1e-12);
}

TEST_CASE_TEMPLATE("a particle with one neighbour falls back to L = I", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s;
  s.fluid.resize(2);
  s.fluid.r[1][0] = kDx;
  for (std::size_t i = 0; i < 2; ++i) {
    s.fluid.m[i] = kRho0 * volume<D>();
    s.fluid.rho[i] = kRho0;
  }
  test::sort_and_list(s, 2 * kH, Vec<D>::Constant(-0.1), Vec<D>::Constant(0.1));
  std::vector<Mat<D>> L;
  CHECK(correction_matrices<D>(s, WendlandQuintic<D>(kH), false, 1e-3, L) == 2);
  CHECK(L[0] == Mat<D>::Identity());
  CHECK(L[0].allFinite());
}
