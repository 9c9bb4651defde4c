// Neighbour lists kept over steps (Verlet lists, core/sim/simulation_impl.hpp,
// lists_still_hold): at the end of every step of a coarse box dam break, every fluid-fluid
// and fluid-wall pair within the kernel's support is in the lists the step used, checked
// against brute force over all pairs. The lists must also have been kept in steps where
// some particle had moved more than half the skin since the build: there only the bound
// on how far two particles can have closed in (the diameter of the displacements, not
// twice the largest one) keeps them, and the brute force shows that it was right to.
// Pressure probes, which find their particles through the build's grid cells, must read
// what brute force gives.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <variant>
#include <vector>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

// The pressure a probe at x should read: Shepard-normalised over all fluid particles within
// the support, by brute force.
double brute_pressure(const Simulation<2>& sim, const Vec<2>& x, double support2) {
  const auto& f = sim.state().fluid;
  double num = 0, den = 0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double r2 = (x - f.r[j]).squaredNorm();
    if (r2 >= support2) continue;
    const double wv =
        std::visit([&](const auto& k) { return k.w(std::sqrt(r2)); }, sim.model().kernel) * f.m[j] / f.rho[j];
    num += f.p[j] * wv, den += wv;
  }
  return num / den;
}

bool reads_right(const Simulation<2>& sim, const Vec<2>& x, double support2) {
  const double expected = brute_pressure(sim, x, support2);
  return std::abs(sim.pressure_at(x) - expected) <= 1e-9 * std::max(1.0, std::abs(expected));
}

}  // namespace

TEST_CASE("kept neighbour lists hold every pair within the support, also beyond half the skin") {
  // dx = 0.06 m: 1,100 fluid particles; to 0.6 s the tongue runs along the floor at up to
  // about 5 m/s while the column behind it falls.
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml", {"dx=0.06"});
  Simulation<2> sim(scene);
  const double support2 = std::visit([](const auto& k) { return k.support2; }, sim.model().kernel);
  const auto& s = sim.state();
  const std::size_t n_all = s.fluid.size() + s.walls.size();
  std::vector<Vec<2>> before(n_all);  // fluid positions by id before the step
  for (std::size_t i = 0; i < s.fluid.size(); ++i) before[s.fluid.id[i]] = s.fluid.r[i];
  std::vector<Vec<2>> at_build = before;  // the same at the lists' build (a build in the constructor saw these)
  long steps = 0, kept_beyond_half_skin = 0, missing = 0, wrong_probes = 0;
  while (s.t < 0.6) {
    for (std::size_t i = 0; i < s.fluid.size(); ++i) before[s.fluid.id[i]] = s.fluid.r[i];
    const long builds = sim.times().list_builds;
    sim.advance();
    ++steps;
    if (sim.times().list_builds != builds) at_build = before;  // built at the step's start
    double moved = 0;
    for (std::size_t i = 0; i < s.fluid.size(); ++i)
      moved = std::max(moved, (s.fluid.r[i] - at_build[s.fluid.id[i]]).norm());
    if (moved > 0.5 * s.skin) ++kept_beyond_half_skin;
    // Point queries through the build's grid cells (pressure probes; mDBC's ghost nodes do
    // the same) against brute force, at 16 points spread over the fluid.
    for (std::size_t q = 0; q < 16; ++q) {
      const Vec<2> x = s.fluid.r[(q * 7919) % s.fluid.size()] + Vec<2>(0.3 * scene.dx, 0.2 * scene.dx);
      if (!reads_right(sim, x, support2)) ++wrong_probes;
    }
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      std::set<std::uint32_t> fluid_listed, wall_listed;
      for (std::uint32_t q = s.fluid_fluid.begin(i); q < s.fluid_fluid.end(i); ++q)
        fluid_listed.insert(s.fluid_fluid.at(i, q));
      for (std::uint32_t q = s.fluid_walls.begin(i); q < s.fluid_walls.end(i); ++q)
        wall_listed.insert(s.fluid_walls.at(i, q));
      for (std::size_t j = 0; j < s.fluid.size(); ++j)
        if (j != i && (s.fluid.r[i] - s.fluid.r[j]).squaredNorm() < support2 &&
            !fluid_listed.count(static_cast<std::uint32_t>(j)))
          ++missing;
      for (std::size_t j = 0; j < s.walls.size(); ++j)
        if ((s.fluid.r[i] - s.walls.r[j]).squaredNorm() < support2 && !wall_listed.count(static_cast<std::uint32_t>(j)))
          ++missing;
    }
  }
  MESSAGE(steps << " steps, " << sim.times().list_builds << " list builds, " << kept_beyond_half_skin
                << " steps on lists kept while a particle had moved more than half the skin");
  CHECK(missing == 0);
  CHECK(wrong_probes == 0);
  CHECK(kept_beyond_half_skin > 0);
  CHECK(sim.times().list_builds < steps / 2);
}

// A flow moving as a whole closes no pair, so the pair bound alone would keep its lists for
// ever; but point queries through the build's grid cells (pressure probes, mDBC's ghost
// nodes) miss particles that have left their cells' reach. Every particle moved by 1.2
// skins at once: the next evaluation must rebuild, and a probe then reads what brute force
// gives.
TEST_CASE("a flow moved as a whole by more than the skin gets new lists: probes read right") {
  const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml", {"dx=0.06"});
  Simulation<2> sim(scene);
  for (int k = 0; k < 20; ++k) sim.advance();
  auto& s = sim.state();
  const long builds = sim.times().list_builds;
  const Vec<2> shift(1.2 * s.skin, 0.0);
  for (auto& x : s.fluid.r) x += shift;
  for (auto& x : s.walls.r) x += shift;
  sim.evaluate_derivatives();
  CHECK(sim.times().list_builds == builds + 1);
  const double support2 = std::visit([](const auto& k) { return k.support2; }, sim.model().kernel);
  long wrong = 0;
  for (std::size_t q = 0; q < s.fluid.size(); q += 7) {
    const Vec<2> x = s.fluid.r[q] + Vec<2>(0.45 * scene.dx, 0.0);
    if (!reads_right(sim, x, support2)) ++wrong;
  }
  CHECK(wrong == 0);
}
