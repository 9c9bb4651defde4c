// The measurements a scene declares (docs/scenes.md, measurements), on states whose
// answer is known:
// - joined front: a droplet beyond the gap is not the front, a chain of close particles is;
// - a still, hydrostatic tank (configs/still_tank.yaml at t = 0): a pressure probe reads
//   rho0 g (depth) within 3% at mid-depth and NaN in the air above; the force on the floor
//   is the water's weight and the force on a side wall the hydrostatic 1/2 rho0 g H^2, each
//   within 5% (the wall pressure of dynamic boundary particles carries it: a wrong sign, a
//   missing pair term or a double count is off by 50% or more); the free surface is the top
//   row and nothing else;
// - water-level gauges (core/measure/water_level.hpp): the line kernel of every kernel
//   integrates to 1 across the line (1D and 2D cross-sections, 1e-4: the quadrature's);
//   a gauge in the still tank reads the fluid volume per unit area of the lattice column
//   under it within 1%, in 2D and in a 3D tank (the lattice sum of the line kernel is not
//   its integral: 0.05% off at h = 2 dx in 2D, 0.5% at h = 1.3 dx in 3D); a gauge on dry floor or with its foot
//   above the water reads 0;
// - series.csv of a run carries the probe, gauge and force columns, NaN for a probe in
//   the air.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <doctest/doctest.h>

#include "core/measure/front.hpp"
#include "core/measure/water_level.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"
#include "plugins/kernels/kernel.hpp"

using namespace sph;

TEST_CASE("joined front: droplets beyond the gap are ignored") {
  CHECK(joined_front({0.0, 0.01, 0.02, 0.03, 0.5}, 0.05) == doctest::Approx(0.03));
  CHECK(joined_front({0.5, 0.03, 0.0, 0.02, 0.01}, 0.05) == doctest::Approx(0.03));  // any order
  CHECK(joined_front({0.0, 0.04, 0.08, 0.12}, 0.05) == doctest::Approx(0.12));       // a chain is joined
  CHECK(std::isnan(joined_front({}, 0.05)));
}

namespace {
// configs/still_tank.yaml: water 0.48 m deep (fluid particles to z = 0.5 m, the wall
// surface 0.01 m below the first row) in a tank 1 m wide, tank inner rows at 0 and 1 m.
Scene still_tank_with_measurements() {
  return load_scene(std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml",
                    {"measurements.probes=[{name: mid, position: [0.5, 0.25]}, {name: air, position: [0.5, 0.9]}]",
                     "measurements.gauges=[{name: centre, position: [0.5, 0.01]}, {name: high, position: [0.5, 0.7]}]",
                     "measurements.forces=[{name: floor, min: [-0.1, -0.1], max: [1.1, 0.005]}, "
                     "{name: left, min: [-0.1, 0.005], max: [0.005, 1.1]}]",
                     "end_time=0.01", "output.series_interval=0.005", "output.frames=false"});
}
}  // namespace

TEST_CASE("probes, wall forces and free surface of a hydrostatic tank") {
  const Scene scene = still_tank_with_measurements();
  Simulation<2> sim(scene);
  const double g = 9.81, rho0 = scene.rho0;
  const auto& f = sim.state().fluid;
  double top = -1, weight = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    top = std::max(top, f.r[i][1]);
    weight += f.m[i] * g;
  }
  // The initial state is hydrostatic from the top row (p = rho0 g (top - z)); the wall
  // surfaces lie dx/2 inside the inner wall rows (cubic rows, dx apart).
  const double floor_surface = 0.5 * scene.dx;
  const auto samples = sim.sample();
  REQUIRE(samples.probe_p.size() == 2);
  REQUIRE(samples.force.size() == 2);
  const double p_mid = rho0 * g * (top - 0.25);
  MESSAGE("probe at mid-depth " << samples.probe_p[0] << " Pa, hydrostatic " << p_mid << " Pa");
  CHECK(std::abs(samples.probe_p[0] - p_mid) < 0.01 * p_mid);
  CHECK(std::isnan(samples.probe_p[1]));

  const double depth = top - floor_surface;
  const double side = 0.5 * rho0 * g * depth * depth;
  MESSAGE("floor force (" << samples.force[0][0] << ", " << samples.force[0][1] << ") N/m, weight " << weight
                          << " N/m; left wall " << samples.force[1][0] << " N/m, hydrostatic " << side << " N/m");
  CHECK(samples.force[0][1] == doctest::Approx(-weight).epsilon(0.05));  // pushed down
  CHECK(std::abs(samples.force[0][0]) < 1e-6 * weight);                  // symmetric tank
  CHECK(samples.force[1][0] == doctest::Approx(-side).epsilon(0.05));    // pushed outwards (-x)

  const VecArray<2> free = sim.free_surface();
  std::size_t top_row = 0;
  for (std::size_t i = 0; i < f.size(); ++i) top_row += f.r[i][1] > top - 0.1 * scene.dx ? 1 : 0;
  std::size_t below = 0;
  for (const auto& x : free) below += x[1] < top - 1.5 * scene.dx ? 1 : 0;
  MESSAGE(free.size() << " free-surface particles, top row " << top_row << ", " << below << " lower");
  CHECK(free.size() >= top_row);
  CHECK(free.size() <= 2 * top_row);  // the top row, and at most the one under it
  CHECK(below == 0);
}

TEST_CASE("series.csv carries the probe and force columns") {
  const Scene scene = still_tank_with_measurements();
  const auto dir = std::filesystem::temp_directory_path() / "sph_test_measurements";
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.output_dir = dir;
  options.progress = false;
  REQUIRE(run_scene(scene, options) == 0);
  std::ifstream in(dir / "series.csv");
  std::string comment, header, row;
  std::getline(in, comment);
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header.find(",front_joined,column_height,") != std::string::npos);
  CHECK(header.find(",p_mid,p_air,h_centre,h_high,F_floor_x,F_floor_z,F_left_x,F_left_z") != std::string::npos);
  CHECK(row.find(",nan,") != std::string::npos);  // the probe in the air
  std::filesystem::remove_all(dir);
}

namespace {

// The fluid volume per unit area of the lattice column nearest the gauge's foot: the
// particles within dx/2 of the vertical line, sum V / dx^(D-1); what the gauge must read.
template <int D>
double column_volume(const ParticleSet<D>& f, const Vec<D>& foot, double dx) {
  double v = 0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    bool in = f.r[j][D - 1] >= foot[D - 1];
    for (int d = 0; d < D - 1; ++d) in = in && std::abs(f.r[j][d] - foot[d]) < 0.5 * dx;
    if (in) v += f.m[j] / f.rho[j];
  }
  return v / std::pow(dx, D - 1);
}
}  // namespace

TEST_CASE("gauges: the line kernel integrates to 1 across the line") {
  const double h = 0.026;
  auto check = [&](auto dim, const auto& k) {
    constexpr int D = decltype(dim)::value;
    // Composite Simpson over s in [0, support], 2000 panels.
    const int n = 2000;
    const double ds = k.support / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double s = i * ds, wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const double across = D == 2 ? 2.0 : 2.0 * std::numbers::pi * s;  // the line (2D) or plane (3D) across
      sum += wgt * across * line_kernel(k, s);
    }
    sum *= ds / 3.0;
    MESSAGE(D << "D " << std::string(k.kName) << ": integral across the line 1 + " << sum - 1.0);
    CHECK(std::abs(sum - 1.0) < 1e-4);
    CHECK(line_kernel(k, k.support) == 0.0);
  };
  each_kernel<2>(h, [&](const auto& k) { check(std::integral_constant<int, 2>{}, k); });
  each_kernel<3>(h, [&](const auto& k) { check(std::integral_constant<int, 3>{}, k); });
}

TEST_CASE("gauges read the depth of a still tank, 2D and 3D") {
  {
    const Scene scene = still_tank_with_measurements();
    Simulation<2> sim(scene);
    const auto samples = sim.sample();
    REQUIRE(samples.gauge_h.size() == 2);
    const double expect = column_volume<2>(sim.state().fluid, Vec<2>(0.5, 0.01), scene.dx);
    MESSAGE("2D gauge " << samples.gauge_h[0] << " m, lattice column " << expect << " m");
    CHECK(std::abs(samples.gauge_h[0] - expect) < 0.01 * expect);
    CHECK(samples.gauge_h[1] == 0.0);  // its foot above the water
  }
  // 3D: 0.2 m of water (10 layers) in a 0.4 m x 0.4 m tank, a gauge on a lattice column at the
  // centre and one
  // on a dry floor beside the water.
  const Scene scene = load_scene_text(R"(schema_version: 1
name: gauge_3d
dimension: 3
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid: {rho0: 1000, c0: 20}
gravity: [0, 0, -9.81]
geometry:
  tank: {min: [-0.01, -0.01, -0.01], max: [0.61, 0.41, 0.3], layers: 2}
  fluid_blocks:
    - {min: [0.01, 0.01, 0.01], max: [0.39, 0.39, 0.19]}
physics: {kernel: wendland, eos: tait, viscosity: artificial, boundary: dbc}
end_time: 0.01
output: {frames: false}
measurements:
  gauges:
    - {name: centre, position: [0.21, 0.21, 0.0]}
    - {name: dry, position: [0.55, 0.2, 0.0]}
)",
                                      "test_measurements.cpp:gauge_3d");
  Simulation<3> sim(scene);
  const auto samples = sim.sample();
  REQUIRE(samples.gauge_h.size() == 2);
  const double expect = column_volume<3>(sim.state().fluid, Vec<3>(0.21, 0.21, 0.0), scene.dx);
  MESSAGE("3D gauge " << samples.gauge_h[0] << " m, lattice column " << expect << " m");
  CHECK(expect == doctest::Approx(0.2).epsilon(0.01));
  CHECK(std::abs(samples.gauge_h[0] - expect) < 0.01 * expect);
  CHECK(samples.gauge_h[1] == 0.0);
}
