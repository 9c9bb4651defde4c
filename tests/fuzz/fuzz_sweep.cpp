// libFuzzer target: the sweep-file loader on arbitrary text. Its contract is the scene
// loader's: any input gives a SweepFile or a SceneError (with file, line and key), never
// another exception, a crash, undefined behaviour or a runaway allocation.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/sweep/sweep_file.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative paths start from a folder that does not exist: every file check fails
    // cleanly, and no input reads the machine's files.
    const sph::sweep::SweepFile sw = sph::sweep::load_sweep_text(text, "/nonexistent/fuzz_sweep.yaml");
    (void)sw.runs.size();
  } catch (const sph::SceneError&) {
  } catch (const std::exception& e) {
    fprintf(stderr, "the sweep loader threw something other than a SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
