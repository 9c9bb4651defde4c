#pragma once
// `sph bench`: particle-steps per second and the time split of a scene, scaled to a given
// particle count, at given thread counts (docs/performance.md).
#include <string>
#include <vector>

namespace sph {

struct BenchOptions {
  std::string scene_file;
  std::vector<std::string> sets;  // --set overrides, applied before the scaling
  std::vector<long> particles;    // target counts (fluid + walls); empty: the scene as it is
  std::vector<int> threads{1, 2};
  long warmup = 20;  // steps run before the clock starts (first lists, caches, thread pool)
  long steps = 200;  // steps timed
};

// Prints one markdown table row per (particle count, thread count). Returns the exit code.
int run_bench(const BenchOptions& options);

}  // namespace sph
