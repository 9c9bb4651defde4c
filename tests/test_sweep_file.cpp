// Sweep files (core/sweep/sweep_file.hpp): their expansion into runs (factorial axes, lists,
// every plugin of a slot with what it needs), their error messages, and the metrics a sweep
// takes from a run's series.csv (core/sweep/run_metrics.hpp) on signals whose answer is
// known in closed form.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "core/config/errors.hpp"
#include "core/sweep/run_metrics.hpp"
#include "core/sweep/sweep_file.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

const fs::path kWork = fs::temp_directory_path() / "sph_test_sweep_file";

fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(kWork);
  const fs::path p = kWork / name;
  std::ofstream(p) << text;
  return p;
}

const std::string kBase = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";

std::string sweep_text(const std::string& body) {
  return "sweep_version: 1\nname: t\nbase: " + kBase + "\n" + body;
}

std::string error_of(const std::string& body) {
  try {
    sweep::load_sweep(write("bad.yaml", sweep_text(body)));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("axes expand to their full factorial, the first axis outermost, with unique names") {
  const auto sw = sweep::load_sweep(write("f.yaml", sweep_text("set: [end_time=0.1]\naxes:\n"
                                                               "  physics.viscosity.alpha: [0, 0.1, 0.3]\n"
                                                               "  time_step.cfl: [0.1, 0.2]\n")));
  REQUIRE(sw.runs.size() == 6);
  CHECK(sw.runs[0].sets == std::vector<std::string>{"end_time=0.1", "physics.viscosity.alpha=0", "time_step.cfl=0.1"});
  CHECK(sw.runs[1].choices[1].second == "0.2");
  CHECK(sw.runs[5].choices[0].second == "0.3");
  std::set<std::string> names;
  for (const auto& r : sw.runs) names.insert(r.name);
  CHECK(names.size() == 6);
  CHECK(sw.runs[0].name == "t-viscosity.alpha=0+time_step.cfl=0.1");
  // A repeated value makes a repeated name: -2, -3 after it.
  const auto rep = sweep::load_sweep(write("r.yaml", sweep_text("axes:\n  time_step.cfl: [0.1, 0.1, 0.1]\n")));
  REQUIRE(rep.runs.size() == 3);
  CHECK(rep.runs[1].name == rep.runs[0].name + "-2");
  CHECK(rep.runs[2].name == rep.runs[0].name + "-3");
}

TEST_CASE("'*' and each_plugin: every registered plugin of the slot, with what it needs") {
  const Registry& reg = builtin_registry();
  const auto star = sweep::load_sweep(write("s.yaml", sweep_text("axes:\n  physics.kernel_correction: ['*']\n")));
  REQUIRE(star.runs.size() == reg.names("kernel_correction").size());
  for (const auto& r : star.runs) {
    const std::string name = r.choices[0].second;
    CHECK(r.sets == reg.overrides_choosing("kernel_correction", name));
  }
  const auto each = sweep::load_sweep(write("e.yaml", sweep_text("each_plugin: all\nplugin_parameters:\n"
                                                                 "  time_step.fixed: '{type: fixed, dt: 1.0e-4}'\n")));
  std::size_t total = 0;
  for (const auto& slot : reg.slots()) total += reg.names(slot).size();
  CHECK(each.runs.size() == total);
  bool fixed_has_dt = false;
  for (const auto& r : each.runs)
    for (const auto& s : r.sets) fixed_has_dt |= s == "time_step={type: fixed, dt: 1.0e-4}";
  CHECK(fixed_has_dt);
}

TEST_CASE("explicit combinations carry their own name and expectation; groups their base and sets") {
  const auto sw = sweep::load_sweep(
      write("c.yaml",
            "sweep_version: 1\nname: c\nexpect: completed\ngroups:\n"
            "  - name: g\n    base: " +
                kBase +
                "\n    set: [end_time=0.2]\n    combinations:\n"
                "      - {name: bad, time_step: '{type: fixed, dt: 0.005}', expect: 'failed:density_bound'}\n"
                "      - {time_step.cfl: 0.2}\n"));
  REQUIRE(sw.runs.size() == 2);
  CHECK(sw.runs[0].name == "g-bad");
  CHECK(sw.runs[0].expect->accepts("failed", "density_bound"));
  CHECK_FALSE(sw.runs[0].expect->accepts("failed", "nan"));
  CHECK_FALSE(sw.runs[0].expect->accepts("completed", ""));
  CHECK(sw.runs[1].expect->text() == "completed");
  CHECK(sw.runs[1].sets == std::vector<std::string>{"end_time=0.2", "time_step.cfl=0.2"});
}

TEST_CASE("expect_where sets the expectation of the runs whose choices match; alternatives accept either") {
  const auto sw = sweep::load_sweep(
      write("w.yaml", sweep_text("expect: completed\naxes:\n  physics.viscosity.alpha: [0, 0.1, 0.3]\n"
                                 "  time_step.cfl: [0.2, 0.8]\nexpect_where:\n"
                                 "  - {where: {time_step.cfl: 0.8}, expect: failed:density_bound}\n"
                                 "  - {where: {time_step.cfl: 0.8, physics.viscosity.alpha: [0.1, 0.3]}, "
                                 "expect: 'failed:density_bound|completed'}\n")));
  REQUIRE(sw.runs.size() == 6);
  CHECK(sw.runs[0].expect->text() == "completed");
  CHECK(sw.runs[1].expect->text() == "failed:density_bound");
  CHECK(sw.runs[3].expect->text() == "failed:density_bound|completed");
  CHECK(sw.runs[3].expect->accepts("completed", ""));
  CHECK(sw.runs[5].expect->accepts("failed", "density_bound"));
  CHECK(contains(
      error_of("axes:\n  time_step.cfl: [0.1]\nexpect_where:\n  - {where: {time_step.cfl: 9}, expect: failed}\n"),
      "matches no run"));
}

TEST_CASE("a bad sweep file names the file, line, key and what is allowed") {
  std::string e = error_of("axis:\n  time_step.cfl: [0.1]\n");
  CHECK(contains(e, "bad.yaml:4"));
  CHECK(contains(e, "allowed: "));
  CHECK(contains(e, "axes"));
  e = error_of("axes:\n  time_step.cfl: [0.1]\nexpect: crashed\n");
  CHECK(contains(e, "unknown outcome 'crashed'; allowed: completed, failed, invalid"));
  e = error_of("axes:\n  time_step.cfl: [0.1]\nexpect: failed:boom\n");
  CHECK(contains(e, "unknown cause 'boom'"));
  e = error_of("axes:\n  time_step.cfl: ['*']\n");
  CHECK(contains(e, "needs a slot's key"));
  e = error_of("axes:\n  time_step.cfl: []\n");
  CHECK(contains(e, "non-empty list"));
  std::string big = "axes:\n";
  for (int k = 0; k < 6; ++k) big += fmt::format("  k{}: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n", k);
  CHECK(contains(error_of(big), "more than 100000 runs"));
  e = error_of("each_plugin: [kernels]\n");
  CHECK(contains(e, "unknown slot 'kernels'"));
  e = error_of("axes:\n  time_step.cfl: [0.1]\nmetrics:\n  front: {data: nowhere.csv}\n");
  CHECK(contains(e, "no such file"));
}

TEST_CASE("metrics: rms front error, filtered pressure error and noise on known signals") {
  // A front 10% ahead of the data at every time; a probe reading the data's pressure plus a
  // sine of amplitude A and period P; the noise window one period.
  const double A = 50, P = 0.01;
  std::string series = "t,front_joined,max_density_deviation,p_sensor\n";
  for (int i = 0; i <= 10000; ++i) {
    const double t = 1e-4 * i;
    const double p = 1000 * t + A * std::sin(2 * std::numbers::pi * t / P);
    series += fmt::format("{},{},{},{}\n", t, 0.02 + 1.1 * 2.0 * t, 0.01 * t, p);
  }
  const fs::path s = write("series.csv", series);
  // Data: x = Z * length with Z = 2 t / length... at T = 10 t (time_scale 10 / s).
  std::string front = "# a front\nT,Z\n", press = "tstar,median\n";
  for (int k = 1; k <= 9; ++k) {
    const double t = 0.1 * k;
    front += fmt::format("{},{}\n", 10 * t, 2.0 * t / 0.5);
    press += fmt::format("{},{}\n", 10 * t, 1000 * t / 100);
  }
  sweep::Metrics m;
  sweep::FrontMetric fm;
  fm.data.file = write("front.csv", front);
  fm.data.time_scale = 10;
  fm.length = 0.5;
  fm.origin = 0.02;
  m.front = fm;
  sweep::PressureMetric pm;
  pm.data.file = write("p.csv", press);
  pm.data.time_scale = 10;
  pm.scale = 100;
  pm.filter = P;
  m.pressure = pm;
  m.probe = "sensor";
  m.noise_window = P;
  const sweep::RunMetrics r = sweep::measure_run(m, s);
  CHECK(r.front_points == 9);
  CHECK(r.front_error == doctest::Approx(10.0).epsilon(1e-9));
  // Averaged over one period the sine vanishes; the trailing mean of the ramp lags it by P/2.
  CHECK(r.pressure_points == 9);
  CHECK(r.pressure_error == doctest::Approx(100 * 1000 * P / 2 / 900).epsilon(0.02));
  // The spread around the centred one-period mean is the sine's rms, A / sqrt(2).
  CHECK(r.pressure_noise == doctest::Approx(A / std::sqrt(2.0)).epsilon(0.03));
  CHECK(r.max_density_deviation == doctest::Approx(0.01));
  // Limited to t <= 0.45 s: the data points the window holds.
  m.t_max = 0.45;
  CHECK(sweep::measure_run(m, s).front_points == 4);
}
