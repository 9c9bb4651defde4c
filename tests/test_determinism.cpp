// Results must not depend on the number of threads: every loop is a gather and the
// only reductions are maxima. 300 steps of the box dam break on 1 and on 2 threads
// must give bit-identical particle states, and so must two runs on 2 threads. A
// floating body's loads are a sum over the fluid (core/measure/wall_force.hpp, in fixed
// blocks of particles): its pose must not depend on the thread count either.
#include <omp.h>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

State<2> run_steps(int threads, long steps, const std::string& config = "dambreak_box.yaml") {
  omp_set_num_threads(threads);
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/" + config);
  Simulation<2> sim(scene);
  for (long k = 0; k < steps; ++k) sim.advance();
  return sim.state();
}

}  // namespace

// Particles (id, position, velocity, density) and wall densities that differ in any bit.
std::size_t differing(const State<2>& a, const State<2>& b) {
  REQUIRE(a.fluid.size() == b.fluid.size());
  CHECK(a.t == b.t);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.fluid.size(); ++i)
    if (a.fluid.id[i] != b.fluid.id[i] || a.fluid.r[i] != b.fluid.r[i] || a.fluid.v[i] != b.fluid.v[i] ||
        a.fluid.rho[i] != b.fluid.rho[i])
      ++differ;
  for (std::size_t i = 0; i < a.walls.size(); ++i)
    if (a.walls.rho[i] != b.walls.rho[i]) ++differ;
  return differ;
}

TEST_CASE("a run gives the same bits on 1 and 2 threads, and from run to run") {
  const State<2> a = run_steps(1, 300);
  const State<2> b = run_steps(2, 300);
  CHECK(differing(a, b) == 0);
  const State<2> again = run_steps(2, 300);
  CHECK(differing(b, again) == 0);
}

TEST_CASE("a floating body moves the same bits on 1 and 2 threads") {
  const State<2> a = run_steps(1, 200, "scene_features/floating_box.yaml");
  const State<2> b = run_steps(2, 200, "scene_features/floating_box.yaml");
  REQUIRE(a.floating.size() == 1);
  REQUIRE(b.floating.size() == 1);
  const auto &fa = a.floating[0], &fb = b.floating[0];
  MESSAGE("centre moved by ", (fa.pose.at - fa.pose.origin).norm(), " m; vertical force ", fa.loads[1], " N/m");
  CHECK((fa.pose.at - fa.pose.origin).norm() > 0.0);  // the fluid has moved it
  CHECK(fa.loads[1] > 0.0);                           // and holds it up (2D: loads[1] is F_z)
  CHECK(fa.loads == fb.loads);
  CHECK(fa.pose.at == fb.pose.at);
  CHECK(fa.pose.rotation == fb.pose.rotation);
  CHECK(differing(a, b) == 0);
}
