// A still water tank (configs/still_tank.yaml: 0.48 m of water, hydrostatic start,
// dynamic boundary walls) must stay still and hydrostatic: in 2D the scene itself; in 3D
// the same scene (same physics, every plugin and parameter) with dimension 3 and a
// smaller tank, 0.22 m x 0.22 m with 0.12 m of water (10 x 10 x 7 particles), so the test
// stays short. Every 0.1 s after settling (2D: 0.5 s to 2 s; 3D: 0.5 s to 1 s, the
// smaller 3D tank settling no sooner: 3.5% pressure error at 0.3 s, 1.3% at 0.5 s): the
// largest speed stays below 5% of sqrt(g H), and the pressure interpolated at mid-depth in
// the middle of the tank is within 3% of rho0 g (z_s - z), with z_s the measured
// free-surface height (the top row of particles plus half a spacing), so the gap that
// dynamic boundaries leave above the floor does not matter.
#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

// Runs `scene` and checks it every 0.1 s from t0 to t1. `mid_lo`, `mid_hi`: the horizontal
// extent (every axis but the last) of the middle of the tank, away from the walls, where
// the free surface is measured; H the water depth.
template <int D>
void check_still(const Scene& scene, double H, double t0, double t1, double mid_lo, double mid_hi) {
  Simulation<D> sim(scene);
  const double g = 9.81, rho0 = scene.rho0;
  const double speed_limit = 0.05 * std::sqrt(g * H);
  const std::size_t n0 = sim.state().fluid.size();
  auto in_middle = [&](const Vec<D>& x) {
    for (int d = 0; d < D - 1; ++d)
      if (!(x[d] > mid_lo && x[d] < mid_hi)) return false;
    return true;
  };
  double worst_speed = 0, worst_p_error = 0;
  for (int k = static_cast<int>(std::lround(10 * t0)); k <= static_cast<int>(std::lround(10 * t1)); ++k) {
    const double t = 0.1 * k;
    sim.run_until(t);
    const auto& f = sim.state().fluid;
    // Free surface over the middle of the tank, away from the walls.
    double top = -1, bottom = 1e9;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (in_middle(f.r[i])) {
        top = std::max(top, f.r[i][D - 1]);
        bottom = std::min(bottom, f.r[i][D - 1]);
      }
    const double z_s = top + 0.5 * scene.dx;
    const double z_mid = 0.5 * (bottom + top);
    Vec<D> probe = Vec<D>::Constant(0.5 * (mid_lo + mid_hi));
    probe[D - 1] = z_mid;
    const double p = sim.pressure_at(probe);
    const double p_hydro = rho0 * g * (z_s - z_mid);
    const double err = std::abs(p - p_hydro) / p_hydro;
    const Measurements m = sim.measure();
    MESSAGE(D << "D t = " << t << " s: max speed " << m.max_speed << " m/s, z_s = " << z_s << " m, p(z = " << z_mid
              << ") = " << p << " Pa vs " << p_hydro << " Pa (" << 100 * err << "%)");
    CHECK(m.max_speed < speed_limit);
    CHECK(err < 0.03);
    worst_speed = std::max(worst_speed, m.max_speed);
    worst_p_error = std::max(worst_p_error, err);
  }
  CHECK(sim.state().fluid.size() == n0);
  CHECK(sim.state().lost.size() == 0);
  MESSAGE(D << "D worst speed " << worst_speed << " m/s (limit " << speed_limit << "), worst pressure error "
            << 100 * worst_p_error << "%");
}

const std::string kScene = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";

}  // namespace

TEST_CASE("still water tank stays still and hydrostatic") {
  check_still<2>(load_scene(kScene), 0.48, 0.5, 2.0, 0.3, 0.7);
}

TEST_CASE("3D: still water tank stays still and hydrostatic") {
  // Inner wall rows at x, y = 0 and 0.22 m, floor at z = 0; fluid one dx from each, z
  // 0.02 to 0.14 m (H = 0.12 m, as 2D's 0.48 m is 0.02 to 0.5 m); the middle: x, y in
  // (0.06, 0.16) m, 1.5 h or more from the side walls. c0 = 10 sqrt(g H) as in the scene.
  const Scene scene = load_scene(
      kScene, {"dimension=3", "geometry.tank.min=[0, 0, 0]", "geometry.tank.max=[0.22, 0.22, 0.3]",
               "geometry.fluid_blocks[0].min=[0.02, 0.02, 0.02]", "geometry.fluid_blocks[0].max=[0.20, 0.20, 0.14]"});
  check_still<3>(scene, 0.12, 0.5, 1.0, 0.06, 0.16);
}
