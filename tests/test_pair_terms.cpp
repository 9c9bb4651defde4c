// Pair terms of the momentum and transport equations against their conservation laws,
// on a perturbed block with random velocities (gravity off), every check in 2D (a 25 x 25
// block) and in 3D (a 9 x 9 x 9 block):
// - artificial viscosity vanishes for uniform motion and conserves linear and angular
//   momentum pairwise (sum_a m_a dv_a/dt = 0 and sum_a m_a r_a x dv_a/dt = 0 to
//   round-off: its pair force lies along r_ab) while dissipating kinetic energy;
// - the pressure term conserves linear and angular momentum pairwise, and with the
//   continuity equation total energy: sum_a m_a (v_a . dv_a/dt + P_a / rho_a^2 drho_a/dt)
//   = 0 (the kinetic energy it gives is the internal energy the compression takes);
// - XSPH: sum_a m_a (dr_a/dt - v_a) vanishes to round-off, and the correction is
//   non-zero where velocities differ;
// - the tensile correction conserves momentum and pushes a close pair under tension apart;
// - laminar and laminar + SPS viscosity: the same conservation laws, and on a regular
//   lattice the continuum results (zero for a linear shear and nu lap u for a parabolic
//   profile; nu_t = (C_s dp)^2 |S|, the SPS stress and its divergence), with wall
//   neighbours completing the support;
// - the viscous bound 0.125 h^2 / nu of the variable time step.
// The tests are templates over the dimension (TEST_CASE_TEMPLATE, D2 and D3).
#include <cmath>
#include <functional>
#include <random>

#include <doctest/doctest.h>

#include "core/physics/rhs.hpp"
#include "plugins/timestep/variable_time_step.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

constexpr double kDx = 0.02, kH = 1.3 * kDx, kRho0 = 1000.0, kC0 = 20.0;

// The particle volume dx^D.
template <int D>
constexpr double volume() {
  return D == 2 ? kDx * kDx : kDx * kDx * kDx;
}

// A uniform velocity with every component non-zero.
template <int D>
Vec<D> drift() {
  if constexpr (D == 2)
    return {0.7, -0.3};
  else
    return {0.7, 0.4, -0.3};
}

// 25 x 25 (2D) or 9 x 9 x 9 (3D) particles, positions +-0.2 dx, masses +-10%, densities
// 995-1005 (pressures of both signs), random or uniform velocities.
template <int D>
State<D> block(unsigned seed, bool uniform_velocity) {
  State<D> s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2), vel(-1.0, 1.0), mass(0.9, 1.1), rho(995, 1005);
  for (const Vec<D>& site : test::lattice_sites<D>(D == 2 ? 25 : 9)) {
    s.fluid.resize(s.fluid.size() + 1);
    const std::size_t k = s.fluid.size() - 1;
    for (int d = 0; d < D; ++d) s.fluid.r[k][d] = (site[d] + u(rng)) * kDx;
    for (int d = 0; d < D; ++d) s.fluid.v[k][d] = vel(rng);
    if (uniform_velocity) s.fluid.v[k] = drift<D>();
    s.fluid.rho[k] = rho(rng);
    s.fluid.m[k] = kRho0 * volume<D>() * mass(rng);
    s.fluid.c[k] = kC0;
    s.fluid.p[k] = kC0 * kC0 * (s.fluid.rho[k] - kRho0);
    s.fluid.p_rho2[k] = s.fluid.p[k] / (s.fluid.rho[k] * s.fluid.rho[k]);
  }
  s.h = kH;
  s.rho0 = kRho0;
  s.c0 = kC0;
  test::sort_and_list(s, 2 * kH);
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
template <int D>
VecArray<D> accel(State<D>& s, const Viscosity& v, const XsphSettings& x = {}) {
  compute_rhs<D>(s, Kernel<D>{WendlandQuintic<D>(kH)}, v, DensityDiffusion{NoDiffusion{}},
                 TensileCorrection{NoTensile{}}, x, false);
  return s.fluid.dvdt;
}

// r x a as a 3D vector (2D: (x, z) as (x, 0, z), the torque about y).
template <int D>
Eigen::Vector3d cross(const Vec<D>& r, const Vec<D>& a) {
  Eigen::Vector3d r3 = Eigen::Vector3d::Zero(), a3 = Eigen::Vector3d::Zero();
  r3.head<D>() = r;
  a3.head<D>() = a;
  if constexpr (D == 2) {
    std::swap(r3[1], r3[2]);
    std::swap(a3[1], a3[2]);
  }
  return r3.cross(a3);
}

// sum_a m_a a_a, sum_a m_a |a_a|, sum_a m_a v_a . a_a, sum_a m_a (r_a - c) x a_a and
// sum_a m_a |r_a - c| |a_a|, c the block's centroid (the torque's scale).
template <int D>
struct Balance {
  Vec<D> momentum = Vec<D>::Zero();
  double scale = 0, power = 0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double torque_scale = 0;
};

template <int D>
Balance<D> balance(const State<D>& s, const VecArray<D>& a) {
  Vec<D> c = Vec<D>::Zero();
  for (const auto& x : s.fluid.r) c += x;
  c /= static_cast<double>(s.fluid.size());
  Balance<D> b;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    b.momentum += s.fluid.m[i] * a[i];
    b.scale += s.fluid.m[i] * a[i].norm();
    b.power += s.fluid.m[i] * s.fluid.v[i].dot(a[i]);
    b.torque += s.fluid.m[i] * cross<D>(s.fluid.r[i] - c, a[i]);
    b.torque_scale += s.fluid.m[i] * (s.fluid.r[i] - c).norm() * a[i].norm();
  }
  return b;
}

}  // namespace

// Round-off bound: every pair's two contributions cancel to a few ulps of the pair term,
// and a sum of N terms of random sign grows like sqrt(N) ulps of the sum of magnitudes,
// far below 1e-12 of it for N ~ 10^3 particles; a term that does not cancel (a wrong
// sign, a missing component) makes the ratio O(1).
TEST_CASE_TEMPLATE("pressure and artificial viscosity conserve momentum pairwise", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(3, false);
  const VecArray<D> with_p = accel(s, Viscosity{NoViscosity{}});
  const std::vector<double> drho = s.fluid.drhodt;
  const VecArray<D> with_visc = accel(s, Viscosity{viscosity()});
  VecArray<D> av(with_p.size());
  for (std::size_t i = 0; i < av.size(); ++i) av[i] = with_visc[i] - with_p[i];  // the viscous part
  const Balance<D> p = balance(s, with_p), v = balance(s, av);
  CHECK(p.scale > 0);
  CHECK(v.scale > 0);
  CHECK(p.momentum.norm() < 1e-12 * p.scale);
  CHECK(v.momentum.norm() < 1e-12 * v.scale);
  CHECK(p.torque.norm() < 1e-12 * p.torque_scale);
  CHECK(v.torque.norm() < 1e-12 * v.torque_scale);
  CHECK(v.power < 0);  // viscosity only dissipates kinetic energy
  // Pressure work: d/dt sum m v^2 / 2 = -d/dt sum m e with de_a/dt = P_a / rho_a^2 drho_a/dt.
  double internal = 0, internal_scale = 0;
  for (std::size_t i = 0; i < drho.size(); ++i) {
    internal += s.fluid.m[i] * s.fluid.p_rho2[i] * drho[i];
    internal_scale += s.fluid.m[i] * std::abs(s.fluid.p_rho2[i] * drho[i]);
  }
  CHECK(internal_scale > 0);
  CHECK(std::abs(p.power + internal) < 1e-12 * internal_scale);
}

TEST_CASE_TEMPLATE("artificial viscosity vanishes for uniform motion", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(4, true);
  const VecArray<D> a0 = accel(s, Viscosity{NoViscosity{}});
  const VecArray<D> a1 = accel(s, Viscosity{viscosity()});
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

TEST_CASE_TEMPLATE("XSPH corrections sum to zero momentum and are non-zero where velocities differ", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(5, false);
  accel(s, Viscosity{NoViscosity{}}, XsphSettings{0.5});
  Vec<D> sum = Vec<D>::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const Vec<D> corr = s.fluid.transport(i) - s.fluid.v[i];
    sum += s.fluid.m[i] * corr;
    scale += s.fluid.m[i] * corr.norm();
  }
  CHECK(scale > 0);
  CHECK(sum.norm() < 1e-12 * scale);
  State<D> u = block<D>(5, true);
  accel(u, Viscosity{NoViscosity{}}, XsphSettings{0.5});
  double worst = 0;
  for (std::size_t i = 0; i < u.fluid.size(); ++i)
    worst = std::max(worst, (u.fluid.transport(i) - u.fluid.v[i]).norm());
  CHECK(worst == 0.0);
}

TEST_CASE_TEMPLATE("the tensile correction conserves momentum and repels particles closer than dp", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(6, false);  // densities 995-1005: both negative and positive pressures
  const Kernel<D> k{CubicSplineKernel<D>(kH)};
  auto run = [&](const TensileCorrection& t) {
    compute_rhs<D>(s, k, Viscosity{NoViscosity{}}, DensityDiffusion{NoDiffusion{}}, t, XsphSettings{}, false);
    return s.fluid.dvdt;
  };
  MonaghanTensile mt;
  mt.dp = kDx;
  const VecArray<D> a0 = run(TensileCorrection{NoTensile{}});
  const VecArray<D> a1 = run(TensileCorrection{mt});
  VecArray<D> diff(a0.size());
  for (std::size_t i = 0; i < a0.size(); ++i) diff[i] = a1[i] - a0[i];
  const Balance<D> b = balance(s, diff);
  CHECK(b.scale > 0);
  CHECK(b.momentum.norm() < 1e-12 * b.scale);
  CHECK(b.torque.norm() < 1e-12 * b.torque_scale);  // a pair force along r_ab

  // Two particles under tension (P < 0), 0.5 dp apart: the correction pushes them apart.
  State<D> pair_state;
  pair_state.fluid.resize(2);
  pair_state.fluid.r[1][0] = 0.5 * kDx;
  for (int i = 0; i < 2; ++i) {
    pair_state.fluid.rho[i] = 990;
    pair_state.fluid.m[i] = kRho0 * volume<D>();
    pair_state.fluid.c[i] = kC0;
    pair_state.fluid.p[i] = kC0 * kC0 * (990 - kRho0);
    pair_state.fluid.p_rho2[i] = pair_state.fluid.p[i] / (990.0 * 990.0);
  }
  test::sort_and_list(pair_state, 2 * kH);
  auto push = [&](const TensileCorrection& t) {
    compute_rhs<D>(pair_state, k, Viscosity{NoViscosity{}}, DensityDiffusion{NoDiffusion{}}, t, XsphSettings{}, false);
    const std::size_t right = pair_state.fluid.r[1][0] > pair_state.fluid.r[0][0] ? 1 : 0;  // sorted by cell
    return pair_state.fluid.dvdt[right][0] - pair_state.fluid.dvdt[1 - right][0];           // > 0: apart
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
template <int D>
State<D> pressureless_block(unsigned seed) {
  State<D> s = block<D>(seed, false);
  for (std::size_t i = 0; i < s.fluid.size(); ++i) s.fluid.p[i] = s.fluid.p_rho2[i] = 0.0;
  return s;
}

// An n^D square lattice of spacing kDx at rho0 (p = 0, no gravity), smoothing length h,
// velocity u(r), the last (vertical) coordinate from kDx up; the sites with a vertical
// coordinate below (wall_rows + 0.5) kDx are wall particles (same velocity field, rho0).
// Neighbour lists for the Wendland kernel's support 2h.
template <int D>
State<D> lattice(int n, double h, const std::function<Vec<D>(const Vec<D>&)>& u, int wall_rows = 0) {
  State<D> s;
  for (const Vec<D>& site : test::lattice_sites<D>(n)) {
    Vec<D> x = site * kDx;
    x[D - 1] += kDx;  // z > 0 everywhere
    ParticleSet<D>& set = x[D - 1] < (wall_rows + 0.5) * kDx ? s.walls : s.fluid;
    set.resize(set.size() + 1);
    const std::size_t k = set.size() - 1;
    set.r[k] = x;
    set.v[k] = u(x);
    set.rho[k] = kRho0;
    set.m[k] = kRho0 * volume<D>();
    set.c[k] = kC0;
  }
  s.h = h;
  s.rho0 = kRho0;
  s.c0 = kC0;
  test::sort_and_list(s, 2 * h);
  return s;
}

// Whether x lies more than `margin` inside the lattice of `lattice(n, ...)`.
template <int D>
bool inside(const Vec<D>& x, int n, double margin) {
  for (int d = 0; d < D - 1; ++d)
    if (!(x[d] > margin && x[d] < (n - 1) * kDx - margin)) return false;
  return x[D - 1] > kDx + margin && x[D - 1] < n * kDx - margin;
}

template <int D>
VecArray<D> accel_h(State<D>& s, const Viscosity& v, double h) {
  compute_rhs<D>(s, Kernel<D>{WendlandQuintic<D>(h)}, v, DensityDiffusion{NoDiffusion{}},
                 TensileCorrection{NoTensile{}}, XsphSettings{}, false);
  return s.fluid.dvdt;
}

// u = (f(z), 0[, 0]), z the vertical coordinate.
template <int D>
std::function<Vec<D>(const Vec<D>&)> along_x(const std::function<double(double)>& f) {
  return [f](const Vec<D>& x) {
    Vec<D> v = Vec<D>::Zero();
    v[0] = f(x[D - 1]);
    return v;
  };
}

// Lattice sizes: the interior counts the checks ask for at a modest particle count (3D: a
// smaller n, its interior being (n - margin)^3).
template <int D>
int side(int n2, int n3) {
  return D == 2 ? n2 : n3;
}

}  // namespace

TEST_CASE_TEMPLATE("laminar and laminar_sps viscosity vanish for uniform motion", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = block<D>(4, true);
  const VecArray<D> a0 = accel(s, Viscosity{NoViscosity{}});
  double scale = 0;
  for (const auto& a : a0) scale = std::max(scale, a.norm());  // the pressure term
  REQUIRE(scale > 0);
  for (const Viscosity& v : {Viscosity{laminar(1e-3)}, Viscosity{laminar_sps(1e-3, kDx)}}) {
    CAPTURE(v.index());
    const VecArray<D> a1 = accel(s, v);
    double diff = 0;
    for (std::size_t i = 0; i < a0.size(); ++i) diff = std::max(diff, (a1[i] - a0[i]).norm());
    CHECK(diff <= 1e-14 * scale);
    CHECK(s.max_nu == 1e-3);  // no eddy viscosity without a velocity gradient
  }
  CHECK(s.sps_tau.size() == s.fluid.size());
  for (const auto& t : s.sps_tau) CHECK(t.norm() == 0.0);
}

TEST_CASE_TEMPLATE("laminar and SPS terms conserve momentum pairwise and dissipate kinetic energy", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s = pressureless_block<D>(3);  // random velocities, no walls
  REQUIRE(balance(s, accel(s, Viscosity{NoViscosity{}})).scale == 0.0);
  SUBCASE("laminar") {
    const Balance<D> b = balance(s, accel(s, Viscosity{laminar(1e-3)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu == 1e-3);
  }
  SUBCASE("SPS alone (nu = 0)") {
    const Balance<D> b = balance(s, accel(s, Viscosity{laminar_sps(0.0, kDx)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu > 0);  // the largest eddy viscosity
  }
  SUBCASE("laminar + SPS") {
    const Balance<D> b = balance(s, accel(s, Viscosity{laminar_sps(1e-6, kDx)}));
    CHECK(b.scale > 0);
    CHECK(b.momentum.norm() < 1e-12 * b.scale);
    CHECK(b.power < 0);
    CHECK(s.max_nu > 1e-6);
  }
}

TEST_CASE_TEMPLATE("laminar term on a lattice: zero for a linear shear, nu lap u for a parabolic profile", T, D2, D3) {
  // Square lattice, h = 1.3 dx, Wendland; interior: more than 2h (the support) from the
  // edge. The lattice sum of the Lo & Shao term tends to nu lap u in any dimension (its
  // second moment, sum_b V_b F r^2 = -D, meets the 1/D of the isotropic average).
  constexpr int D = T::value;
  const int n = side<D>(24, 14);
  const double h = 1.3 * kDx, nu = 1e-3;
  const int min_interior = D == 2 ? 100 : 200;  // 2D: 18^2 = 324; 3D: 8^3 = 512
  SUBCASE("linear shear u = (gamma z, 0)") {
    const double gamma = 2.0;  // 1/s
    State<D> s = lattice<D>(n, h, along_x<D>([&](double z) { return gamma * z; }));
    const VecArray<D> a = accel_h(s, Viscosity{laminar(nu)}, h);
    double worst = 0, edge = 0;
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (inside<D>(s.fluid.r[i], n, 2 * h)) {
        worst = std::max(worst, a[i].norm());
        ++interior;
      } else {
        edge = std::max(edge, a[i].norm());
      }
    }
    CHECK(interior > min_interior);
    CHECK(edge > 0.1 * nu * gamma / kDx);  // the truncated support: a term that does not cancel
    CHECK(worst < 1e-10 * nu * gamma / kDx);
  }
  SUBCASE("parabolic u = (A z^2, 0): du/dt = 2 A nu") {
    const double A = 3.0;  // 1/(m s)
    State<D> s = lattice<D>(n, h, along_x<D>([&](double z) { return A * z * z; }));
    const VecArray<D> a = accel_h(s, Viscosity{laminar(nu)}, h);
    const double expected = 2.0 * A * nu;
    double worst = 0, worst_other = 0;
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (inside<D>(s.fluid.r[i], n, 2 * h)) {
        worst = std::max(worst, std::abs(a[i][0] / expected - 1.0));
        worst_other = std::max(worst_other, a[i].tail(D - 1).norm());
        ++interior;
      }
    CHECK(interior > min_interior);
    MESSAGE(D << "D parabolic profile: largest relative error of du/dt in the interior " << worst);
    // The same 5% as in 2D: the lattice's second moment differs from the continuum one
    // by the kernel's discretisation error at h = 1.3 dx (a few percent, see the SPS case).
    CHECK(worst < 0.05);
    CHECK(worst_other < 1e-10 * expected);
  }
}

TEST_CASE_TEMPLATE("SPS on a lattice: eddy viscosity, stress and its divergence", T, D2, D3) {
  // h = 2 dx: the lattice gradient of a linear field is then within 0.1% of the exact
  // one (at h = 1.3 dx it is 2.6% low, which would hide the 1% tolerance below).
  constexpr int D = T::value;
  const int n = side<D>(30, 22);
  const double h = 2.0 * kDx, dp = kDx, cs = 0.12, ci = 0.0066;
  const double smag = (cs * dp) * (cs * dp);
  const LaminarSpsViscosity sps = LaminarSpsViscosity::make(0.0, cs, ci, dp);
  constexpr int xz = sym_index<D>(0, D - 1);
  SUBCASE("linear shear u = (gamma z, 0): |S| = gamma, nu_t = (C_s dp)^2 gamma") {
    const double gamma = 2.0;
    State<D> s = lattice<D>(n, h, along_x<D>([&](double z) { return gamma * z; }));
    accel_h(s, Viscosity{sps}, h);
    const double nu_t = smag * gamma;
    int interior = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      if (!inside<D>(s.fluid.r[i], n, 2 * h)) continue;
      ++interior;
      const SymTensor<D>& t = s.sps_tau[i];  // tau / rho^2
      // tau_xz / rho = 2 nu_t S_xz = nu_t gamma; every diagonal tau_ii / rho =
      // -(2/3) C_I dp^2 gamma^2; the other shear components vanish.
      CHECK(t[xz] * kRho0 / gamma == rel(nu_t, 0.01));
      for (int d = 0; d < D; ++d)
        CHECK(t[sym_index<D>(d, d)] * kRho0 == rel(-(2.0 / 3.0) * ci * dp * dp * gamma * gamma, 0.01));
      if constexpr (D == 3) {
        CHECK(std::abs(t[sym_index<D>(0, 1)]) < 1e-9 * std::abs(t[xz]));
        CHECK(std::abs(t[sym_index<D>(1, 2)]) < 1e-9 * std::abs(t[xz]));
      }
    }
    CHECK(interior > 200);               // 2D: 20^2; 3D: 12^3
    CHECK(s.max_nu == rel(nu_t, 0.01));  // the largest nu_t: interior ones
  }
  SUBCASE("uniform expansion u = eps r: the divergence term -(2/3) nu_t S_kk") {
    const double e = 0.5;  // 1/s; S = e I, |S| = sqrt(2 D) e, nu_t = sqrt(2 D) e (C_s dp)^2
    State<D> s = lattice<D>(n, h, [&](const Vec<D>& x) { return Vec<D>(e * x); });
    accel_h(s, Viscosity{sps}, h);
    const double s2 = 2.0 * D * e * e;  // |S|^2
    const double nu_t = smag * std::sqrt(s2);
    // tau_ii / rho = 2 nu_t e - (2/3) nu_t (D e) - (2/3) C_I dp^2 |S|^2.
    const double diag = 2.0 * nu_t * e - (2.0 / 3.0) * nu_t * D * e - (2.0 / 3.0) * ci * dp * dp * s2;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      if (!inside<D>(s.fluid.r[i], n, 2 * h)) continue;
      const SymTensor<D>& t = s.sps_tau[i];
      for (int a = 0; a < D; ++a)
        for (int b = a; b < D; ++b) {
          if (a == b)
            CHECK(t[sym_index<D>(a, a)] * kRho0 == rel(diag, 0.01));
          else
            CHECK(std::abs(t[sym_index<D>(a, b)]) < 1e-9 * std::abs(t[0]));
        }
    }
  }
  SUBCASE("parabolic u = (A z^2, 0), z > 0: dv/dt = (1/rho) div tau") {
    // tau_xz / rho = (C_s dp)^2 4 A^2 z^2 and tau_zz / rho = -(8/3) C_I dp^2 A^2 z^2, so
    // dv/dt = (8 (C_s dp)^2 A^2 z, [0,] -(16/3) C_I dp^2 A^2 z) (tau_yy does not vary in y).
    // Interior: more than 4h from the edge, so every neighbour's own stress comes from a
    // full support.
    const double A = 3.0;
    State<D> s = lattice<D>(n, h, along_x<D>([&](double z) { return A * z * z; }));
    const VecArray<D> a = accel_h(s, Viscosity{sps}, h);
    int interior = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!inside<D>(s.fluid.r[i], n, 4 * h)) continue;
      ++interior;
      const double z = s.fluid.r[i][D - 1];
      CHECK(a[i][0] == rel(8.0 * smag * A * A * z, 0.01));
      CHECK(a[i][D - 1] == rel(-(16.0 / 3.0) * ci * dp * dp * A * A * z, 0.01));
      if constexpr (D == 3) CHECK(std::abs(a[i][1]) < 1e-9 * std::abs(a[i][0]));
    }
    CHECK(interior > (D == 2 ? 50 : 20));  // 2D: 12^2; 3D: 4^3
  }
}

TEST_CASE_TEMPLATE("wall neighbours take part in the laminar term and the SPS velocity gradient", T, D2, D3) {
  // A linear shear u = (gamma z, 0) over wall rows that move with the same field: the fluid
  // next to the walls must see what an interior particle sees (the walls complete its support).
  constexpr int D = T::value;
  const int n = side<D>(30, 16), wall_rows = 5;  // 5 dx >= 2h for both h below
  const double gamma = 2.0;
  const auto shear = along_x<D>([&](double z) { return gamma * z; });
  auto near_walls = [&](const Vec<D>& x, double h) {  // within 2h of the walls, full support otherwise
    for (int d = 0; d < D - 1; ++d)
      if (!(x[d] > 2 * h && x[d] < (n - 1) * kDx - 2 * h)) return false;
    return x[D - 1] < (wall_rows + 1) * kDx + 2 * h;
  };
  const int min_checked = D == 2 ? 50 : 100;  // 2D: 24 x 3 and 20 x 4; 3D: 10^2 x 3 and 6^2 x 4
  SUBCASE("laminar: zero for the shear") {
    const double h = 1.3 * kDx, nu = 1e-3;
    State<D> s = lattice<D>(n, h, shear, wall_rows);
    const VecArray<D> a = accel_h(s, Viscosity{laminar(nu)}, h);
    int checked = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (near_walls(s.fluid.r[i], h)) {
        CHECK(a[i].norm() < 1e-10 * nu * gamma / kDx);
        ++checked;
      }
    CHECK(checked > min_checked);
  }
  SUBCASE("SPS: the velocity gradient from fluid and wall neighbours") {
    const double h = 2.0 * kDx, dp = kDx;
    State<D> s = lattice<D>(n, h, shear, wall_rows);
    accel_h(s, Viscosity{laminar_sps(0.0, dp)}, h);
    const double nu_t = 0.12 * 0.12 * dp * dp * gamma;
    int checked = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      if (near_walls(s.fluid.r[i], h)) {
        CHECK(s.sps_tau[i][sym_index<D>(0, D - 1)] * kRho0 / gamma == rel(nu_t, 0.01));
        ++checked;
      }
    CHECK(checked > min_checked);
    // Walls carry tau = 0, but tau_a acts across wall pairs: fluid pairs cancel, so the net
    // SPS force on the fluid is sum_a m_a sum_wall b m_b (tau_a / rho_a^2) . grad_a W_ab.
    const Kernel<D> k{WendlandQuintic<D>(h)};
    Vec<D> net = Vec<D>::Zero(), from_walls = Vec<D>::Zero();
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      net += s.fluid.m[i] * s.fluid.dvdt[i];
      for (std::size_t j = 0; j < s.walls.size(); ++j) {
        const Vec<D> dr = s.fluid.r[i] - s.walls.r[j];
        if (dr.norm() >= 2 * h) continue;
        const double F = std::visit([&](const auto& kk) { return kk.grad_factor(dr.norm()); }, k);
        from_walls += s.fluid.m[i] * s.walls.m[j] * sym_mul<D>(s.sps_tau[i], F * dr);
      }
    }
    CHECK(std::abs(from_walls[0]) > 0);
    CHECK((net - from_walls).norm() < 1e-10 * from_walls.norm());
  }
}

TEST_CASE_TEMPLATE("the variable time step bounds dt by 0.125 h^2 / nu where there is a viscosity", T, D2, D3) {
  constexpr int D = T::value;
  State<D> s;
  s.h = 0.01;
  s.c0 = 10.0;
  const VariableTimeStep<D> ts(0.2, 0.0);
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
