// The thesis' case 1 (configs/dambreak_box.yaml, SPHysics' Case1) to t = 0.8 s:
// - no fluid particle crosses a wall (all stay inside the inner wall rows) and none is lost;
// - the front (largest x of fluid less than 0.1 m above the floor's wall surface) is
//   within 5% of SPHysics' at t = 0.2, 0.4 and 0.6 s (1.324, 2.147, 3.202 m; SEED-SUMMARY);
// - the front reaches x = 3.96 m between 0.70 s and 0.80 s (SPHysics: 0.729 s; thesis 0.77 s).
#include <cmath>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

TEST_CASE("box dam break: front against SPHysics, walls hold") {
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml");
  Simulation<2> sim(scene);
  const std::size_t n0 = sim.state().fluid.size();
  const Box& tank = scene.tank;
  const double sample_t[3] = {0.2, 0.4, 0.6};
  const double sphysics[3] = {1.324, 2.147, 3.202};
  int next_sample = 0;
  double arrival = -1, prev_t = 0, prev_front = sim.measure().front;
  std::size_t crossings = 0;
  while (sim.state().t < 0.8) {
    if (next_sample < 3)
      sim.run_until(sample_t[next_sample]);
    else
      sim.advance();
    const auto& s = sim.state();
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      const auto& x = s.fluid.r[i];
      if (x[0] < tank.min[0] || x[0] > tank.max[0] || x[1] < tank.min[1]) ++crossings;
    }
    const double front = sim.measure().front;
    if (next_sample < 3 && std::abs(s.t - sample_t[next_sample]) < 1e-9) {
      const double err = (front - sphysics[next_sample]) / sphysics[next_sample];
      MESSAGE("t = " << s.t << " s: front " << front << " m, SPHysics " << sphysics[next_sample] << " m (" << 100 * err
                     << "%)");
      CHECK(std::abs(err) < 0.05);
      ++next_sample;
    }
    if (arrival < 0 && front >= 3.96) {
      arrival = prev_t + (s.t - prev_t) * (3.96 - prev_front) / (front - prev_front);
      MESSAGE("front reaches x = 3.96 m at t = " << arrival << " s (SPHysics 0.729 s)");
    }
    prev_t = s.t;
    prev_front = front;
  }
  CHECK(arrival >= 0.70);
  CHECK(arrival <= 0.80);
  CHECK(crossings == 0);
  CHECK(sim.state().lost.size() == 0);
  CHECK(sim.state().fluid.size() == n0);
}
