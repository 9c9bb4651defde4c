// The wall models (slot `boundary`), each against what a wall must do:
// - the wall normals of a tank, from its geometry: unit, into the fluid, and the surface
//   point they lead to lies on the wall surface (2D and 3D);
// - a particle thrown at the floor and at a side wall at 5 m/s does not cross it;
// - a still tank keeps every particle inside its walls for 2 s; with mDBC the still-water
//   pressure 2 dx above the floor (its wall surface) is within 3% of rho0 g (z_s - z);
// - mDBC: the fluid-wall gap is smaller than with DBC.
// Repulsive walls are a single row of wall particles (geometry.tank.layers = 1).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "core/registry/registry.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

std::vector<std::string> wall_overrides(const std::string& model) {
  return builtin_registry().overrides_choosing("boundary", model);
}

// A block of water (width x height, m; 0 x 0: one particle) thrown at velocity v inside a
// 0.6 m x 0.6 m tank; the domain reaches 2 m up so that a splash stays in it.
std::string thrown_block(double vx, double vz, double x0, double width, double height) {
  return "schema_version: 1\nname: thrown\ndimension: 2\ndx: 0.01\nh_over_dx: 1.3\nlattice: cubic\n"
         "fluid: {rho0: 1000, c0: 50}\n"
         "domain: {min: [-0.1, -0.1], max: [0.7, 2.0]}\n"
         "geometry:\n  tank: {min: [0.0, 0.0], max: [0.6, 0.6], layers: 2}\n"
         "  fluid_blocks:\n    - {min: [" +
         std::to_string(x0) + ", 0.1], max: [" + std::to_string(x0 + width) + ", " + std::to_string(0.1 + height) +
         "], velocity: [" + std::to_string(vx) + ", " + std::to_string(vz) +
         "]}\n"
         "physics:\n  viscosity: {type: artificial, alpha: 0.1}\n  density_filter: none\n"
         "end_time: 0.3\noutput: {frames: false}\n";
}

// Still water 0.28 m deep in a 0.5 m wide tank on the thesis' discretisation (bcc lattice,
// h = 1.3 dx, two wall rows): where DBC holds the fluid off the wall.
const char* kStillBcc =
    "schema_version: 1\nname: still_bcc\ndimension: 2\ndx: 0.02\nh_over_dx: 1.3\nlattice: bcc\n"
    "fluid: {rho0: 1000, c0_coefficient: 10}\n"
    "geometry:\n  tank: {min: [0.0, 0.0], max: [0.5, 0.5], layers: 2}\n"
    "  fluid_blocks:\n    - {min: [0.02, 0.02], max: [0.48, 0.3]}\n"
    "physics:\n  viscosity: {type: artificial, alpha: 0.1}\n  density_filter: {type: mls, every: 30}\n"
    "end_time: 1.0\noutput: {frames: false}\n";

}  // namespace

TEST_CASE("wall normals of a tank point into the fluid and lead to its wall surface") {
  const double dx = 0.02, off = 0.5 * dx;
  SUBCASE("2D, three bcc rows") {
    Box tank;
    tank.min = {0.0, 0.0, 0};
    tank.max = {1.0, 1.0, 0};
    const VecArray<2> walls = tank_wall_points<2>(tank, 3, dx, "bcc");
    const VecArray<2> surf = tank_wall_surface<2>(walls, tank, off);
    int floor = 0, side = 0, corner = 0;
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Vec<2> r = walls[i], s = surf[i], n = s.normalized();
      const Vec<2> q = r + s;  // on the surface: x = off or 1 - off (side), or z = off (floor)
      const bool on_side = std::abs(q[0] - off) < 1e-12 || std::abs(q[0] - (1.0 - off)) < 1e-12;
      const bool on_floor = std::abs(q[1] - off) < 1e-12;
      CHECK((on_side || on_floor));
      CHECK(q[0] >= off - 1e-12);  // not behind the surface
      CHECK(q[0] <= 1.0 - off + 1e-12);
      CHECK(q[1] >= off - 1e-12);
      if (r[0] > 0 && r[0] < 1.0) {  // under the fluid: the floor, normal up
        CHECK(n[1] == doctest::Approx(1.0));
        ++floor;
      } else if (r[1] > 0) {  // beside the fluid: a side wall, normal inwards
        CHECK(n[0] == doctest::Approx(r[0] <= 0 ? 1.0 : -1.0));
        CHECK(std::abs(n[1]) < 1e-12);
        ++side;
      } else {  // under and beside: towards the surface's corner
        CHECK(n[0] * (r[0] <= 0 ? 1.0 : -1.0) > 0);
        CHECK(n[1] > 0);
        ++corner;
      }
    }
    CHECK(floor > 0);
    CHECK(side > 0);
    CHECK(corner > 0);
  }
  SUBCASE("3D, one cubic row") {
    Box tank;
    tank.min = {0.0, 0.0, 0.0};
    tank.max = {0.2, 0.2, 0.2};
    const VecArray<3> walls = tank_wall_points<3>(tank, 1, dx, "cubic");
    const VecArray<3> surf = tank_wall_surface<3>(walls, tank, off);
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Vec<3> r = walls[i], n = surf[i].normalized();
      CHECK(surf[i].norm() >= off - 1e-12);
      if (r[0] > 0 && r[0] < 0.2 && r[1] > 0 && r[1] < 0.2) CHECK(n[2] == doctest::Approx(1.0));
      if (r[2] > 0 && r[1] > 0 && r[1] < 0.2 && r[0] <= 0) CHECK(n[0] == doctest::Approx(1.0));
    }
  }
  SUBCASE("a wall particle inside the surface is refused") {
    Box tank;
    tank.min = {0.0, 0.0, 0};
    tank.max = {1.0, 1.0, 0};
    const VecArray<2> inside{Vec<2>(0.5, 0.5)};
    CHECK_THROWS_AS(tank_wall_surface<2>(inside, tank, off), std::invalid_argument);
  }
}

// One particle thrown from 0.1 m away at 5 m/s, checked every 5 ms for 0.15 s: it must
// stay on the fluid's side of the wall's inner row (a block of water thrown the same way:
// see docs/physics.md for mDBC's corner).
TEST_CASE("every wall model: a particle thrown at a wall at 5 m/s does not cross it") {
  for (const auto& model : builtin_registry().names("boundary")) {
    CAPTURE(model);
    struct Throw {
      std::string at;
      double vx, vz, x0;
    };
    for (const Throw& th : {Throw{"floor", 0.0, -5.0, 0.3}, Throw{"right wall", 5.0, 0.0, 0.5}}) {
      CAPTURE(th.at);
      const Scene scene =
          load_scene_text(thrown_block(th.vx, th.vz, th.x0, 0.0, 0.0), "thrown.yaml", wall_overrides(model));
      Simulation<2> sim(scene);
      REQUIRE(sim.state().fluid.size() == 1);
      double lowest = 1e9, rightmost = -1e9;
      for (int k = 1; k <= 30 && sim.state().fluid.size() == 1; ++k) {
        sim.run_until(0.005 * k);
        lowest = std::min(lowest, sim.state().fluid.r[0][1]);
        rightmost = std::max(rightmost, sim.state().fluid.r[0][0]);
      }
      MESSAGE(model << " at the " << th.at << ": lowest z " << lowest << " m, rightmost x " << rightmost
                    << " m (wall rows at z = 0, x = 0.6), speed at 0.15 s " << sim.measure().max_speed << " m/s, "
                    << sim.state().step << " steps");
      CHECK(sim.state().lost.size() == 0);
      CHECK(lowest > 0.0);     // above the floor's inner wall row
      CHECK(rightmost < 0.6);  // left of the right wall's
    }
  }
}

// configs/still_tank.yaml (cubic lattice, h = 2 dx, three wall rows; one for repulsive
// walls). From 1 s to 2 s the pressure 2 dx above the floor (above its wall surface, half a
// spacing over the inner wall row) is compared with rho0 g (z_s - z), z_s the free surface
// (the top row plus half a spacing) over the middle of the tank.
TEST_CASE("every wall model: a still tank keeps its particles for 2 s; mDBC's pressure near the floor") {
  for (const auto& model : builtin_registry().names("boundary")) {
    CAPTURE(model);
    const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml", wall_overrides(model));
    Simulation<2> sim(scene);
    const std::size_t n0 = sim.state().fluid.size();
    const double dx = scene.dx, z = scene.floor_z() + 0.5 * dx + 2.0 * dx;
    double worst_p = 0;
    for (int k = 5; k <= 10; ++k) {
      sim.run_until(0.2 * k);
      const auto& f = sim.state().fluid;
      double top = -1;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f.r[i][0] > 0.3 && f.r[i][0] < 0.7) top = std::max(top, f.r[i][1]);
      const double p_hydro = scene.rho0 * 9.81 * (top + 0.5 * dx - z);
      worst_p = std::max(worst_p, std::abs(sim.pressure_at(Vec<2>(0.5, z)) - p_hydro) / p_hydro);
    }
    const auto& f = sim.state().fluid;
    double lowest = 1e9, left = 1e9, right = -1e9;
    for (std::size_t i = 0; i < f.size(); ++i) {
      lowest = std::min(lowest, f.r[i][1]);
      left = std::min(left, f.r[i][0]);
      right = std::max(right, f.r[i][0]);
    }
    MESSAGE(model << ": after 2 s " << f.size() << " of " << n0 << " particles, x in [" << left << ", " << right
                  << "] m, lowest z " << lowest << " m, max speed " << sim.measure().max_speed
                  << " m/s; worst pressure error at z = " << z << " m from 1 to 2 s: " << 100 * worst_p << "%");
    CHECK(f.size() == n0);
    CHECK(sim.state().lost.size() == 0);
    CHECK(lowest > 0.0);
    CHECK(left > 0.0);
    CHECK(right < 1.0);
    if (model == "mdbc") CHECK(worst_p < 0.03);
  }
}

// The gap: on the thesis' discretisation (kStillBcc) DBC holds the lowest fluid row about
// one lattice spacing above its inner wall row; mDBC lets it settle onto the wall surface.
TEST_CASE("mDBC closes DBC's gap between fluid and wall") {
  auto gap = [](const std::string& model) {
    const Scene scene = load_scene_text(kStillBcc, "still_bcc.yaml", wall_overrides(model));
    Simulation<2> sim(scene);
    double sum = 0;
    for (int k = 6; k <= 10; k += 2) {  // the mean height of the lowest row over the middle, at 0.6, 0.8, 1 s
      sim.run_until(0.1 * k);
      const auto& f = sim.state().fluid;
      double low_sum = 0;
      int low_n = 0;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f.r[i][0] > 0.1 && f.r[i][0] < 0.4 && f.r[i][1] < scene.floor_z() + 1.25 * scene.dx) {
          low_sum += f.r[i][1];
          ++low_n;
        }
      REQUIRE(low_n > 0);
      sum += low_sum / low_n - scene.floor_z();
    }
    return sum / 3.0;
  };
  const double dbc = gap("dbc"), mdbc = gap("mdbc");
  MESSAGE("mean height of the lowest fluid row above the inner wall row, 0.6-1 s: DBC " << dbc / 0.02 << " dx, mDBC "
                                                                                        << mdbc / 0.02 << " dx");
  CHECK(mdbc < dbc - 0.1 * 0.02);  // by more than a tenth of dx
}

// SPHysics' Case1 integrates wall density every 15th step only: the steps that do must
// find the wall -> fluid lists even when the neighbour lists were built in a step that
// does not (lists are kept over several steps). Wall densities change in those steps
// only, and the dam break runs (it once read a list that was never built).
TEST_CASE("dbc with density_every 15: wall densities change every 15th step, on kept lists") {
  const Scene scene =
      load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml", {"physics.boundary.density_every=15"});
  Simulation<2> sim(scene);
  auto wall_density_by_id = [&] {
    const auto& w = sim.state().walls;
    std::vector<double> rho(w.size() + sim.state().fluid.size());
    for (std::size_t i = 0; i < w.size(); ++i) rho[w.id[i]] = w.rho[i];
    return rho;
  };
  int changed_off_step = 0, changed_on_step = 0;
  for (int k = 0; k < 300; ++k) {
    const auto before = wall_density_by_id();
    const long step = sim.state().step;  // the step now taken is step + 1
    sim.advance();
    const bool changed = wall_density_by_id() != before;
    if ((step + 1) % 15 == 0)
      changed_on_step += changed ? 1 : 0;
    else
      changed_off_step += changed ? 1 : 0;
  }
  CHECK(changed_off_step == 0);
  CHECK(changed_on_step == 20);
  CHECK(sim.times().list_builds < 300);  // the lists were kept over steps
}
