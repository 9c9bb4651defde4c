// Pair terms of the momentum and transport equations against their conservation laws,
// on a perturbed 2D block with random velocities (gravity off):
// - artificial viscosity vanishes for uniform motion and conserves linear momentum
//   pairwise (sum_a m_a dv_a/dt = 0 to round-off) while dissipating kinetic energy;
// - the pressure term conserves linear momentum pairwise;
// - XSPH: sum_a m_a (dr_a/dt - v_a) vanishes to round-off, and the correction is
//   non-zero where velocities differ.
#include <cmath>
#include <random>

#include <doctest/doctest.h>

#include "core/physics/rhs.hpp"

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
  double diff = 0;
  for (std::size_t i = 0; i < a0.size(); ++i) diff = std::max(diff, (a1[i] - a0[i]).norm());
  CHECK(diff == 0.0);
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
