// A whole run through run_scene: the results folder holds the frames, their .pvd index,
// the series, the resolved scene (which loads again) and a summary; a run that blows up
// stops with exit code 3 and a summary that says why, keeping what it wrote; a second
// run into the same folder moves the first one aside instead of mixing or deleting it.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>

#include "core/config/errors.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/phase_times.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kScene = std::string(SPH_SOURCE_DIR) + "/configs/still_tank.yaml";

}  // namespace

// The time split counts a phase once: a neighbour search that a series sample triggers is
// timed as neighbours inside the output's timer, which leaves it out.
TEST_CASE("a phase timed inside another is not counted twice") {
  double outer = 0, nested = 0, plain = 0;
  {
    PhaseTimer timer(outer, &nested);
    PhaseTimer alone(plain);
    nested += 100.0;  // as if the nested phase took 100 s
  }
  CHECK(plain >= 0.0);
  CHECK(outer > -100.0);        // the elapsed time less the nested 100 s ...
  CHECK(outer < -100.0 + 1.0);  // ... and the elapsed time is well under a second
}

TEST_CASE("a completed run writes everything ParaView and scripts need") {
  const fs::path dir = fs::temp_directory_path() / "sph_test_run_output";
  fs::remove_all(dir);
  const Scene scene = load_scene(kScene, {"end_time=0.02", "output.interval=0.01"});
  REQUIRE(run_scene(scene, RunOptions{dir, false}) == kExitOk);
  for (const char* f : {"summary.json", "series.csv", "particles.pvd", "scene.resolved.yaml", "run.log"})
    CHECK(fs::exists(dir / f));
  const std::string pvd = slurp(dir / "particles.pvd");
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) {
    ++frames;
    CHECK(pvd.find(e.path().filename().string()) != std::string::npos);
    CHECK(slurp(e.path()).rfind("<?xml", 0) == 0);
  }
  CHECK(frames == 3);  // t = 0, 0.01, 0.02
  const std::string summary = slurp(dir / "summary.json");
  CHECK(summary.find("\"status\": \"completed\"") != std::string::npos);
  CHECK(summary.find("\"git_commit\"") != std::string::npos);
  // The resolved scene is a scene: it loads again and resolves to the same text.
  const Scene again = load_scene(dir / "scene.resolved.yaml");
  CHECK(again.resolved_text() == scene.resolved_text());

  // A second run into the same folder keeps the first.
  REQUIRE(run_scene(scene, RunOptions{dir, false}) == kExitOk);
  int asides = 0;
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path().filename().string().rfind("sph_test_run_output.", 0) == 0) {
      ++asides;
      CHECK(fs::exists(e.path() / "summary.json"));
      fs::remove_all(e.path());
    }
  CHECK(asides == 1);
  fs::remove_all(dir);
}

TEST_CASE("a run that blows up stops with exit code 3 and says why") {
  const fs::path dir = fs::temp_directory_path() / "sph_test_run_failure";
  fs::remove_all(dir);
  // dt 20 times the stable one: the tank explodes within a few steps.
  const Scene scene = load_scene(kScene, {"time_step={type: fixed, dt: 0.005}"});
  CHECK(run_scene(scene, RunOptions{dir, false}) == kExitRuntimeFailure);
  const std::string summary = slurp(dir / "summary.json");
  CHECK(summary.find("\"status\": \"failed\"") != std::string::npos);
  // The density bound catches it first, naming the particle, its position and the time.
  CHECK(summary.find("\"failure_cause\": \"density_bound\"") != std::string::npos);
  CHECK(summary.find("in particle") != std::string::npos);
  CHECK(summary.find("at t = ") != std::string::npos);
  CHECK(fs::exists(dir / "series.csv"));
  // The failed state beside the good frames, which the index alone lists.
  CHECK(fs::exists(dir / "failed_state.vtu"));
  CHECK(fs::exists(dir / "frames" / "frame_00000.vtu"));
  // A checkpoint, though it failed at step 5: the first is due at the start.
  CHECK(!fs::is_empty(dir / "checkpoints"));
  CHECK(slurp(dir / "particles.pvd").find("failed") == std::string::npos);
  fs::remove_all(dir);
}
