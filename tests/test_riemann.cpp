// Riemann-solver SPH (slot riemann_solver, core/physics/riemann_pass.hpp):
// - the linearised solver: equal states give p* = p, u* = u; a compressive jump du raises p*
//   by rho c du / 2; for any states p* and u* satisfy the acoustic wave relations of both sides;
// - the beta-minmod limiter: minmod at beta = 1, superbee at 2, zero across an extremum, and
//   the reconstructed states never cross;
// - pairwise conservation on a perturbed block without walls or gravity: mass and momentum
//   (conservative: sum m dv/dt + v dm/dt = 0, sum dm/dt = 0; non-conservative: sum m dv/dt = 0),
//   in 2D (12 x 8 particles) and in 3D (6 x 5 x 4, velocities with three components), and
//   derivatives the same to the bit on one thread and on two, in both;
// - a still tank stays still (to t = 0.3 s; in 3D too, to 0.15 s, the still tank scene with
//   dimension 3 in a 0.22 m tank as in tests/test_still_tank.cpp); both schemes run the coarse box dam break to
//   t = 0.4 s without NaN, no particle lost or through a wall, the front within 15% of the
//   default run's;
// - the scene check refuses a Riemann solver with artificial viscosity or a density filter and
//   says why.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "core/config/errors.hpp"
#include "core/physics/riemann_pass.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

const std::string kBox = std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml";
const std::vector<std::string> kSchemes = {"conservative", "non_conservative"};

// A Riemann scheme and what it needs of the other slots (PluginEntry::needs), on top of
// configs/dambreak_box.yaml.
std::vector<std::string> riemann_sets(const std::string& scheme) {
  return builtin_registry().overrides_choosing("riemann_solver", scheme);
}

// A block of fluid without walls or gravity (the conservation and thread-count cases).
const char* kBlock = R"(schema_version: 1
dimension: 2
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid: {rho0: 1000, c0: 15}
gravity: [0, 0]
domain: {min: [-1, -1], max: [1, 1]}
geometry:
  fluid_blocks:
    - {min: [0, 0], max: [0.22, 0.14]}
physics: {viscosity: none, xsph: none}
end_time: 1.0
output: {frames: false}
)";

// kBlock in 3D (6 x 5 x 4 particles), and its fluid block's larger `max` for the thread
// test: 32 x 16 particles in 2D, 16 x 11 x 6 in 3D (several dynamic chunks of the pair loop).
template <int D>
std::string block() {
  if constexpr (D == 2)
    return kBlock;
  else
    return test::replaced(kBlock, {{"dimension: 2", "dimension: 3"},
                                   {"gravity: [0, 0]", "gravity: [0, 0, 0]"},
                                   {"{min: [-1, -1], max: [1, 1]}", "{min: [-1, -1, -1], max: [1, 1, 1]}"},
                                   {"{min: [0, 0], max: [0.22, 0.14]}", "{min: [0, 0, 0], max: [0.1, 0.08, 0.06]}"}});
}
template <int D>
std::string larger_block() {
  return D == 2 ? "geometry.fluid_blocks[0].max=[0.62, 0.3]" : "geometry.fluid_blocks[0].max=[0.3, 0.2, 0.1]";
}

// A deterministic jumble of positions, velocities and densities (3D: y components too).
template <int D>
void jumble(State<D>& s) {
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double k = static_cast<double>(s.fluid.id[i]);
    Vec<D> dr, v;
    if constexpr (D == 2) {
      dr = Vec<D>(std::sin(1.3 * k), std::cos(2.1 * k));
      v = Vec<D>(0.3 * std::sin(0.7 * k), 0.2 * std::cos(1.7 * k));
    } else {
      dr = Vec<D>(std::sin(1.3 * k), std::sin(0.9 * k), std::cos(2.1 * k));
      v = Vec<D>(0.3 * std::sin(0.7 * k), 0.25 * std::sin(1.1 * k), 0.2 * std::cos(1.7 * k));
    }
    s.fluid.r[i] += 0.002 * dr;
    s.fluid.v[i] = v;
    s.fluid.rho[i] *= 1.0 + 0.004 * std::sin(3.1 * k);
  }
}

// The still tank scene: configs/still_tank.yaml, in 3D in a 0.22 m x 0.22 m tank with
// 0.12 m of water (as tests/test_still_tank.cpp).
template <int D>
std::vector<std::string> still_tank_sets() {
  if constexpr (D == 2)
    return {};
  else
    return {"dimension=3", "geometry.tank.min=[0, 0, 0]", "geometry.tank.max=[0.22, 0.22, 0.3]",
            "geometry.fluid_blocks[0].min=[0.02, 0.02, 0.02]", "geometry.fluid_blocks[0].max=[0.20, 0.20, 0.14]"};
}

}  // namespace

TEST_CASE("acoustic Riemann solver: equal states, a compressive jump, the wave relations") {
  const double rho = 1000, c = 44.3, p = 2.0e4;
  const riemann::Star same = riemann::acoustic_star(rho, c, p, 0.7, rho, c, p, 0.7);
  CHECK(same.p == doctest::Approx(p).epsilon(1e-14));
  CHECK(same.u == doctest::Approx(0.7).epsilon(1e-14));
  // Approaching at du = 0.2 m/s: p* = p + rho c du / 2, u* the mean.
  const riemann::Star hit = riemann::acoustic_star(rho, c, p, 0.5, rho, c, p, 0.3);
  CHECK(hit.p - p == doctest::Approx(rho * c * 0.2 / 2).epsilon(1e-12));
  CHECK(hit.u == doctest::Approx(0.4).epsilon(1e-14));
  // Any two states: p* - p_L = -Z_L (u* - u_L) (left-going wave), p* - p_R = Z_R (u* - u_R).
  const double rl = 1010, cl = 47, pl = 3.1e4, ul = -0.2, rr = 995, cr = 41, pr = 1.2e4, ur = 0.9;
  const riemann::Star s = riemann::acoustic_star(rl, cl, pl, ul, rr, cr, pr, ur);
  CHECK(s.p - pl == doctest::Approx(-rl * cl * (s.u - ul)).epsilon(1e-12));
  CHECK(s.p - pr == doctest::Approx(rr * cr * (s.u - ur)).epsilon(1e-12));
  // Mirrored (b as the left state, velocities along -e): the same p*, u* reversed.
  const riemann::Star m = riemann::acoustic_star(rr, cr, pr, -ur, rl, cl, pl, -ul);
  CHECK(m.p == doctest::Approx(s.p).epsilon(1e-14));
  CHECK(m.u == doctest::Approx(-s.u).epsilon(1e-14));
}

TEST_CASE("beta-minmod limiter") {
  CHECK(riemann::beta_minmod(1.0, 3.0, 1.0) == 1.0);  // minmod: the smaller slope
  CHECK(riemann::beta_minmod(1.0, 3.0, 2.0) == 2.0);  // superbee: min(2 x, y) against min(x, 2 y)
  CHECK(riemann::beta_minmod(-1.0, -3.0, 1.5) == -1.5);
  CHECK(riemann::beta_minmod(1.0, -3.0, 2.0) == 0.0);  // an extremum: first order
  // The increment keeps the jump's sign, at most half of it, odd in its arguments.
  CHECK(riemann::limited_increment(0.2, 0.3, 1.0, 1.0) == 0.2);
  CHECK(riemann::limited_increment(2.0, 3.0, 1.0, 2.0) == 0.5);
  CHECK(riemann::limited_increment(0.2, 0.3, -1.0, 1.0) == 0.0);
  CHECK(riemann::limited_increment(-0.2, -0.3, -1.0, 1.0) == -riemann::limited_increment(0.2, 0.3, 1.0, 1.0));
}

TEST_CASE_TEMPLATE("Riemann schemes conserve mass and momentum pair by pair", T, D2, D3) {
  constexpr int D = T::value;
  for (const auto& scheme : kSchemes)
    for (const bool limiter : {true, false}) {
      CAPTURE(scheme);
      CAPTURE(limiter);
      const Scene scene = load_scene_text(
          block<D>(), "block.yaml",
          {"physics.riemann_solver={type: " + scheme + ", limiter: " + (limiter ? "true" : "false") + "}"});
      Simulation<D> sim(scene);
      State<D>& s = sim.state();
      jumble(s);
      sim.evaluate_derivatives();
      const bool conservative = scheme == "conservative";
      REQUIRE((s.dmdt_field != State<D>::kNoField) == conservative);
      Vec<D> momentum = Vec<D>::Zero();
      double scale = 0, mass = 0, mass_scale = 0;
      for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const double dm = conservative ? s.fluid.extra[s.dmdt_field][i] : 0.0;
        momentum += s.fluid.m[i] * s.fluid.dvdt[i] + dm * s.fluid.v[i];
        scale += s.fluid.m[i] * s.fluid.dvdt[i].norm();
        mass += dm;
        mass_scale += std::abs(dm);
      }
      MESSAGE(D << "D " << scheme << std::string(limiter ? " (limiter)" : " (first order)") << ": |sum momentum rate| "
                << momentum.norm() << " of " << scale << "; sum dm/dt " << mass << " of " << mass_scale);
      CHECK(scale > 0);
      CHECK(momentum.norm() < 1e-12 * scale);
      CHECK(std::abs(mass) <= 1e-12 * mass_scale);
      if (conservative) CHECK(mass_scale > 0);  // the jumble drives a mass flux
    }
}

TEST_CASE_TEMPLATE("Riemann derivatives do not depend on the thread count", T, D2, D3) {
  constexpr int D = T::value;
  const int before = omp_get_max_threads();
  for (const auto& scheme : kSchemes) {
    CAPTURE(scheme);
    const std::vector<std::string> sets = {larger_block<D>(), "physics.riemann_solver={type: " + scheme + "}"};
    std::vector<std::vector<double>> runs;
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Simulation<D> sim(load_scene_text(block<D>(), "block.yaml", sets));
      jumble(sim.state());
      sim.evaluate_derivatives();
      const ParticleSet<D>& f = sim.state().fluid;
      std::vector<double> values;
      for (std::size_t i = 0; i < f.size(); ++i) {
        values.insert(values.end(), f.dvdt[i].data(), f.dvdt[i].data() + D);
        values.insert(values.end(), {f.drhodt[i], f.transport(i)[0]});
      }
      if (sim.state().dmdt_field != State<D>::kNoField)
        values.insert(values.end(), f.extra[sim.state().dmdt_field].begin(), f.extra[sim.state().dmdt_field].end());
      runs.push_back(values);
    }
    CHECK(runs[0].size() >= (D + 2) * 512);
    CHECK(runs[0] == runs[1]);
  }
  omp_set_num_threads(before);
}

TEST_CASE_TEMPLATE("a still tank stays still with either Riemann scheme", T, D2, D3) {
  constexpr int D = T::value;
  const std::string tank = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";
  const double H = D == 2 ? 0.48 : 0.12, speed_limit = 0.05 * std::sqrt(9.81 * H);  // H: the water depth
  // 2D to 0.3 s; 3D to 0.15 s, as many acoustic crossings H / c0 (c0 = 10 sqrt(g H)).
  const double t_end = D == 2 ? 0.3 : 0.15;
  for (const auto& scheme : kSchemes) {
    CAPTURE(scheme);
    std::vector<std::string> sets = still_tank_sets<D>();
    for (const auto& s : riemann_sets(scheme)) sets.push_back(s);
    sets.push_back("output.frames=false");
    const Scene scene = load_scene(tank, sets);
    Simulation<D> sim(scene);
    const std::size_t n0 = sim.state().fluid.size();
    sim.run_until(t_end);
    const Measurements m = sim.measure();
    MESSAGE(D << "D " << scheme << ": max speed at t = " << t_end << " s " << m.max_speed << " m/s (limit "
              << speed_limit << "), max |rho/rho0 - 1| " << m.max_density_deviation);
    CHECK(m.max_speed < speed_limit);
    CHECK(sim.state().fluid.size() == n0);
  }
}

TEST_CASE("Riemann schemes run the coarse box dam break: no NaN, front within 15% of the default's") {
  // The option matrix's coarse case (configs/sweeps/ci_matrix.yaml): dx = 0.04 m, to t = 0.4 s.
  const std::vector<std::string> coarse = {"dx=0.04",
                                           "geometry.tank.min=[0.02, 0.02]",
                                           "geometry.tank.max=[3.98, 4.0]",
                                           "geometry.fluid_blocks[0].min=[0.04, 0.04]",
                                           "end_time=0.4",
                                           "output.frames=false"};
  // Every 0.01 s, fluid particles past the inner wall rows are counted as crossings.
  auto front_at_end = [&](const std::vector<std::string>& extra, std::size_t& lost, std::size_t& crossings) {
    std::vector<std::string> sets = coarse;
    sets.insert(sets.end(), extra.begin(), extra.end());
    const Scene scene = load_scene(kBox, sets);
    Simulation<2> sim(scene);
    crossings = 0;
    while (sim.state().t < scene.end_time - 1e-12) {
      sim.run_until(std::min(scene.end_time, sim.state().t + 0.01));  // check_health() throws on NaN
      for (const auto& x : sim.state().fluid.r)
        if (x[0] < scene.tank.min[0] || x[0] > scene.tank.max[0] || x[1] < scene.tank.min[1]) ++crossings;
    }
    lost = sim.state().lost.size();
    return sim.measure().front;
  };
  std::size_t lost = 0, crossings = 0;
  const double base = front_at_end({}, lost, crossings);
  MESSAGE("default: front " << base << " m at t = 0.4 s");
  for (const auto& scheme : kSchemes) {
    CAPTURE(scheme);
    double front = 0;
    CHECK_NOTHROW(front = front_at_end(riemann_sets(scheme), lost, crossings));
    MESSAGE(scheme << ": front " << front << " m at t = 0.4 s (" << 100 * (front - base) / base
                   << "% of the default's)");
    CHECK(std::isfinite(front));
    CHECK(lost == 0);
    CHECK(crossings == 0);
    CHECK(std::abs(front - base) < 0.15 * base);
  }
}

TEST_CASE("the scene check refuses a Riemann solver with artificial viscosity or a filter, and says why") {
  // configs/dambreak_box.yaml has artificial viscosity and an MLS filter.
  try {
    load_scene(kBox, {"physics.riemann_solver=conservative"});
    FAIL("no error");
  } catch (const SceneError& e) {
    const std::string what = e.what();
    CAPTURE(what);
    REQUIRE(e.issues().size() == 2);
    CHECK(e.issues()[0].path == "physics.viscosity");  // located at the key the file sets
    CHECK(what.find("needs physics.viscosity: none (it is 'artificial')") != std::string::npos);
    CHECK(what.find("supplies the dissipation itself") != std::string::npos);
    CHECK(what.find("needs physics.density_filter: none (it is 'mls')") != std::string::npos);
    CHECK(what.find("undo their mass balance") != std::string::npos);
  }
  // Its own base scene runs with neither.
  const Scene own = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box_riemann.yaml");
  CHECK(own.resolved["physics"]["viscosity"]["type"].as<std::string>() == "none");
  CHECK(own.resolved["physics"]["density_filter"]["type"].as<std::string>() == "none");
  CHECK(own.resolved["physics"]["riemann_solver"]["type"].as<std::string>() == "conservative");
  CHECK_NOTHROW(load_scene(kBox, riemann_sets("non_conservative")));
}
