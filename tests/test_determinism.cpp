// Results must not depend on the number of threads: every loop is a gather and the
// only reductions are maxima. 300 steps of the box dam break on 1 and on 2 threads
// must give bit-identical particle states, and so must two runs on 2 threads.
#include <omp.h>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

State<2> run_steps(int threads, long steps) {
  omp_set_num_threads(threads);
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml");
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
