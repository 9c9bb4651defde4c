// A still water tank (configs/still_tank.yaml: 2D, 0.48 m of water, hydrostatic start,
// dynamic boundary walls) must stay still and hydrostatic. From 0.5 s (after settling)
// to 2 s, every 0.1 s: the largest speed stays below 5% of sqrt(g H), and the pressure
// interpolated at mid-depth in the middle of the tank is within 3% of rho0 g (z_s - z),
// with z_s the measured free-surface height (the top row of particles plus half a
// spacing), so the gap that dynamic boundaries leave above the floor does not matter.
#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

TEST_CASE("still water tank stays still and hydrostatic") {
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml");
  Simulation<2> sim(scene);
  const double g = 9.81, H = 0.48, rho0 = scene.rho0;
  const double speed_limit = 0.05 * std::sqrt(g * H);
  const std::size_t n0 = sim.state().fluid.size();
  double worst_speed = 0, worst_p_error = 0;
  for (int k = 5; k <= 20; ++k) {
    const double t = 0.1 * k;
    sim.run_until(t);
    const auto& f = sim.state().fluid;
    // Free surface over the middle of the tank, away from the walls.
    double top = -1;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.r[i][0] > 0.3 && f.r[i][0] < 0.7) top = std::max(top, f.r[i][1]);
    const double z_s = top + 0.5 * scene.dx;
    double bottom = 1e9;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.r[i][0] > 0.3 && f.r[i][0] < 0.7) bottom = std::min(bottom, f.r[i][1]);
    const double z_mid = 0.5 * (bottom + top);
    const double p = sim.pressure_at(Vec<2>(0.5, z_mid));
    const double p_hydro = rho0 * g * (z_s - z_mid);
    const double err = std::abs(p - p_hydro) / p_hydro;
    const Measurements m = sim.measure();
    MESSAGE("t = " << t << " s: max speed " << m.max_speed << " m/s, z_s = " << z_s << " m, p(z = " << z_mid
                   << ") = " << p << " Pa vs " << p_hydro << " Pa (" << 100 * err << "%)");
    CHECK(m.max_speed < speed_limit);
    CHECK(err < 0.03);
    worst_speed = std::max(worst_speed, m.max_speed);
    worst_p_error = std::max(worst_p_error, err);
  }
  CHECK(sim.state().fluid.size() == n0);
  CHECK(sim.state().lost.size() == 0);
  MESSAGE("worst speed " << worst_speed << " m/s (limit " << speed_limit << "), worst pressure error "
                         << 100 * worst_p_error << "%");
}
