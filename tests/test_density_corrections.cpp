// The density filters and density-diffusion terms against their mathematics, on a
// perturbed lattice (a block of fluid with free surfaces all round), every check in 2D (a
// 30 x 20 block) and in 3D (a 12 x 10 x 8 block):
// - Shepard reproduces a constant density exactly, whatever the masses;
// - MLS reproduces a linear density field (in 3D varying along all three axes) to
//   round-off, in the interior and at the free surface, and survives particles with only
//   two neighbours (Shepard fallback, no NaN);
// - summation density gives rho0 on the initial lattice (the lattice kernel sum S
//   normalises it), follows a uniform compression, and at a free surface is clamped to
//   rho0 or left below it as asked;
// - diffusion terms conserve mass (sum_a V_a D_a = 0), smooth a perturbation, and
//   Fourtakas leaves a hydrostatic column (density varying along the last, vertical axis)
//   alone where Molteni diffuses it.
// The tests are templates over the dimension (TEST_CASE_TEMPLATE, D2 and D3).
#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "core/physics/rhs.hpp"
#include "plugins/density/density_model.hpp"
#include "plugins/filters/mls.hpp"
#include "plugins/filters/shepard.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

constexpr double kDx = 0.02, kH = 1.3 * kDx, kRho0 = 1000.0, kC0 = 20.0;

// Particles per axis of the block: 30 x 20 in 2D, 12 x 10 x 8 in 3D (the last axis vertical).
template <int D>
Vec<D> shape() {
  if constexpr (D == 2)
    return {30, 20};
  else
    return {12, 10, 8};
}

template <int D>
constexpr double volume() {
  return D == 2 ? kDx * kDx : kDx * kDx * kDx;
}

// A perturbed lattice of shape<D>() fluid particles (no walls), positions +-jitter dx,
// masses +-5% where jittered.
template <int D>
State<D> block(double jitter, unsigned seed = 7) {
  State<D> s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter), mass(0.95, 1.05);
  const Vec<D> n = shape<D>();
  Vec<D> site = Vec<D>::Zero();
  for (;;) {
    s.fluid.resize(s.fluid.size() + 1);
    const std::size_t k = s.fluid.size() - 1;
    for (int d = 0; d < D; ++d) s.fluid.r[k][d] = (site[d] + u(rng)) * kDx;
    s.fluid.rho[k] = kRho0;
    s.fluid.m[k] = kRho0 * volume<D>() * (jitter > 0 ? mass(rng) : 1.0);
    s.fluid.id[k] = static_cast<std::uint32_t>(k);
    int d = D - 1;  // the next site, the last axis fastest
    while (d >= 0 && ++site[d] == n[d]) site[d--] = 0;
    if (d < 0) break;
  }
  s.h = kH;
  s.rho0 = kRho0;
  s.c0 = kC0;
  s.gravity = Vec<D>::Zero();
  s.gravity[D - 1] = -9.81;
  return s;
}

// Whether lattice position x (spacing `spacing`) lies more than `margin` sites inside the
// block on every axis.
template <int D>
bool inner(const Vec<D>& x, double margin, double spacing = kDx) {
  const Vec<D> n = shape<D>();
  for (int d = 0; d < D; ++d)
    if (x[d] < margin * spacing - 1e-9 || x[d] > (n[d] - 1 - margin) * spacing + 1e-9) return false;
  return true;
}

}  // namespace

TEST_CASE_TEMPLATE("Shepard reproduces a constant density exactly", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(0.2);
  const Kernel<D> k{WendlandQuintic<D>(kH)};
  test::sort_and_list(s, kernel_support(k));
  ShepardFilter<D>(30, false).apply(s, k);
  double worst = 0;
  for (double rho : s.fluid.rho) worst = std::max(worst, std::abs(rho - kRho0));
  CHECK(worst < 1e-10 * kRho0);
}

TEST_CASE_TEMPLATE("MLS reproduces a linear density field, interior and free surface", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(0.2);
  const Kernel<D> k{WendlandQuintic<D>(kH)};
  test::sort_and_list(s, kernel_support(k));
  // 2D: 1 + 0.3 x - 0.2 z; 3D: 1 + 0.3 x + 0.15 y - 0.2 z.
  Vec<D> G;
  if constexpr (D == 2)
    G = Vec<D>(0.3, -0.2);
  else
    G = Vec<D>(0.3, 0.15, -0.2);
  auto field = [&](const Vec<D>& x) { return kRho0 * (1.0 + G.dot(x)); };
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.rho[i] = field(s.fluid.r[i]);
  MlsFilter<D> mls(30, 1e-4, false);
  mls.apply(s, k);
  double worst = 0, worst_edge = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double err = std::abs(s.fluid.rho[i] - field(s.fluid.r[i]));
    const bool edge = !inner<D>(s.fluid.r[i], 2);  // within 2 dx of a free surface
    (edge ? worst_edge : worst) = std::max(edge ? worst_edge : worst, err);
  }
  CHECK(mls.fallbacks() == 0);
  CHECK(worst < 1e-9 * kRho0);
  CHECK(worst_edge < 1e-9 * kRho0);
  // Shepard does not: at the free surface it is first order only.
  State<D> s2 = block<D>(0.2);
  test::sort_and_list(s2, kernel_support(k));
  for (std::size_t i = 0; i < s2.fluid.size(); ++i) s2.fluid.rho[i] = field(s2.fluid.r[i]);
  ShepardFilter<D>(30, false).apply(s2, k);
  double shepard_edge = 0;
  for (std::size_t i = 0; i < s2.fluid.size(); ++i)
    shepard_edge = std::max(shepard_edge, std::abs(s2.fluid.rho[i] - field(s2.fluid.r[i])));
  MESSAGE(D << "D linear field: MLS error " << worst << " (interior), " << worst_edge << " (edge); Shepard "
            << shepard_edge << " kg/m^3");
  CHECK(shepard_edge > 1e3 * worst_edge);
}

TEST_CASE_TEMPLATE("MLS survives a particle with only two neighbours", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s;
  s.fluid.resize(3);
  for (int i = 0; i < 3; ++i) {
    s.fluid.r[i] = Vec<D>::Zero();
    s.fluid.r[i][0] = i * kDx;  // a line: the MLS matrix is singular
    s.fluid.rho[i] = kRho0 + i;
    s.fluid.m[i] = kRho0 * volume<D>();
  }
  const Kernel<D> k{WendlandQuintic<D>(kH)};
  test::sort_and_list(s, kernel_support(k));
  MlsFilter<D> mls(30, 1e-4, false);
  mls.apply(s, k);
  CHECK(mls.fallbacks() == 3);
  for (double rho : s.fluid.rho) {
    CHECK(std::isfinite(rho));
    CHECK(rho > kRho0 - 1);
    CHECK(rho < kRho0 + 3);
  }
}

TEST_CASE_TEMPLATE("density diffusion: conserves mass, smooths, and Fourtakas keeps hydrostatics", T, D2, D3) {
  constexpr int D = T::value;
  const Kernel<D> k{WendlandQuintic<D>(kH)};
  const double support = kernel_support(k);
  const double coef = 2.0 * 0.1 * kH * kC0;
  auto diffusion_rate = [&](State<D>& s, const DensityDiffusion& d) {
    compute_rhs<D>(s, k, Viscosity{NoViscosity{}}, DensityDiffusion{NoDiffusion{}}, TensileCorrection{NoTensile{}},
                   XsphSettings{}, false);
    const std::vector<double> base = s.fluid.drhodt;
    compute_rhs<D>(s, k, Viscosity{NoViscosity{}}, d, TensileCorrection{NoTensile{}}, XsphSettings{}, false);
    std::vector<double> out(base.size());
    for (std::size_t i = 0; i < base.size(); ++i) out[i] = s.fluid.drhodt[i] - base[i];
    return out;
  };
  // A bump of density in a quiet block: mass conserved, the bump flattens.
  State<D> s = block<D>(0.15);
  test::sort_and_list(s, support);
  const Vec<D> centre = 0.5 * (shape<D>() - Vec<D>::Ones()) * kDx;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const Vec<D> d = s.fluid.r[i] - centre;
    s.fluid.rho[i] = kRho0 * (1.0 + 0.01 * std::exp(-d.squaredNorm() / (4 * kDx * kDx)));
  }
  const double g_c02 = kRho0 * 9.81 / (kC0 * kC0);
  for (const DensityDiffusion& d :
       {DensityDiffusion{MolteniDiffusion{coef}}, DensityDiffusion{FourtakasDiffusion{coef, g_c02}}}) {
    const auto D_rate = diffusion_rate(s, d);
    double mass_rate = 0, scale = 0, at_peak = 0, peak_rho = 0;
    for (std::size_t i = 0; i < D_rate.size(); ++i) {
      mass_rate += s.fluid.m[i] / s.fluid.rho[i] * D_rate[i];
      scale += std::abs(s.fluid.m[i] / s.fluid.rho[i] * D_rate[i]);
      if (s.fluid.rho[i] > peak_rho) {
        peak_rho = s.fluid.rho[i];
        at_peak = D_rate[i];
      }
    }
    CHECK(scale > 0);
    CHECK(std::abs(mass_rate) < 1e-12 * scale);
    CHECK(at_peak < 0);  // the densest particle loses density
  }
  // A hydrostatic column (linear density, rho0 g (H - z) / c0^2 above rho0, z the last
  // axis): every pair's Fourtakas bracket vanishes, so no particle is diffused; Molteni
  // diffuses the column where the kernel is cut by the free surface.
  State<D> hs = block<D>(0.0);
  test::sort_and_list(hs, support);
  for (std::size_t i = 0; i < hs.fluid.size(); ++i) hs.fluid.rho[i] = kRho0 + g_c02 * (0.4 - hs.fluid.r[i][D - 1]);
  const auto Dm = diffusion_rate(hs, DensityDiffusion{MolteniDiffusion{coef}});
  const auto Df = diffusion_rate(hs, DensityDiffusion{FourtakasDiffusion{coef, g_c02}});
  double molteni = 0, fourtakas = 0;
  for (std::size_t i = 0; i < hs.fluid.size(); ++i) {
    molteni = std::max(molteni, std::abs(Dm[i]));
    fourtakas = std::max(fourtakas, std::abs(Df[i]));
  }
  MESSAGE(D << "D: max |D| in a hydrostatic column: Molteni " << molteni << ", Fourtakas " << fourtakas << " kg/m^3/s");
  CHECK(fourtakas < 1e-9 * molteni + 1e-12);
  CHECK(molteni > 0);
}

TEST_CASE_TEMPLATE("summation density: exact on the lattice, follows compression, clamps at a free surface", T, D2,
                   D3) {
  constexpr int D = T::value;
  const Kernel<D> kernel{WendlandQuintic<D>(kH)};
  for (const double scale : {1.0, 0.99, 1.01}) {
    CAPTURE(scale);
    State<D> s = block<D>(0.0);
    for (auto& x : s.fluid.r) x *= scale;  // same masses, spacing scale dx: rho0 / scale^D
    test::sort_and_list(s, 2 * kH);
    SummationDensity<D> clamped(kDx, false, true), raw(kDx, false, false);
    State<D> s_raw = s;
    clamped.update(s, kernel);
    raw.update(s_raw, kernel);
    // The plain sum's bias that S removes (h/dx = 1.3): +1.05% in 2D, +0.95% in 3D.
    MESSAGE(D << "D lattice kernel sum S = " << raw.lattice_sum());
    CHECK(raw.lattice_sum() > 1.001);
    const double expected = kRho0 / std::pow(scale, D);
    const double top = (shape<D>()[D - 1] - 1) * kDx * scale;
    double worst = 0, surface_raw = 1e9, surface_clamped = 1e9;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      // Three sites (2.97 dx at the 1% compression) from every face: a full support 2.6 dx.
      if (inner<D>(s.fluid.r[i], 3, kDx * scale))
        worst = std::max(worst, std::abs(s_raw.fluid.rho[i] / expected - 1.0));
      if (s.fluid.r[i][D - 1] > top - 1e-9) {  // top layer: half the neighbours
        surface_raw = std::min(surface_raw, s_raw.fluid.rho[i]);
        surface_clamped = std::min(surface_clamped, s.fluid.rho[i]);
      }
    }
    MESSAGE(D, "D scale ", scale, ": interior |rho/rho_expected - 1| <= ", worst, ", top layer raw ", surface_raw,
            ", clamped ", surface_clamped);
    // On the initial lattice exact to round-off; a 1% compression changes h/dx, and with
    // it the lattice sum, by O((h/dx)^-4) for a smooth kernel.
    CHECK(worst < (scale == 1.0 ? 1e-12 : 2e-3));
    CHECK(surface_raw < 0.8 * kRho0);
    CHECK(surface_clamped >= kRho0);
  }
}
