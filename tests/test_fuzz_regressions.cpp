// Inputs the scene-loader and sweep-loader fuzzers (tests/fuzz) found to break their
// loader's contract, kept as tests: each must now give a Scene (a SweepFile) or a
// SceneError that locates the problem, never another exception or a crash.
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "core/config/errors.hpp"
#include "core/scene/scene.hpp"
#include "core/sweep/sweep_file.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

// Loads every .yaml in tests/fuzz/`folder` with `load`; returns how many there were.
template <class Load>
int check_inputs(const std::string& folder, Load load) {
  const fs::path dir = fs::path(SPH_SOURCE_DIR) / "tests" / "fuzz" / folder;
  int inputs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++inputs;
    CAPTURE(e.path().string());
    try {
      load(e.path());
    } catch (const SceneError& err) {
      REQUIRE(!err.issues().empty());
      CHECK(err.issues()[0].file == e.path().string());
    } catch (const std::exception& other) {
      FAIL("not a SceneError: " << other.what());
    }
  }
  return inputs;
}

}  // namespace

TEST_CASE("every fuzzer-found input gives a Scene or a located SceneError") {
  CHECK(check_inputs("regressions", [](const fs::path& p) { load_scene(p); }) > 0);
}

TEST_CASE("every sweep input kept for the sweep-file fuzzer gives a SweepFile or a located SceneError") {
  CHECK(check_inputs("regressions/sweeps", [](const fs::path& p) { sweep::load_sweep(p); }) > 0);
}
