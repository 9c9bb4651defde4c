// Pair terms of the momentum and transport equations against their conservation laws,
// on a perturbed 2D block with random velocities (gravity off):
// - artificial viscosity vanishes for uniform motion and conserves linear momentum
//   pairwise (sum_a m_a dv_a/dt = 0 to round-off) while dissipating kinetic energy;
// - the pressure term conserves linear momentum pairwise;
// - XSPH: sum_a m_a (dr_a/dt - v_a) vanishes to round-off, and the correction is
//   non-zero where velocities differ;
// - laminar and laminar + SPS viscosity: the same conservation laws, and on a regular
//   lattice the continuum results (zero for a linear shear and nu lap u for a parabolic
//   profile; nu_t = (C_s dp)^2 |S|, the SPS stress and its divergence);
// - the viscous bound 0.125 h^2 / nu of the variable time step.
#include <cmath>
#include <functional>
#include <random>

#include <doctest/doctest.h>

#include "core/physics/rhs.hpp"
#include "plugins/timestep/variable_time_step.hpp"

using namespace sph;

namespace {

constexpr double kDx = 0.02, kH = 1.3 * kDx, kRho0 = 1000.0, kC0 = 20.0;

State<2> block(unsigned seed, bool uniform_velocity) {
  State<2> s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2), vel(-1.0, 1.0), mass(0.9, 1.1), rho(995, 1005);
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 25; ++j) {
      s.fluid.resize(s.fluid.size() + 1);
      const std::size_t k = s.fluid.size() - 1;
      s.fluid.r[k] = Vec<2>((i + u(rng)) * kDx, (j + u(rng)) * kDx);
      s.fluid.v[k] = uniform_velocity ? Vec<2>(0.7, -0.3) : Vec<2>(vel(rng), vel(rng));
      s.fluid.rho[k] = rho(rng);
      s.fluid.m[k] = kRho0 * kDx * kDx * mass(rng);
      s.fluid.c[k] = kC0;
      s.fluid.p[k] = kC0 * kC0 * (s.fluid.rho[k] - kRho0);
      s.fluid.p_rho2[k] = s.fluid.p[k] / (s.fluid.rho[k] * s.fluid.rho[k]);
    }
  s.h = kH;
  s.rho0 = kRho0;
  s.c0 = kC0;
  const double support = 2 * kH;
  Vec<2> lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& x : s.fluid.r) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  s.grid.cover(lo, hi, support);
  s.fluid.gather(s.grid.sort(s.fluid.r, s.fluid_cells));
  s.walls.gather(s.grid.sort(s.walls.r, s.wall_cells));
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.fluid.r, s.fluid_cells, support, s.fluid_fluid);
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.walls.r, s.wall_cells, support, s.fluid_walls);
  return s;
}

ArtificialViscosity viscosity() {
  ArtificialViscosity a;
  a.alpha = 0.3;
  a.beta = 0.2;
  a.h = kH;
  a.eta2 = 0.01 * kH * kH;
  return a;
}

// Acceleration from the pressure term alone, and with viscosity, with p set to zero or not.
VecArray<2> accel(State<2>& s, const Viscosity& v, const XsphSettings& x = {}) {
  compute_rhs<2>(s, Kernel<2>{WendlandQuintic<2>(kH)}, v, DensityDiffusion{NoDiffusion{}},
                 TensileCorrection{NoTensile{}}, x, false);
  return s.fluid.dvdt;
}

}  // namespace

TEST_CASE("pressure and artificial viscosity conserve momentum pairwise") {
  State<2> s = block(3, false);
  const VecArray<2> with_p = accel(s, Viscosity{NoViscosity{}});
  const VecArray<2> with_visc = accel(s, Viscosity{viscosity()});
  Vec<2> mom_p = Vec<2>::Zero(), mom_v = Vec<2>::Zero();
  double scale_p = 0, scale_v = 0, power_v = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const Vec<2> av = with_visc[i] - with_p[i];  // the viscous part
    mom_p += s.fluid.m[i] * with_p[i];
    mom_v += s.fluid.m[i] * av;
    scale_p += s.fluid.m[i] * with_p[i].norm();
    scale_v += s.fluid.m[i] * av.norm();
    power_v += s.fluid.m[i] * s.fluid.v[i].dot(av);
  }
  CHECK(scale_p > 0);
  CHECK(scale_v > 0);
  CHECK(mom_p.norm() < 1e-12 * scale_p);
  CHECK(mom_v.norm() < 1e-12 * scale_v);
  CHECK(power_v < 0);  // viscosity only dissipates kinetic energy
}

TEST_CASE("artificial viscosity vanishes for uniform motion") {
  State<2> s = block(4, true);
  const VecArray<2> a0 = accel(s, Viscosity{NoViscosity{}});
  const VecArray<2> a1 = accel(s, Viscosity{viscosity()});
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a0.size(); ++i) {
    diff = std::max(diff, (a1[i] - a0[i]).norm());
    scale = std::max(scale, a0[i].norm());
  }
  // Pi_ab is exactly zero for every pair; the two pair loops may still sum in a different
  // lane order (vectorised, docs/performance.md), so the accelerations agree to round-off.
  CHECK(scale > 0);
  CHECK(diff <= 1e-12 * scale);
}

TEST_CASE("XSPH corrections sum to zero momentum and are non-zero where velocities differ") {
  State<2> s = block(5, false);
  accel(s, Viscosity{NoViscosity{}}, XsphSettings{0.5});
  Vec<2> sum = Vec<2>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const Vec<2> corr = s.fluid.drdt[i] - s.fluid.v[i];
    sum += s.fluid.m[i] * corr;
    scale += s.fluid.m[i] * corr.norm();
  }
  CHECK(scale > 0);
  CHECK(sum.norm() < 1e-12 * scale);
  State<2> u = block(5, true);
  accel(u, Viscosity{NoViscosity{}}, XsphSettings{0.5});
  double worst = 0;
  for (std::size_t i = 0; i < u.fluid.size(); ++i) worst = std::max(worst, (u.fluid.drdt[i] - u.fluid.v[i]).norm());
  CHECK(worst == 0.0);
}

TEST_CASE("the tensile correction conserves momentum and repels particles closer than dp") {
  State<2> s = block(6, false);  // densities 995-1005: both negative and positive pressures
  const Kernel<2> k{CubicSplineKernel<2>(kH)};
  auto run = [&](const TensileCorrection& t) {
    compute_rhs<2>(s, k, Viscosity{NoViscosity{}}, DensityDiffusion{NoDiffusion{}}, t, XsphSettings{}, false);
    return s.fluid.dvdt;
  };
  MonaghanTensile mt;
  mt.dp = kDx;
  const VecArray<2> a0 = run(TensileCorrection{NoTensile{}});
  const VecArray<2> a1 = run(TensileCorrection{mt});
  Vec<2> mom = Vec<2>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < a0.size(); ++i) {
    mom += s.fluid.m[i] * (a1[i] - a0[i]);
    scale += s.fluid.m[i] * (a1[i] - a0[i]).norm();
  }
  CHECK(scale > 0);
  CHECK(mom.norm() < 1e-12 * scale);

  // Two particles under tension (P < 0), 0.5 dp apart: the correction pushes them apart.
  State<2> pair_state;
  pair_state.fluid.resize(2);
  pair_state.fluid.r[0] = Vec<2>(0, 0);
  pair_state.fluid.r[1] = Vec<2>(0.5 * kDx, 0);
  for (int i = 0; i < 2; ++i) {
    pair_state.fluid.rho[i] = 990;
    pair_state.fluid.m[i] = kRho0 * kDx * kDx;
    pair_state.fluid.c[i] = kC0;
    pair_state.fluid.p[i] = kC0 * kC0 * (990 - kRho0);
    pair_state.fluid.p_rho2[i] = pair_state.fluid.p[i] / (990.0 * 990.0);
  }
  pair_state.grid.cover(Vec<2>(0, 0), Vec<2>(kDx, 0), 2 * kH);
  pair_state.fluid.gather(pair_state.grid.sort(pair_state.fluid.r, pair_state.fluid_cells));
  pair_state.walls.gather(pair_state.grid.sort(pair_state.walls.r, pair_state.wall_cells));
  build_neighbour_list(pair_state.grid, pair_state.fluid.r, 2, pair_state.fluid.r, pair_state.fluid_cells, 2 * kH,
                       pair_state.fluid_fluid);
  build_neighbour_list(pair_state.grid, pair_state.fluid.r, 2, pair_state.walls.r, pair_state.wall_cells, 2 * kH,
                       pair_state.fluid_walls);
  auto push = [&](const TensileCorrection& t) {
    compute_rhs<2>(pair_state, k, Viscosity{NoViscosity{}}, DensityDiffusion{NoDiffusion{}}, t, XsphSettings{}, false);
    return pair_state.fluid.dvdt[1][0] - pair_state.fluid.dvdt[0][0];  // > 0: apart
  };
  const double without = push(TensileCorrection{NoTensile{}});
  const double with = push(TensileCorrection{mt});
  CHECK(without < 0);  // tension alone pulls the pair together: the instability
  CHECK(with > 0);     // the correction overcomes it
}

// ---- laminar and laminar + SPS viscosity ---------------------------------------------

namespace {

// Relative tolerance at any magnitude (doctest::Approx alone is absolute below 1: scale 1).
doctest::Approx rel(double x, double eps) {
  return doctest::Approx(x).epsilon(eps).scale(0.0);
}

LaminarViscosity laminar(double nu) {
  LaminarViscosity v;
  v.nu = nu;
  return v;
}

LaminarSpsViscosity laminar_sps(double nu, double dp) {
  return LaminarSpsViscosity::make(nu, 0.12, 0.0066, dp);
}

// The block of `block` without pressure: what remains of dv/dt is the viscous term alone.
State<2> pressureless_block(unsigned seed) {
  State<2> s = block(seed, false);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.p[i] = s.fluid.p_rho2[i] = 0.0;
  return s;
}

// An n x n square lattice of spacing kDx at rho0 (p = 0, no gravity, no walls), smoothing
// length h, velocity u(r); neighbour lists for the Wendland kernel's support 2h.
State<2> lattice(int n, double h, const std::function<Vec<2>(const Vec<2>&)>& u) {
  State<2> s;
  s.fluid.resize(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(i * n + j);
      s.fluid.r[k] = Vec<2>(i * kDx, (j + 1) * kDx);  // z > 0 everywhere
      s.fluid.v[k] = u(s.fluid.r[k]);
      s.fluid.rho[k] = kRho0;
      s.fluid.m[k] = kRho0 * kDx * kDx;
      s.fluid.c[k] = kC0;
    }
  s.h = h;
  s.rho0 = kRho0;
  s.c0 = kC0;
  const double support = 2 * h;
  s.grid.cover(Vec<2>(0, kDx), Vec<2>((n - 1) * kDx, n * kDx), support);
  s.fluid.gather(s.grid.sort(s.fluid.r, s.fluid_cells));
  s.walls.gather(s.grid.sort(s.walls.r, s.wall_cells));
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.fluid.r, s.fluid_cells, support, s.fluid_fluid);
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.walls.r, s.wall_cells, support, s.fluid_walls);
  return s;
}

// As `lattice`, with the rows j < wall_rows made wall particles (same velocity field, rho0).
State<2> lattice_on_walls(int n, double h, const std::function<Vec<2>(const Vec<2>&)>& u, int wall_rows) {
  State<2> all = lattice(n, h, u);
  State<2> s;
  s.h = h;
  s.rho0 = kRho0;
  s.c0 = kC0;
  for (std::size_t k = 0; k < all.fluid.size(); ++k) {
    const bool wall = all.fluid.r[k][1] < (wall_rows + 0.5) * kDx;
    ParticleSet<2>& set = wall ? s.walls : s.fluid;
    set.resize(set.size() + 1);
    const std::size_t i = set.size() - 1;
    set.r[i] = all.fluid.r[k];
    set.v[i] = all.fluid.v[k];
    set.rho[i] = kRho0;
    set.m[i] = all.fluid.m[k];
    set.c[i] = kC0;
  }
  const double support = 2 * h;
  s.grid.cover(Vec<2>(0, kDx), Vec<2>((n - 1) * kDx, n * kDx), support);
  s.fluid.gather(s.grid.sort(s.fluid.r, s.fluid_cells));
  s.walls.gather(s.grid.sort(s.walls.r, s.wall_cells));
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.fluid.r, s.fluid_cells, support, s.fluid_fluid);
  build_neighbour_list(s.grid, s.fluid.r, s.fluid.size(), s.walls.r, s.wall_cells, support, s.fluid_walls);
  return s;
}

// Whether x lies more than `margin` inside the lattice of `lattice(n, ...)`.
bool inside(const Vec<2>& x, int n, double margin) {
  return x[0] > margin && x[0] < (n - 1) * kDx - margin && x[1] > kDx + margin && x[1] < n * kDx - margin;
}

VecArray<2> accel_h(State<2>& s, const Viscosity& v, double h) {
  compute_rhs<2>(s, Kernel<2>{WendlandQuintic<2>(h)}, v, DensityDiffusion{NoDiffusion{}},
                 TensileCorrection{NoTensile{}}, XsphSettings{}, false);
  return s.fluid.dvdt;
}

// sum_a m_a a_a, sum_a m_a |a_a| and sum_a m_a v_a . a_a.
struct Balance {
  Vec<2> momentum = Vec<2>::Zero();
  double scale = 0, power = 0;
};
Balance balance(const State<2>& s, const VecArray<2>& a) {
  Balance b;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    b.momentum += s.fluid.m[i] * a[i];
    b.scale += s.fluid.m[i] * a[i].norm();
    b.power += s.fluid.m[i] * s.fluid.v[i].dot(a[i]);
  }
  return b;
}

}  // namespace

TEST_CASE("laminar and laminar_sps viscosity vanish for uniform motion") {
  State<2> s = block(4, true);
  const VecArray<2> a0 = accel(s, Viscosity{NoViscosity{}});
  double scale = 0;
  for (const auto& a : a0) scale = std::max(scale, a.norm());  // the pressure term
  REQUIRE(scale > 0);
  for (const Viscosity& v : {Viscosity{laminar(1e-3)}, Viscosity{laminar_sps(1e-3, kDx)}}) {
    CAPTURE(v.index());
    const VecArray<2> a1 = accel(s, v);
    double diff = 0;
    for (std::size_t i = 0; i < a0.size(); ++i) diff = std::max(diff, (a1[i] - a0[i]).norm());
    CHECK(diff <= 1e-14 * scale);
    CHECK(s.max_nu == 1e-3);  // no eddy viscosity without a velocity gradient
  }
  CHECK(s.sps_tau.size() == s.fluid.size());
  for (const auto& t : s.sps_tau) CHECK(t.norm() == 0.0);
}

TEST_CASE("laminar and SPS terms conserve momentum pairwise and dissipate kinetic energy") {
  State<2> s = pressureless_block(3);  // random velocities, no walls
  REQUIRE(balance(s, accel(s, Viscosity{NoViscosity{}})).scale == 0.0);
  SUBCASE("laminar") {
    const Balance b = balance(s, accel(s, Viscosity{laminar(1e-3)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu == 1e-3);
  }
  SUBCASE("SPS alone (nu = 0)") {
    const Balance b = balance(s, accel(s, Viscosity{laminar_sps(0.0, kDx)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu > 0);  // the largest eddy viscosity
  }
  SUBCASE("laminar + SPS") {
    const Balance b = balance(s, accel(s, Viscosity{laminar_sps(1e-6, kDx)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu > 1e-6);
  }
}

TEST_CASE("laminar term on a lattice: zero for a linear shear, nu lap u for a parabolic profile") {
  // Square lattice, h = 1.3 dx, Wendland; interior: more than 2h (the support) from the edge.
  constexpr int n = 24;
  const double h = 1.3 * kDx, nu = 1e-3;
  SUBCASE("linear shear u = (gamma z, 0)") {
    const double gamma = 2.0;  // 1/s
    State<2> s = lattice(n, h, [&](const Vec<2>& x) { return Vec<2>(gamma * x[1], 0.0); });
    const VecArray<2> a = accel_h(s, Viscosity{laminar(nu)}, h);
    double worst = 0, edge = 0;
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (inside(s.fluid.r[i], n, 2 * h)) {
        worst = std::max(worst, a[i].norm());
        ++interior;
      } else {
        edge = std::max(edge, a[i].norm());
      }
    }
    CHECK(interior > 100);
    CHECK(edge > 0.1 * nu * gamma / kDx);  // the truncated support: a term that does not cancel
    CHECK(worst < 1e-10 * nu * gamma / kDx);
  }
  SUBCASE("parabolic u = (A z^2, 0): du/dt = 2 A nu") {
    const double A = 3.0;  // 1/(m s)
    State<2> s = lattice(n, h, [&](const Vec<2>& x) { return Vec<2>(A * x[1] * x[1], 0.0); });
    const VecArray<2> a = accel_h(s, Viscosity{laminar(nu)}, h);
    const double expected = 2.0 * A * nu;
    double worst = 0, worst_z = 0;
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (inside(s.fluid.r[i], n, 2 * h)) {
        worst = std::max(worst, std::abs(a[i][0] / expected - 1.0));
        worst_z = std::max(worst_z, std::abs(a[i][1]));
        ++interior;
      }
    CHECK(interior > 100);
    MESSAGE("parabolic profile: largest relative error of du/dt in the interior " << worst);
    CHECK(worst < 0.05);
    CHECK(worst_z < 1e-10 * expected);
  }
}

TEST_CASE("SPS on a lattice: eddy viscosity, stress and its divergence") {
  // h = 2 dx: the lattice gradient of a linear field is then within 0.1% of the exact
  // one (at h = 1.3 dx it is 2.6% low, which would hide the 1% tolerance below).
  constexpr int n = 30;
  const double h = 2.0 * kDx, dp = kDx, cs = 0.12, ci = 0.0066;
  const double smag = (cs * dp) * (cs * dp);
  const LaminarSpsViscosity sps = LaminarSpsViscosity::make(0.0, cs, ci, dp);
  SUBCASE("linear shear u = (gamma z, 0): |S| = gamma, nu_t = (C_s dp)^2 gamma") {
    const double gamma = 2.0;
    State<2> s = lattice(n, h, [&](const Vec<2>& x) { return Vec<2>(gamma * x[1], 0.0); });
    accel_h(s, Viscosity{sps}, h);
    const double nu_t = smag * gamma;
    int interior = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      if (!inside(s.fluid.r[i], n, 2 * h)) continue;
      ++interior;
      const SymTensor<2>& t = s.sps_tau[i];  // tau / rho^2
      // tau_xz / rho = 2 nu_t S_xz = nu_t gamma; tau_xx / rho = tau_zz / rho = -(2/3) C_I dp^2 gamma^2.
      CHECK(t[sym_index<2>(0, 1)] * kRho0 / gamma == rel(nu_t, 0.01));
      CHECK(t[sym_index<2>(0, 0)] * kRho0 == rel(-(2.0 / 3.0) * ci * dp * dp * gamma * gamma, 0.01));
      CHECK(t[sym_index<2>(1, 1)] * kRho0 == rel(-(2.0 / 3.0) * ci * dp * dp * gamma * gamma, 0.01));
    }
    CHECK(interior > 200);
    CHECK(s.max_nu == rel(nu_t, 0.01));  // the largest nu_t: interior ones
  }
  SUBCASE("uniform expansion u = eps r: the divergence term -(2/3) nu_t S_kk") {
    const double e = 0.5;  // 1/s; S = e I, |S| = 2 e, nu_t = 2 e (C_s dp)^2
    State<2> s = lattice(n, h, [&](const Vec<2>& x) { return Vec<2>(e * x); });
    accel_h(s, Viscosity{sps}, h);
    const double nu_t = smag * 2.0 * e;
    // tau_ii / rho = 2 nu_t e - (2/3) nu_t (2 e) - (2/3) C_I dp^2 (2 e)^2.
    const double diag = 2.0 * nu_t * e - (2.0 / 3.0) * nu_t * 2.0 * e - (2.0 / 3.0) * ci * dp * dp * 4.0 * e * e;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      if (!inside(s.fluid.r[i], n, 2 * h)) continue;
      const SymTensor<2>& t = s.sps_tau[i];
      CHECK(t[sym_index<2>(0, 0)] * kRho0 == rel(diag, 0.01));
      CHECK(t[sym_index<2>(1, 1)] * kRho0 == rel(diag, 0.01));
      CHECK(std::abs(t[sym_index<2>(0, 1)]) < 1e-9 * std::abs(t[sym_index<2>(0, 0)]));
    }
  }
  SUBCASE("parabolic u = (A z^2, 0), z > 0: dv/dt = (1/rho) div tau") {
    // tau_xz / rho = (C_s dp)^2 4 A^2 z^2 and tau_zz / rho = -(8/3) C_I dp^2 A^2 z^2, so
    // dv/dt = (8 (C_s dp)^2 A^2 z, -(16/3) C_I dp^2 A^2 z). Interior: more than 4h from the
    // edge, so every neighbour's own stress comes from a full support.
    const double A = 3.0;
    State<2> s = lattice(n, h, [&](const Vec<2>& x) { return Vec<2>(A * x[1] * x[1], 0.0); });
    const VecArray<2> a = accel_h(s, Viscosity{sps}, h);
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!inside(s.fluid.r[i], n, 4 * h)) continue;
      ++interior;
      const double z = s.fluid.r[i][1];
      CHECK(a[i][0] == rel(8.0 * smag * A * A * z, 0.01));
      CHECK(a[i][1] == rel(-(16.0 / 3.0) * ci * dp * dp * A * A * z, 0.01));
    }
    CHECK(interior > 50);
  }
}

TEST_CASE("wall neighbours take part in the laminar term and the SPS velocity gradient") {
  // A linear shear u = (gamma z, 0) over wall rows that move with the same field: the fluid
  // next to the walls must see what an interior particle sees (the walls complete its support).
  constexpr int n = 30, wall_rows = 5;  // 5 dx >= 2h for both h below
  const double gamma = 2.0;
  const auto shear = [&](const Vec<2>& x) { return Vec<2>(gamma * x[1], 0.0); };
  auto near_walls = [&](const Vec<2>& x, double h) {  // within 2h of the walls, full support otherwise
    return x[0] > 2 * h && x[0] < (n - 1) * kDx - 2 * h && x[1] < (wall_rows + 1) * kDx + 2 * h;
  };
  SUBCASE("laminar: zero for the shear") {
    const double h = 1.3 * kDx, nu = 1e-3;
    State<2> s = lattice_on_walls(n, h, shear, wall_rows);
    const VecArray<2> a = accel_h(s, Viscosity{laminar(nu)}, h);
    int checked = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (near_walls(s.fluid.r[i], h)) {
        CHECK(a[i].norm() < 1e-10 * nu * gamma / kDx);
        ++checked;
      }
    CHECK(checked > 50);
  }
  SUBCASE("SPS: the velocity gradient from fluid and wall neighbours") {
    const double h = 2.0 * kDx, dp = kDx;
    State<2> s = lattice_on_walls(n, h, shear, wall_rows);
    accel_h(s, Viscosity{laminar_sps(0.0, dp)}, h);
    const double nu_t = 0.12 * 0.12 * dp * dp * gamma;
    int checked = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      if (near_walls(s.fluid.r[i], h)) {
        CHECK(s.sps_tau[i][sym_index<2>(0, 1)] * kRho0 / gamma == rel(nu_t, 0.01));
        ++checked;
      }
    CHECK(checked > 50);
    // Walls carry tau = 0, but tau_a acts across wall pairs: fluid pairs cancel, so the net
    // SPS force on the fluid is sum_a m_a sum_wall b m_b (tau_a / rho_a^2) . grad_a W_ab.
    const Kernel<2> k{WendlandQuintic<2>(h)};
    Vec<2> net = Vec<2>::Zero(), from_walls = Vec<2>::Zero();
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      net += s.fluid.m[i] * s.fluid.dvdt[i];
      for (std::size_t j = 0; j < s.walls.size(); ++j) {
        const Vec<2> dr = s.fluid.r[i] - s.walls.r[j];
        if (dr.norm() >= 2 * h) continue;
        const double F = std::visit([&](const auto& kk) { return kk.grad_factor(dr.norm()); }, k);
        from_walls += s.fluid.m[i] * s.walls.m[j] * sym_mul<2>(s.sps_tau[i], F * dr);
      }
    }
    CHECK(std::abs(from_walls[0]) > 0);
    CHECK((net - from_walls).norm() < 1e-10 * from_walls.norm());
  }
}

TEST_CASE("the variable time step bounds dt by 0.125 h^2 / nu where there is a viscosity") {
  State<2> s;
  s.h = 0.01;
  s.c0 = 10.0;
  const VariableTimeStep<2> ts(0.2, 0.0);
  const TimeStepChoice inviscid = ts.next(s);  // max_nu = 0: no viscous bound
  CHECK(inviscid.criterion == "acoustic-viscous");
  CHECK(inviscid.dt == rel(0.2 * s.h / s.c0, 1e-12));
  s.max_nu = 1e-6;  // water: 0.125 h^2 / nu = 12.5 s, far above the acoustic bound
  CHECK(ts.next(s).dt == inviscid.dt);
  CHECK(ts.next(s).criterion == "acoustic-viscous");
  s.max_nu = 1.0;  // 0.125 h^2 / nu = 1.25e-5 s
  const TimeStepChoice viscous = ts.next(s);
  CHECK(viscous.criterion == "viscous");
  CHECK(viscous.dt == rel(0.125 * s.h * s.h / s.max_nu, 1e-12));
}
