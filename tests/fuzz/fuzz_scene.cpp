// libFuzzer target: the scene loader on arbitrary text. The loader's contract is that
// any input gives a Scene or a SceneError (with file, line and key), never another
// exception, a crash, undefined behaviour or a runaway allocation.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/scene/scene.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  // The memory the scene check lets a scene ask for (its particle arrays): small here,
  // so a tiny dx is refused instead of exhausting the fuzzer's memory limit.
  setenv("SPH_MEMORY_LIMIT_MB", "256", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Plugin libraries would be dlopen()ed: whatever a path names is not the loader's code.
  if (text.find("plugins") != std::string::npos) return -1;
  try {
    const sph::Scene scene = sph::load_scene_text(text, "/nonexistent/fuzz.yaml");
    (void)scene.resolved_text();
  } catch (const sph::SceneError&) {
  } catch (const std::exception& e) {
    fprintf(stderr, "the loader threw something other than a SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
