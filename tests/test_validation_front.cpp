// A coarse version of a validation case in the test suite: Koshizuka & Oka's collapse
// (configs/koshizuka_oka.yaml) at L/dx = 25 (1,250 fluid particles, a few seconds), its
// joined front against their data (configs/reference/koshizuka_oka_1996_front.csv, a copy of
// ../shared/reference's) at every data point from T = 0.38 to 3.1.
// Tolerance: at this resolution the front runs up to 20% ahead of the data (the release
// at once against the experiment's plate, docs/validation.md; L/50 is as far ahead), so
// each point must lie between 8% behind (the front is a particle centre, half a spacing,
// 2% of L, inside the fluid's edge) and 30% ahead. A front that never leaves the column,
// runs at the wrong speed (gravity or pressure off by a factor), or stalls fails it.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

TEST_CASE("Koshizuka & Oka at L/25: the front follows the experiment") {
  const double L = 0.146, g = 9.81, dx = L / 25, half = 0.5 * dx;
  // The validation scenes' geometry at another dx (apps/validate/cases.py, column_sets).
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/koshizuka_oka.yaml",
                                 {fmt::format("dx={}", dx), fmt::format("geometry.tank.min=[{},{}]", -half, -half),
                                  fmt::format("geometry.tank.max=[{},{}]", 4 * L + half, 0.4),
                                  fmt::format("geometry.fluid_blocks[0].min=[{},{}]", half, half),
                                  fmt::format("geometry.fluid_blocks[0].max=[{},{}]", L - half, 2 * L - half)});
  std::ifstream in(std::string(SPH_SOURCE_DIR) + "/configs/reference/koshizuka_oka_1996_front.csv");
  REQUIRE(in);
  std::vector<double> T, Z;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
    std::istringstream row(line);
    double t = 0, z = 0;
    char comma = 0;
    row >> t >> comma >> z;
    if (t > 0.3) T.push_back(t), Z.push_back(z);
  }
  REQUIRE(T.size() == 8);
  Simulation<2> sim(scene);
  const double tscale = std::sqrt(2 * g / L);
  double worst_ahead = -1, worst_behind = 1;
  for (std::size_t k = 0; k < T.size(); ++k) {
    sim.run_until(T[k] / tscale);
    const double z = sim.measure().front_joined / L;
    const double err = (z - Z[k]) / Z[k];
    MESSAGE("T = " << T[k] << ": Z = " << z << ", experiment " << Z[k] << " (" << 100 * err << "%)");
    worst_ahead = std::max(worst_ahead, err);
    worst_behind = std::min(worst_behind, err);
  }
  CHECK(worst_ahead < 0.30);
  CHECK(worst_behind > -0.08);
}
