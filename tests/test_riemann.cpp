// Riemann-solver SPH (slot riemann_solver, core/physics/riemann_pass.hpp):
// - the linearised solver: equal states give p* = p, u* = u; a compressive jump du raises p*
//   by rho c du / 2; for any states p* and u* satisfy the acoustic wave relations of both sides;
// - the beta-minmod limiter: minmod at beta = 1, superbee at 2, zero across an extremum, and
//   the reconstructed states never cross;
// - pairwise conservation on a perturbed block without walls or gravity: mass and momentum
//   (conservative: sum m dv/dt + v dm/dt = 0, sum dm/dt = 0; non-conservative: sum m dv/dt = 0);
// - a still tank stays still (to t = 0.3 s); both schemes run the coarse box dam break to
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

// A deterministic jumble of positions, velocities and densities.
void jumble(State<2>& s) {
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double k = static_cast<double>(s.fluid.id[i]);
    s.fluid.r[i] += 0.002 * Vec<2>(std::sin(1.3 * k), std::cos(2.1 * k));
    s.fluid.v[i] = Vec<2>(0.3 * std::sin(0.7 * k), 0.2 * std::cos(1.7 * k));
    s.fluid.rho[i] *= 1.0 + 0.004 * std::sin(3.1 * k);
  }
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

TEST_CASE("Riemann schemes conserve mass and momentum pair by pair") {
  for (const auto& scheme : kSchemes)
    for (const bool limiter : {true, false}) {
      CAPTURE(scheme);
      CAPTURE(limiter);
      const Scene scene = load_scene_text(
          kBlock, "block.yaml",
          {"physics.riemann_solver={type: " + scheme + ", limiter: " + (limiter ? "true" : "false") + "}"});
      Simulation<2> sim(scene);
      State<2>& s = sim.state();
      jumble(s);
      sim.evaluate_derivatives();
      const bool conservative = scheme == "conservative";
      REQUIRE((s.dmdt_field != State<2>::kNoField) == conservative);
      Vec<2> momentum = Vec<2>::Zero();
      double scale = 0, mass = 0, mass_scale = 0;
      for (std::size_t i = 0; i < s.fluid.size(); ++i) {
        const double dm = conservative ? s.fluid.extra[s.dmdt_field][i] : 0.0;
        momentum += s.fluid.m[i] * s.fluid.dvdt[i] + dm * s.fluid.v[i];
        scale += s.fluid.m[i] * s.fluid.dvdt[i].norm();
        mass += dm;
        mass_scale += std::abs(dm);
      }
      MESSAGE(scheme << std::string(limiter ? " (limiter)" : " (first order)") << ": |sum momentum rate| "
                     << momentum.norm() << " of " << scale << "; sum dm/dt " << mass << " of " << mass_scale);
      CHECK(scale > 0);
      CHECK(momentum.norm() < 1e-12 * scale);
      CHECK(std::abs(mass) <= 1e-12 * mass_scale);
      if (conservative) CHECK(mass_scale > 0);  // the jumble drives a mass flux
    }
}

TEST_CASE("Riemann derivatives do not depend on the thread count") {
  const int before = omp_get_max_threads();
  for (const auto& scheme : kSchemes) {
    CAPTURE(scheme);
    // 32 x 16 particles: several dynamic chunks of the pair loop.
    const std::vector<std::string> sets = {"geometry.fluid_blocks[0].max=[0.62, 0.3]",
                                           "physics.riemann_solver={type: " + scheme + "}"};
    std::vector<std::vector<double>> runs;
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Simulation<2> sim(load_scene_text(kBlock, "block.yaml", sets));
      jumble(sim.state());
      sim.evaluate_derivatives();
      const ParticleSet<2>& f = sim.state().fluid;
      std::vector<double> values;
      for (std::size_t i = 0; i < f.size(); ++i)
        values.insert(values.end(), {f.dvdt[i][0], f.dvdt[i][1], f.drhodt[i], f.drdt[i][0]});
      if (sim.state().dmdt_field != State<2>::kNoField)
        values.insert(values.end(), f.extra[sim.state().dmdt_field].begin(), f.extra[sim.state().dmdt_field].end());
      runs.push_back(values);
    }
    CHECK(runs[0].size() >= 4 * 512);
    CHECK(runs[0] == runs[1]);
  }
  omp_set_num_threads(before);
}

TEST_CASE("a still tank stays still with either Riemann scheme") {
  const std::string tank = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";
  const double speed_limit = 0.05 * std::sqrt(9.81 * 0.48);
  for (const auto& scheme : kSchemes) {
    CAPTURE(scheme);
    std::vector<std::string> sets = riemann_sets(scheme);
    sets.push_back("output.frames=false");
    const Scene scene = load_scene(tank, sets);
    Simulation<2> sim(scene);
    const std::size_t n0 = sim.state().fluid.size();
    sim.run_until(0.3);
    const Measurements m = sim.measure();
    MESSAGE(scheme << ": max speed at t = 0.3 s " << m.max_speed << " m/s (limit " << speed_limit
                   << "), max |rho/rho0 - 1| " << m.max_density_deviation);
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
