// The Wendland C2 kernel (plugins/kernels/wendland_quintic.hpp) in 1D, 2D and 3D:
// normalisation, the gradient against W, oddness of grad W, and lattice sums.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <variant>

#include <doctest/doctest.h>

#include "core/particles/particle_set.hpp"
#include "plugins/kernels/kernel.hpp"
#include "plugins/kernels/wendland_quintic.hpp"

using namespace sph;

namespace {

// Measure of the sphere of radius r in D dimensions: 2, 2 pi r, 4 pi r^2.
template <int D>
double surface(double r) {
  if constexpr (D == 1)
    return 2.0;
  else if constexpr (D == 2)
    return 2.0 * std::numbers::pi * r;
  else
    return 4.0 * std::numbers::pi * r * r;
}

// Composite 5-point Gauss-Legendre quadrature of f over [a, b] with `panels` panels.
template <class F>
double gauss_legendre(F&& f, double a, double b, int panels) {
  static constexpr std::array<double, 5> x{0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                           0.9061798459386640};
  static constexpr std::array<double, 5> w{0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                           0.2369268850561891, 0.2369268850561891};
  const double step = (b - a) / panels;
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * step, half = 0.5 * step;
    for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * half * f(mid + half * x[i]);
  }
  return sum;
}

template <int D>
double integral_of_w(const WendlandQuintic<D>& k) {
  return gauss_legendre([&](double r) { return k.w(r) * surface<D>(r); }, 0.0, k.support, 200);
}

// Every lattice point a + dx*k within `reach` of the lattice point a (a included).
template <int D>
VecArray<D> lattice_around(const Vec<D>& a, double dx, double reach) {
  VecArray<D> out;
  const int n = static_cast<int>(std::ceil(reach / dx)) + 1;
  std::array<int, 3> k{0, 0, 0};
  const int nz = D > 2 ? n : 0, ny = D > 1 ? n : 0;
  for (k[2] = -nz; k[2] <= nz; ++k[2])
    for (k[1] = -ny; k[1] <= ny; ++k[1])
      for (k[0] = -n; k[0] <= n; ++k[0]) {
        Vec<D> p = a;
        for (int d = 0; d < D; ++d) p[d] += dx * k[d];
        out.push_back(p);
      }
  return out;
}

template <int D>
Vec<D> grad(const WendlandQuintic<D>& k, const Vec<D>& r) {
  return k.grad_factor(r.norm()) * r;
}

}  // namespace

TEST_CASE_TEMPLATE("Wendland kernel integrates to one over its support", T, std::integral_constant<int, 1>,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  for (double h : {1.0, 0.039, 2.5}) {
    CAPTURE(D);
    CAPTURE(h);
    const WendlandQuintic<D> k(h);
    CHECK(k.support == doctest::Approx(2.0 * h));
    CHECK(k.support2 == doctest::Approx(4.0 * h * h));
    CHECK(std::abs(integral_of_w(k) - 1.0) < 1e-6);
    // Compact support: zero at and beyond 2h, positive and decreasing inside.
    CHECK(k.w(2.0 * h) == 0.0);
    CHECK(k.w(3.0 * h) == 0.0);
    CHECK(k.grad_factor(2.0 * h) == 0.0);
    CHECK(k.w(0.0) == doctest::Approx(WendlandQuintic<D>::alpha_unit() / std::pow(h, D)));
    double prev = k.w(0.0);
    for (int i = 1; i < 100; ++i) {
      const double wi = k.w(0.02 * i * h);
      CHECK(wi > 0.0);
      CHECK(wi < prev);
      prev = wi;
    }
  }
}

TEST_CASE_TEMPLATE("Wendland grad_factor is (dW/dr) / r", T, std::integral_constant<int, 1>,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  const double h = 0.039;
  const WendlandQuintic<D> k(h);
  const double eps = 1e-6 * h;
  double max_rel = 0;
  double scale = 0;  // largest |dW/dr| seen, for the error near r = 0 and r = 2h
  for (int i = 1; i < 400; ++i) {
    const double r = 2.0 * h * i / 400.0;
    scale = std::max(scale, std::abs(k.grad_factor(r) * r));
  }
  for (int i = 1; i < 400; ++i) {
    const double r = 2.0 * h * i / 400.0;
    const double fd = (k.w(r + eps) - k.w(r - eps)) / (2.0 * eps);
    const double an = k.grad_factor(r) * r;
    CAPTURE(r);
    CHECK(an < 0.0);  // W decreases on (0, 2h)
    max_rel = std::max(max_rel, std::abs(fd - an) / scale);
  }
  CHECK(max_rel < 1e-6);
  // F stays finite at r = 0 and equals the analytic limit -5 alpha / h^2.
  CHECK(k.grad_factor(0.0) == doctest::Approx(-5.0 * k.norm / (h * h)));
}

TEST_CASE_TEMPLATE("Wendland gradient is odd: grad W(-x) = -grad W(x)", T, std::integral_constant<int, 1>,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  const WendlandQuintic<D> k(0.039);
  for (int i = 0; i < 50; ++i) {
    Vec<D> x;
    for (int d = 0; d < D; ++d) x[d] = 0.07 * std::sin(1.3 * i + 2.1 * d + 0.4);  // |x| up to ~2h and beyond
    const Vec<D> g = grad(k, x), gm = grad(k, Vec<D>(-x));
    CAPTURE(i);
    CHECK((g + gm).norm() <= 1e-14 * (1.0 + g.norm()));
    // W decreases outwards, so grad W points back towards the neighbour: against x.
    if (x.norm() < k.support && x.norm() > 0) CHECK(g.dot(x) < 0.0);
  }
}

TEST_CASE_TEMPLATE("Sum of grad W over a regular lattice vanishes at an interior particle", T,
                   std::integral_constant<int, 1>, std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  const double dx = 0.03, h = 1.3011 * dx;
  const WendlandQuintic<D> k(h);
  Vec<D> a;
  for (int d = 0; d < D; ++d) a[d] = 0.37 + 0.11 * d;
  const auto pts = lattice_around<D>(a, dx, k.support);
  Vec<D> sum = Vec<D>::Zero();
  double mag = 0;
  int inside = 0;
  for (const auto& b : pts) {
    const Vec<D> r = a - b;
    const Vec<D> g = grad(k, r);
    sum += g;
    mag += g.norm();
    if (r.norm() < k.support && r.norm() > 0) ++inside;
  }
  CAPTURE(D);
  REQUIRE(inside > 0);
  REQUIRE(mag > 0);
  CHECK(sum.norm() <= 1e-10 * mag);
  // Off-lattice (a point between particles) the sum is not zero: the check above sees a real cancellation.
  Vec<D> off = a;
  off[0] += 0.3 * dx;
  Vec<D> sum_off = Vec<D>::Zero();
  for (const auto& b : pts) sum_off += grad(k, Vec<D>(off - b));
  CHECK(sum_off.norm() > 1e-3 * mag);
}

TEST_CASE("Shepard sum of V W on a fine 2D lattice is close to one (h/dx = 1.3)") {
  // At h/dx = 1.3 the square-lattice sum at a particle is 1.01047 (computed independently,
  // by summing the closed form in Python): 1.05%, not quite within 1%. It tends to one as
  // h/dx grows, and between particles it falls just below one.
  const double dx = 0.01, vol = dx * dx;
  struct Case {
    double h_over_dx, ox, oy, expected, tol;
  };
  for (const Case& c : {Case{1.3, 0.0, 0.0, 1.010473152107087, 0.011}, Case{1.3, 0.5, 0.25, 0.9959722396138153, 0.01},
                        Case{1.5, 0.0, 0.0, 1.0051423407773563, 0.006}, Case{2.0, 0.0, 0.0, 1.0012057963402385, 0.002},
                        Case{2.0, 0.5, 0.25, 0.9995396523055408, 0.002}}) {
    const WendlandQuintic<2> k(c.h_over_dx * dx);
    const Vec<2> centre(0.5, 0.5);
    const Vec<2> a = centre + Vec<2>(c.ox * dx, c.oy * dx);
    double sum = 0;
    for (const auto& b : lattice_around<2>(centre, dx, k.support + dx)) sum += vol * k.w((a - b).norm());
    CAPTURE(c.h_over_dx);
    CAPTURE(c.ox);
    CHECK(std::abs(sum - 1.0) < c.tol);
    CHECK(sum == doctest::Approx(c.expected).epsilon(1e-10));
  }
}

TEST_CASE_TEMPLATE("Shepard sum on a cubic lattice in every dimension (h/dx = 1.3)", T, std::integral_constant<int, 1>,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  const double dx = 0.02, h = 1.3 * dx, vol = std::pow(dx, D);
  const WendlandQuintic<D> k(h);
  Vec<D> a = Vec<D>::Constant(1.0);
  double sum = 0;
  for (const auto& b : lattice_around<D>(a, dx, k.support)) sum += vol * k.w((a - b).norm());
  // Reference sums computed independently (Python, closed form of W).
  const double expected = D == 1 ? 1.010318100426182 : (D == 2 ? 1.010473152107087 : 1.0095007837848005);
  CAPTURE(D);
  CHECK(std::abs(sum - 1.0) < 0.011);
  CHECK(sum == doctest::Approx(expected).epsilon(1e-10));
}

TEST_CASE_TEMPLATE("Kernel<D> variant dispatches to the Wendland kernel", T, std::integral_constant<int, 1>,
                   std::integral_constant<int, 2>, std::integral_constant<int, 3>) {
  constexpr int D = T::value;
  const double h = 0.039;
  const Kernel<D> kv{WendlandQuintic<D>(h)};
  const WendlandQuintic<D> direct(h);
  CHECK(kernel_support<D>(kv) == doctest::Approx(2.0 * h));
  const double integral = integral_of_w(std::get<WendlandQuintic<D>>(kv));
  CHECK(std::abs(integral - 1.0) < 1e-6);
  for (double r : {0.0, 0.3 * h, h, 1.7 * h, 2.0 * h, 2.2 * h}) {
    const double wv = std::visit([&](const auto& k) { return k.w(r); }, kv);
    const double fv = std::visit([&](const auto& k) { return k.grad_factor(r); }, kv);
    CHECK(wv == direct.w(r));
    CHECK(fv == direct.grad_factor(r));
  }
  const char* name = std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kName; }, kv);
  CHECK(std::string(name) == "wendland");
}
