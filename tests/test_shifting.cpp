// Particle shifting (plugins/shifting/shifting.hpp, slot `shifting`):
// - unit, in 2D and in 3D: on a square lattice block (21 x 21; 3D: 11 x 11 x 11, no walls,
//   no gravity, uniform velocity) an interior particle has grad C = 0 and is not shifted,
//   its div r is D to the lattice sum's error; the top row (div r below the threshold,
//   1.5 in 2D, 2.75 in 3D) is not shifted; a displaced interior particle is shifted by
//   exactly -A h |v| dt grad C (checked against a brute-force sum over all particles) back
//   toward its lattice site; a large shift is scaled to the bound; a displaced particle in
//   the second row (near the free surface) moves along the surface only;
// - periodic halo: a doubly periodic lattice in uniform motion (every particle crosses the
//   faces) is a lattice at every step, so nothing may be shifted and nothing is surface;
// - the still tank (configs/still_tank.yaml at dx = 0.04 m, to 1 s) with shifting stays as still as without;
// - the coarse box dam break (the option matrix' case, dx = 0.04 m) to t = 0.6 s: the
//   coefficient of variation of the nearest-neighbour distance of bulk fluid particles
//   (not on and not within 2h of the free surface) is lower with shifting.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"
#include "plugins/shifting/shifting.hpp"
#include "tests/test_state_setup.hpp"

using namespace sph;

namespace {

constexpr const char* kBlock = R"(schema_version: 1
name: shifting_block
dimension: 2
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid: {rho0: 1000, c0: 20}
gravity: [0, 0]
domain: {min: [-1, -1], max: [2, 2]}
geometry:
  fluid_blocks:
    - {min: [0.0, 0.0], max: [0.4, 0.4]}
physics:
  viscosity: none
  shifting: fickian
end_time: 1.0
output: {frames: false}
)";

// kBlock in 3D: a 0.2 m cube (11^3 particles), the same physics.
std::string block_3d() {
  return test::replaced(kBlock,
                        {{"dimension: 2", "dimension: 3"},
                         {"gravity: [0, 0]", "gravity: [0, 0, 0]"},
                         {"{min: [-1, -1], max: [2, 2]}", "{min: [-1, -1, -1], max: [2, 2, 2]}"},
                         {"{min: [0.0, 0.0], max: [0.4, 0.4]}", "{min: [0.0, 0.0, 0.0], max: [0.2, 0.2, 0.2]}"}});
}

template <int D>
const FickianShifting<D>& fickian(const Simulation<D>& sim) {
  const auto* p = dynamic_cast<const FickianShifting<D>*>(sim.model().shifting.get());
  REQUIRE(p != nullptr);
  return *p;
}

template <int D>
std::size_t index_of(const State<D>& s, std::uint32_t id) {
  for (std::size_t i = 0; i < s.fluid.size(); ++i)
    if (s.fluid.id[i] == id) return i;
  FAIL("no particle with id " << id);
  return 0;
}

template <int D>
std::uint32_t id_at(const State<D>& s, const Vec<D>& x) {
  for (std::size_t i = 0; i < s.fluid.size(); ++i)
    if ((s.fluid.r[i] - x).norm() < 1e-9) return s.fluid.id[i];
  FAIL("no particle at " << x.transpose());
  return 0;
}

// The block with every particle moving at v, particle `moved` (if any) displaced by `by`;
// returns the displacement each particle gets from one shift, by id.
template <int D>
std::map<std::uint32_t, Vec<D>> shift_once(Simulation<D>& sim, const Vec<D>& v, std::int64_t moved, const Vec<D>& by) {
  State<D>& s = sim.state();
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    s.fluid.v[i] = v;
    if (static_cast<std::int64_t>(s.fluid.id[i]) == moved) s.fluid.r[i] += by;
  }
  std::map<std::uint32_t, Vec<D>> before;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) before[s.fluid.id[i]] = s.fluid.r[i];
  sim.apply_shifting();
  std::map<std::uint32_t, Vec<D>> d;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) d[s.fluid.id[i]] = s.fluid.r[i] - before[s.fluid.id[i]];
  return d;
}

// grad C of particle i by brute force over all fluid particles (Lind's tensile weight).
template <int D>
Vec<D> brute_grad_c(const Simulation<D>& sim, const Vec<D>& ri, double dp) {
  const State<D>& s = sim.state();
  return std::visit(
      [&](const auto& k) {
        Vec<D> g = Vec<D>::Zero();
        for (std::size_t j = 0; j < s.fluid.size(); ++j) {
          const Vec<D> dr = ri - s.fluid.r[j];
          const double r = dr.norm();
          if (r == 0.0 || r >= k.support) continue;
          const double fw = k.w(r) / k.w(dp);
          g += (1.0 + 0.2 * std::pow(fw, 4)) * s.fluid.m[j] / s.fluid.rho[j] * k.grad_factor(r) * dr;
        }
        return g;
      },
      sim.model().kernel);
}

}  // namespace

TEST_CASE_TEMPLATE("shifting on a lattice: no shift where grad C = 0, a displaced particle goes back", T, D2, D3) {
  constexpr int D = T::value;
  const Scene scene = D == 2 ? load_scene_text(kBlock, "test_shifting.cpp:kBlock")
                             : load_scene_text(block_3d(), "test_shifting.cpp:block_3d");
  const double dx = scene.dx, side = D == 2 ? 0.4 : 0.2;  // the block's side, m
  // Uniform velocity with every component non-zero; the block's centre; a displacement
  // with every component non-zero (small: the bound does not act).
  Vec<D> v, centre = Vec<D>::Constant(0.5 * side), small;
  if constexpr (D == 2) {
    v = Vec<D>(1.0, 0.5);
    small = Vec<D>(0.03 * dx, 0.01 * dx);
  } else {
    v = Vec<D>(1.0, -0.3, 0.5);
    small = Vec<D>(0.03 * dx, -0.02 * dx, 0.01 * dx);
  }
  SUBCASE("the undisturbed lattice") {
    Simulation<D> sim(scene);
    const auto d = shift_once<D>(sim, v, -1, Vec<D>::Zero());
    const FickianShifting<D>& sh = fickian(sim);
    const State<D>& s = sim.state();
    double worst_interior = 0, div_min = 1e9, div_max = -1e9;
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      const Vec<D> x = s.fluid.r[i];
      const bool interior = x.minCoeff() > 3 * dx - 1e-9 && x.maxCoeff() < side - 3 * dx + 1e-9;
      if (!interior) continue;
      worst_interior = std::max(worst_interior, d.at(s.fluid.id[i]).norm());
      div_min = std::min(div_min, sh.div_r()[i]);
      div_max = std::max(div_max, sh.div_r()[i]);
      CHECK(sh.grad_c()[i].norm() * scene.h < 1e-12);
    }
    MESSAGE(D << "D interior: largest shift " << worst_interior << " m, div r in [" << div_min << ", " << div_max
              << "]");
    CHECK(worst_interior < 1e-14 * dx);
    CHECK(div_min > 0.95 * D);  // D in the bulk, up to the lattice sum's error (5%)
    CHECK(div_max < 1.05 * D);
    // The top row is on the free surface: not shifted at all.
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      const Vec<D> x = s.fluid.r[i];
      if (x[D - 1] > side - 1e-9 && x.head(D - 1).minCoeff() > 0.25 * side && x.head(D - 1).maxCoeff() < 0.75 * side) {
        CHECK(sh.div_r()[i] < sh.threshold());
        CHECK(d.at(s.fluid.id[i]).norm() == 0.0);
      }
    }
    CHECK(sh.threshold() == (D == 2 ? 1.5 : 2.75));  // DualSPHysics' ShiftTFS
    CHECK(sh.stats().free_surface > 0);
    CHECK(sh.stats().shifted > 0);
  }
  SUBCASE("a displaced interior particle is shifted along -grad C, toward its site") {
    Simulation<D> sim(scene);
    const std::uint32_t id = id_at(sim.state(), centre);
    const Vec<D> by = small;
    // The formula at the positions before the shift (the neighbours move too).
    Simulation<D> ref(scene);
    ref.state().fluid.r[index_of(ref.state(), id)] += by;
    const Vec<D> g = brute_grad_c(ref, ref.state().fluid.r[index_of(ref.state(), id)], scene.dx);
    const Vec<D> expected = -2.0 * scene.h * v.norm() * sim.last_dt() * g;  // A = 2
    const auto d = shift_once(sim, v, id, by);
    const Vec<D> got = d.at(id);
    MESSAGE(D << "D displaced by " << by.transpose() << " m: shift " << got.transpose() << " m, formula "
              << expected.transpose() << " m");
    CHECK((got - expected).norm() < 1e-10 * expected.norm());
    CHECK(got.norm() > 0);
    CHECK(got.dot(by) / (got.norm() * by.norm()) < -0.9);  // back toward the site
    CHECK(got.norm() < by.norm());
  }
  SUBCASE("a large shift is scaled down to the bound, its direction kept") {
    Simulation<D> sim(scene);
    const std::uint32_t id = id_at(sim.state(), centre);
    // Far enough that the unbounded shift passes the bound (REQUIRE below): in 3D the
    // shift per displacement is about 0.6 of the 2D one, so twice as far.
    const Vec<D> by = (D == 2 ? 5.0 : 10.0) * small;
    Simulation<D> ref(scene);
    ref.state().fluid.r[index_of(ref.state(), id)] += by;
    const Vec<D> g = brute_grad_c(ref, ref.state().fluid.r[index_of(ref.state(), id)], scene.dx);
    const Vec<D> unbounded = -2.0 * scene.h * v.norm() * sim.last_dt() * g;
    const auto d = shift_once(sim, v, id, by);
    const Vec<D> got = d.at(id);
    const double bound = std::min(0.1 * dx, sim.state().skin / 6.0);
    MESSAGE(D << "D unbounded shift " << unbounded.norm() << " m, bound " << bound << " m, got " << got.norm() << " m");
    REQUIRE(unbounded.norm() > bound);
    CHECK(got.norm() == doctest::Approx(bound).epsilon(1e-12));
    CHECK(got.dot(unbounded) / (got.norm() * unbounded.norm()) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(fickian(sim).stats().capped > 0);
  }
  SUBCASE("near the free surface only the tangential part is kept") {
    Simulation<D> sim(scene);
    Vec<D> second = centre;
    second[D - 1] = side - dx;  // the second row
    const std::uint32_t id = id_at(sim.state(), second);
    Vec<D> by = Vec<D>::Zero();
    by[0] = 0.03 * dx;
    const auto d = shift_once(sim, v, id, by);
    const Vec<D> got = d.at(id);
    const FickianShifting<D>& sh = fickian(sim);
    const std::size_t i = index_of(sim.state(), id);
    MESSAGE(D << "D second row: div r " << sh.div_r()[i] << ", grad C " << sh.grad_c()[i].transpose() << " 1/m, shift "
              << got.transpose() << " m");
    CHECK(sh.div_r()[i] >= sh.threshold());  // not on the surface itself
    CHECK(got[0] < 0);                       // back toward the site, along the surface
    CHECK(std::abs(got[D - 1]) < 0.05 * std::abs(got[0]));
    CHECK(sh.stats().near_surface > 0);
  }
}

TEST_CASE("shifting across periodic faces: the moving lattice is not shifted") {
  const std::string box = std::string(kBlock).replace(std::string(kBlock).find("domain:"),
                                                      std::string("domain: {min: [-1, -1], max: [2, 2]}").size(),
                                                      "domain: {min: [0, 0], max: [0.6, 0.4], periodic: [x, z]}");
  const Scene scene =
      load_scene_text(box, "test_shifting.cpp:periodic",
                      {"geometry.fluid_blocks[0]={min: [0, 0], max: [0.6, 0.4], velocity: [1.5, -0.7]}"});
  Simulation<2> sim(scene);
  sim.run_until(0.1);
  const ShiftStats& st = fickian(sim).stats();
  MESSAGE(st.applications << " steps: largest shift " << st.max_shift << " m, " << st.free_surface
                          << " surface particle-steps");
  CHECK(sim.state().fluid.size() == 600);
  CHECK(st.free_surface == 0);
  CHECK(st.shifted == 600 * st.applications);
  CHECK(st.max_shift < 1e-12 * scene.dx);
}

namespace {

struct StillOutcome {
  double max_speed = 0;         // m/s, largest over the samples
  double max_displacement = 0;  // m, largest |r(t) - r(0)| at the end
  std::size_t lost = 0, n0 = 0, n = 0;
};

StillOutcome still_tank(const std::string& shifting, double t_end) {
  // At dx = 0.04 m (24 x 12 particles, the fluid one dx from each wall row as at 0.02 m):
  // a quarter of the particles and half the steps of the configured tank.
  const Scene scene =
      load_scene(std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml",
                 {"dx=0.04", "geometry.fluid_blocks[0].min=[0.04, 0.04]", "geometry.fluid_blocks[0].max=[0.96, 0.48]",
                  "physics.shifting=" + shifting, "output.frames=false"});
  Simulation<2> sim(scene);
  StillOutcome o;
  o.n0 = sim.state().fluid.size();
  std::map<std::uint32_t, Vec<2>> start;
  for (std::size_t i = 0; i < sim.state().fluid.size(); ++i) start[sim.state().fluid.id[i]] = sim.state().fluid.r[i];
  for (double t = 0.1; t < t_end + 1e-9; t += 0.1) {
    sim.run_until(t);
    o.max_speed = std::max(o.max_speed, sim.measure().max_speed);
  }
  const State<2>& s = sim.state();
  for (std::size_t i = 0; i < s.fluid.size(); ++i)
    o.max_displacement = std::max(o.max_displacement, (s.fluid.r[i] - start.at(s.fluid.id[i])).norm());
  o.lost = s.lost.size();
  o.n = s.fluid.size();
  return o;
}

// Nearest-neighbour distances (fluid and wall neighbours) of the bulk fluid particles:
// div r >= the threshold and no fluid particle within 2h below it, div r over fluid and
// walls (brute force: the measure is independent of the plugin's lists).
struct Order {
  double mean = 0, cv = 0, min = 0;  // m, -, m
  std::size_t bulk = 0;
  Vec<2> min_at = Vec<2>::Zero();
  bool min_to_wall = false;
};

Order order_of(const Simulation<2>& sim, double threshold) {
  const State<2>& s = sim.state();
  const ParticleSet<2>& f = s.fluid;
  const ParticleSet<2>& w = s.walls;
  const std::size_t n = f.size();
  std::vector<double> div(n, 0.0), nn(n, 1e9);
  std::vector<char> nn_wall(n, 0);
  const double support = kernel_support<2>(sim.model().kernel);
  std::visit(
      [&](const auto& k) {
        for (std::size_t i = 0; i < n; ++i) {
          auto visit = [&](const ParticleSet<2>& set, bool same) {
            for (std::size_t j = 0; j < set.size(); ++j) {
              if (same && j == i) continue;
              const Vec<2> dr = f.r[i] - set.r[j];
              const double r = dr.norm();
              if (r < nn[i]) nn_wall[i] = !same;
              nn[i] = std::min(nn[i], r);
              if (r < k.support) div[i] -= set.m[j] / set.rho[j] * k.grad_factor(r) * r * r;
            }
          };
          visit(f, true);
          visit(w, false);
        }
      },
      sim.model().kernel);
  std::vector<double> bulk;
  Order o;
  double mn = 1e9;
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = div[i] >= threshold;
    for (std::size_t j = 0; j < n && ok; ++j) ok = !(div[j] < threshold && (f.r[i] - f.r[j]).norm() < support);
    if (ok) bulk.push_back(nn[i]);
    if (ok && nn[i] < mn) {
      mn = nn[i];
      o.min_at = f.r[i];
      o.min_to_wall = nn_wall[i];
    }
  }
  o.bulk = bulk.size();
  if (bulk.empty()) return o;
  double sum = 0, sum2 = 0;
  for (double d : bulk) sum += d;
  o.mean = sum / static_cast<double>(bulk.size());
  for (double d : bulk) sum2 += (d - o.mean) * (d - o.mean);
  o.cv = std::sqrt(sum2 / static_cast<double>(bulk.size())) / o.mean;
  o.min = *std::min_element(bulk.begin(), bulk.end());
  return o;
}

}  // namespace

TEST_CASE("shifting keeps the still tank still") {
  const double t_end = 1.0;
  const StillOutcome off = still_tank("none", t_end);
  const StillOutcome on = still_tank("fickian", t_end);
  MESSAGE("still tank to " << t_end << " s: max speed " << off.max_speed << " m/s without shifting, " << on.max_speed
                           << " m/s with; largest displacement " << off.max_displacement << " m without, "
                           << on.max_displacement << " m with");
  CHECK(on.lost == 0);
  CHECK(on.n == on.n0);
  CHECK(off.lost == 0);
  // Not worse than without shifting beyond a 10% band (plus 1 mm/s and 0.1 mm of noise).
  CHECK(on.max_speed <= 1.1 * off.max_speed + 1e-3);
  CHECK(on.max_displacement <= 1.1 * off.max_displacement + 1e-4);
}

TEST_CASE("shifting improves particle order in the coarse dam break") {
  // The option matrix' coarse box dam break (configs/sweeps/ci_matrix.yaml).
  const std::vector<std::string> coarse = {"dx=0.04", "geometry.tank.min=[0.02, 0.02]", "geometry.tank.max=[3.98, 4.0]",
                                           "geometry.fluid_blocks[0].min=[0.04, 0.04]", "output.frames=false"};
  const double t_end = 0.6;
  Order result[2];
  for (int on = 0; on < 2; ++on) {
    std::vector<std::string> sets = coarse;
    sets.push_back(on ? "physics.shifting=fickian" : "physics.shifting=none");
    const Scene scene = load_scene(std::string(SPH_SOURCE_DIR) + "/configs/dambreak_box.yaml", sets);
    Simulation<2> sim(scene);
    const Order start = order_of(sim, FickianShifting<2>::kDefaultThreshold);
    sim.run_until(t_end);
    result[on] = order_of(sim, FickianShifting<2>::kDefaultThreshold);
    const double dp = scene.dx / std::sqrt(2.0);
    MESSAGE(std::string(on ? "with" : "without")
            << " shifting at t = " << t_end << " s: " << result[on].bulk
            << " bulk particles, nearest-neighbour distance mean " << result[on].mean / dp << " dp, CV "
            << result[on].cv << ", min " << result[on].min / dp << " dp at " << result[on].min_at.transpose()
            << std::string(result[on].min_to_wall ? " (wall)" : " (fluid)") << " (at t = 0: CV " << start.cv << ")");
    if (on) MESSAGE(fickian(sim).report());
    CHECK(sim.state().lost.size() == 0);
    CHECK(result[on].bulk > 500);
  }
  // Measured: CV 0.159 without, 0.128 with (walls: ignore; 0.120 with walls: full).
  CHECK(result[1].cv < 0.9 * result[0].cv);
}
