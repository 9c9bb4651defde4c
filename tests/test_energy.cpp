// The thermal energy equation (4.7) and the ideal gas that needs it, in 2D and in 3D
// (the two energy tests are templates over the dimension, TEST_CASE_TEMPLATE D2 and D3):
// - with the momentum equation it conserves the total energy pair by pair:
//   sum_a m_a (v_a . dv_a/dt + de_a/dt) = 0 to round-off (no walls, no gravity), and the
//   viscous part only heats (a perturbed 20 x 20 block; 3D: 8 x 8 x 8);
// - the scene check refuses the ideal gas without `energy: thermal`, at physics.eos;
// - a periodic box of ideal gas with a velocity field keeps kinetic + thermal energy
//   (the integrator's error only) while viscosity turns one into the other (2D: 0.4 m
//   square, a shear layer, to 0.1 s; 3D: 0.2 m cube, periodic along x, y and z, two shear
//   layers, to 0.05 s).
#include <cmath>
#include <random>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "core/config/errors.hpp"
#include "core/physics/energy_rate.hpp"
#include "core/physics/rhs.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"
#include "plugins/eos/ideal_gas.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

constexpr double kDx = 0.02, kH = 1.3 * kDx, kRho0 = 1000.0, kC0 = 20.0;

// A perturbed 20 x 20 (3D: 8 x 8 x 8) block with random velocities and densities,
// thermal fields on.
template <int D>
State<D> hot_block(const EquationOfState& eos) {
  State<D> s;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2), vel(-1.0, 1.0), rho(990, 1010), e(0.9, 1.1);
  for (const Vec<D>& site : test::lattice_sites<D>(D == 2 ? 20 : 8)) {
    s.fluid.resize(s.fluid.size() + 1);
    const std::size_t k = s.fluid.size() - 1;
    for (int d = 0; d < D; ++d) s.fluid.r[k][d] = (site[d] + u(rng)) * kDx;
    for (int d = 0; d < D; ++d) s.fluid.v[k][d] = vel(rng);
    s.fluid.rho[k] = rho(rng);
    s.fluid.m[k] = kRho0 * std::pow(kDx, D);
  }
  s.e_field = s.fluid.add_scalar("e");
  s.dedt_field = s.fluid.add_scalar("dedt");
  for (double& x : s.fluid.extra[s.e_field]) x = eos.initial_energy() * e(rng);
  eos.apply(s.fluid.rho, s.fluid.extra[s.e_field], s.fluid.p, s.fluid.c);
  for (std::size_t k = 0; k < s.fluid.size(); ++k) s.fluid.p_rho2[k] = s.fluid.p[k] / (s.fluid.rho[k] * s.fluid.rho[k]);
  s.h = kH;
  s.rho0 = kRho0;
  s.c0 = kC0;
  test::sort_and_list(s, 2 * kH);
  return s;
}

// (sum m v . a, sum m de/dt, sum |m v . a|) for one viscosity.
template <int D>
std::array<double, 3> power(State<D>& s, const Viscosity& visc) {
  const Kernel<D> kernel{WendlandQuintic<D>(kH)};
  compute_rhs<D>(s, kernel, visc, DensityDiffusion{NoDiffusion{}}, TensileCorrection{NoTensile{}}, XsphSettings{},
                 false);
  compute_energy_rate<D>(s, kernel, visc);
  std::array<double, 3> out{0, 0, 0};
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double pk = s.fluid.m[i] * s.fluid.v[i].dot(s.fluid.dvdt[i]);
    out[0] += pk;
    out[1] += s.fluid.m[i] * s.fluid.extra[s.dedt_field][i];
    out[2] += std::abs(pk);
  }
  return out;
}

}  // namespace

TEST_CASE_TEMPLATE("thermal energy balances the work of pressure and viscosity pair by pair", T, D2, D3) {
  constexpr int D = T::value;
  const IdealGasEos eos(kRho0, 1.4, kC0 * kC0 / (1.4 * 0.4), false);
  State<D> s = hot_block<D>(eos);
  ArtificialViscosity a;
  a.alpha = 0.5;
  a.beta = 0.5;
  a.h = kH;
  a.eta2 = 0.01 * kH * kH;
  const auto inviscid = power(s, Viscosity{NoViscosity{}});
  const auto viscous = power(s, Viscosity{a});
  MESSAGE(D, "D inviscid: kinetic power ", inviscid[0], " W, thermal ", inviscid[1], " W (scale ", inviscid[2], ")");
  MESSAGE(D, "D viscous:  kinetic power ", viscous[0], " W, thermal ", viscous[1], " W");
  CHECK(std::abs(inviscid[0]) > 1e-3 * inviscid[2]);                 // pressure work is not zero here...
  CHECK(std::abs(inviscid[0] + inviscid[1]) < 1e-12 * inviscid[2]);  // ...but the total is
  CHECK(std::abs(viscous[0] + viscous[1]) < 1e-12 * viscous[2]);
  CHECK(viscous[1] - inviscid[1] > 0);  // viscosity heats
  LaminarViscosity lam;
  lam.nu = 1e-3;
  for (const Viscosity& v : {Viscosity{lam}, Viscosity{LaminarSpsViscosity::make(1e-3, 0.12, 0.0066, kDx)}}) {
    CAPTURE(v.index());
    const auto p = power(s, v);
    CHECK(std::abs(p[0] + p[1]) < 1e-12 * p[2]);
    CHECK(p[1] - inviscid[1] > 0);
  }
}

TEST_CASE("the ideal gas needs the thermal energy equation: the scene check says so") {
  const std::string scene = std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml";
  try {
    load_scene(scene, {"physics.eos=ideal_gas"});
    FAIL("no error");
  } catch (const SceneError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].path == "physics.eos");
    CHECK(std::string(e.what()).find("energy: thermal") != std::string::npos);
  }
  CHECK_NOTHROW(load_scene(scene, {"physics.eos=ideal_gas", "physics.energy=thermal"}));
  try {
    load_scene(scene, {"output.fields=[energy]"});
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK(e.issues()[0].path == "output.fields");
  }
}

namespace {

// The gas box of dimension `dim`: a cube of `side` (m), periodic along every axis.
std::string gas_box(int dim, double side) {
  const std::string zeros = dim == 2 ? "[0, 0]" : "[0, 0, 0]";
  const std::string max = dim == 2 ? fmt::format("[{0}, {0}]", side) : fmt::format("[{0}, {0}, {0}]", side);
  return fmt::format(R"(
schema_version: 1
dimension: {}
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid: {{rho0: 1.2, c0: 20}}
gravity: {}
domain: {{min: {}, max: {}, periodic: {}}}
geometry:
  fluid_blocks:
    - {{min: {}, max: {}}}
physics:
  eos: ideal_gas
  energy: thermal
  viscosity: {{type: artificial, alpha: 1.0}}
end_time: 1.0
output: {{frames: false}}
)",
                     dim, zeros, zeros, max, dim == 2 ? "[x, z]" : "[x, y, z]", zeros, max);
}

}  // namespace

TEST_CASE_TEMPLATE("a periodic box of ideal gas keeps kinetic plus thermal energy", T, D2, D3) {
  constexpr int D = T::value;
  // 2D: 0.4 m (20 x 20 particles); 3D: 0.2 m (10 x 10 x 10), a whole wavelength each.
  const double side = D == 2 ? 0.4 : 0.2;
  const Scene scene = load_scene_text(gas_box(D, side), "gas.yaml");
  Simulation<D> sim(scene);
  auto& f = sim.state().fluid;
  const double k = 2 * M_PI / side;
  for (std::size_t i = 0; i < f.size(); ++i) {  // shear layers: viscosity heats them
    f.v[i] = Vec<D>::Zero();
    f.v[i][0] = 2.0 * std::sin(k * f.r[i][D - 1]);                    // u(z)
    if constexpr (D == 3) f.v[i][1] = 2.0 * std::sin(k * f.r[i][0]);  // v(x)
  }
  const Measurements m0 = sim.measure();
  // 2D: 0.1 s; 3D: 0.05 s (the wavelength is half as long: the shear decays four times as
  // fast, and each step costs ten times as much).
  sim.run_until(D == 2 ? 0.1 : 0.05);
  const Measurements m1 = sim.measure();
  const double total0 = m0.kinetic + m0.thermal, total1 = m1.kinetic + m1.thermal;
  MESSAGE(D, "D: kinetic ", m0.kinetic, " -> ", m1.kinetic, " J, thermal ", m0.thermal, " -> ", m1.thermal, " J");
  CHECK(m1.kinetic < 0.9 * m0.kinetic);  // the shear decays...
  CHECK(m1.thermal > m0.thermal);        // ...into heat...
  MESSAGE(D, "D: total changes by ", total1 - total0, " J");
  // ...and the total stays, to 1% of the energy converted.
  CHECK(std::abs(total1 - total0) < 0.01 * (m0.kinetic - m1.kinetic));
}
