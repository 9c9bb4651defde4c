// Inputs the scene-loader fuzzer (tests/fuzz) found to break the loader's contract, kept
// as tests: each must now give a Scene or a SceneError that locates the problem, never
// another exception or a crash.
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "core/config/errors.hpp"
#include "core/scene/scene.hpp"

using namespace sph;
namespace fs = std::filesystem;

TEST_CASE("every fuzzer-found input gives a Scene or a located SceneError") {
  const fs::path dir = fs::path(SPH_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  int inputs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++inputs;
    CAPTURE(e.path().string());
    try {
      load_scene(e.path());
    } catch (const SceneError& err) {
      REQUIRE(!err.issues().empty());
      CHECK(err.issues()[0].file == e.path().string());
    } catch (const std::exception& other) {
      FAIL("not a SceneError: " << other.what());
    }
  }
  CHECK(inputs > 0);
}
