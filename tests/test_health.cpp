// The run-time health checks (core/sim/simulation_impl.hpp, docs/reliability.md): for each
// cause a short scene that triggers it stops with that cause (a RuntimeFailure naming
// the particle, its position and the time; not a crash, not a hang), and the same scene
// with the cure applied runs to its end.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "core/config/errors.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

const std::string kStill = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";
const std::string kBox = std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml";

// The cause the run stopped with, or "completed"; the message in `message`.
std::string outcome(const Scene& scene, std::string& message) {
  Simulation<2> sim(scene);
  try {
    sim.run_until(scene.end_time);
  } catch (const RuntimeFailure& e) {
    message = e.what();
    return e.cause();
  }
  return "completed";
}

std::string outcome(const Scene& scene) {
  std::string message;
  return outcome(scene, message);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// One particle in a 0.6 m tank thrown at the floor from 0.1 m up (dx = 0.01 m).
std::string thrown(double speed) {
  return "schema_version: 1\nname: thrown\ndimension: 2\ndx: 0.01\nfluid: {rho0: 1000, c0: 50}\n"
         "domain: {min: [-0.1, -0.1], max: [0.7, 2.0]}\n"
         "geometry:\n  tank: {min: [0.0, 0.0], max: [0.6, 0.6], layers: 2}\n"
         "  fluid_blocks:\n    - {min: [0.3, 0.1], max: [0.3, 0.1], velocity: [0, " +
         std::to_string(-speed) + "]}\nend_time: 0.1\noutput: {frames: false}\n";
}

}  // namespace

TEST_CASE("NaN in the state: cause nan, naming the particle") {
  const Scene scene = load_scene(kStill, {"end_time=0.05"});
  Simulation<2> sim(scene);
  sim.state().fluid.v[7][0] = std::numeric_limits<double>::quiet_NaN();
  const std::uint32_t id = sim.state().fluid.id[7];
  try {
    sim.advance();
    FAIL("a NaN velocity went unnoticed");
  } catch (const RuntimeFailure& e) {
    CHECK(e.cause() == "nan");
    // The NaN spreads within the step (through the neighbours and the time step); the
    // broken particle of lowest index is reported.
    CHECK(contains(e.what(), "NaN or Inf in particle"));
    CHECK(contains(e.what(), "at t = "));
    MESSAGE(std::string(e.what()) << " (planted in particle " << id << ")");
  }
  CHECK(outcome(scene) == "completed");  // the same scene, untouched
}

TEST_CASE("a time step 20 times too large: cause density_bound; the stable one completes") {
  std::string message;
  CHECK(outcome(load_scene(kStill, {"end_time=0.1", "time_step={type: fixed, dt: 0.005}"}), message) ==
        "density_bound");
  CHECK(contains(message, "health.max_density_deviation = 0.3"));
  CHECK(contains(message, "in particle"));
  CHECK(outcome(load_scene(kStill, {"end_time=0.1"})) == "completed");
}

TEST_CASE("Verlet with more density diffusion than its Euler steps hold: density_bound, and the message says so") {
  // Koshizuka & Oka's column on the recommended scheme with Fourtakas' delta = 0.2: Verlet's
  // leapfrog step amplifies the diffusion between Euler steps taken every 40 steps (the
  // run fails within 0.003 s), not every 10 (configs/sweeps/diffusion_stability.yaml).
  const std::string ko = std::string(SPH_SOURCE_DIR) + "/configs/koshizuka_oka.yaml";
  const std::vector<std::string> base = {"end_time=0.01", "output.frames=false", "physics.density_diffusion.delta=0.2"};
  auto with = [&](const std::string& set) {
    std::vector<std::string> s = base;
    s.push_back(set);
    return load_scene(ko, s);
  };
  std::string message;
  CHECK(outcome(with("integrator.euler_every=40"), message) == "density_bound");
  CHECK(contains(message, "with verlet"));
  CHECK(contains(message, "integrator.euler_every (it is 40)"));
  CHECK(contains(message, "(here physics.density_diffusion, physics.viscosity)"));
  CHECK(outcome(with("integrator.euler_every=10")) == "completed");
  CHECK(outcome(with("integrator={type: symplectic}")) == "completed");
}

TEST_CASE("Verlet's hint stays out of a failure where the scene has no diffusive term") {
  // The still tank with too large a fixed step fails on its density bound under Verlet too;
  // without density diffusion or viscosity the leapfrog's amplification is not the cause.
  std::string message;
  CHECK(outcome(load_scene(kStill, {"end_time=0.1", "time_step={type: fixed, dt: 0.005}", "integrator=verlet",
                                    "physics.viscosity=none"}),
                message) == "density_bound");
  CHECK(contains(message, "health.max_density_deviation"));
  CHECK_FALSE(contains(message, "with verlet"));
}

TEST_CASE("fluid thrown out of the domain faster than max_lost_per_step allows: cause out_of_domain") {
  // The column of the box dam break launched upwards at 30 m/s leaves the domain (the
  // tank's height and half again) within 0.2 s, all at once.
  const std::vector<std::string> up = {"end_time=0.3", "geometry.fluid_blocks[0].velocity=[0, 30]",
                                       "max_lost_per_step=10"};
  std::string message;
  CHECK(outcome(load_scene(kBox, up), message) == "out_of_domain");
  CHECK(contains(message, "left the domain in one step"));
  // Launched at 3 m/s it stays in.
  std::vector<std::string> slow = up;
  slow[1] = "geometry.fluid_blocks[0].velocity=[0, 3]";
  CHECK(outcome(load_scene(kBox, slow)) == "completed");
}

TEST_CASE("a particle driven through the floor: cause through_walls; at 5 m/s the wall holds it") {
  // At 200 m/s the impact also compresses it past the density bound, which is lifted here
  // so that the wall check is the one that speaks.
  std::string message;
  CHECK(outcome(load_scene_text(thrown(200.0), "thrown.yaml",
                                {"health.max_through_walls=0", "health.max_density_deviation=1e9"}),
                message) == "through_walls");
  MESSAGE(message);
  CHECK(contains(message, "passed through the tank's walls"));
  CHECK(outcome(load_scene_text(thrown(5.0), "thrown.yaml", {"health.max_through_walls=0"})) == "completed");
  // -1: no wall check (SPHysics): the particle goes on through, until it leaves the domain.
  CHECK(outcome(load_scene_text(thrown(200.0), "thrown.yaml",
                                {"health.max_through_walls=-1", "health.max_density_deviation=1e9"}),
                message) == "out_of_domain");
  CHECK(contains(message, "no fluid particle is left"));
}

TEST_CASE("a time step that collapses: cause dt_collapse; the default bound lets the dam break run") {
  // The box dam break's dt falls by about 3% in its first 0.2 s as the flow speeds up
  // (the viscous part of the acoustic criterion): a bound of 0.99 of the first dt is
  // broken, the default 1e-3 is not.
  std::string message;
  CHECK(outcome(load_scene(kBox, {"end_time=0.2", "health.min_dt_fraction=0.99"}), message) == "dt_collapse");
  CHECK(contains(message, "time step collapsed"));
  CHECK(outcome(load_scene(kBox, {"end_time=0.2"})) == "completed");
}
