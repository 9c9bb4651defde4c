#include "apps/sph/bench.hpp"

#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

namespace sph {

namespace {

// Anonymous resident memory of this process, bytes: the heap, the mapped arrays and the
// threads' stacks (RssAnon in /proc/self/status). Not the file-backed pages (the code of
// libsph and libgomp), which the first run of a process faults in and which scale with no
// particle count: with them in, the first size measured read about 25 bytes per particle
// more at 5k than the same size run second (docs/performance.md).
double resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("RssAnon:", 0) == 0) return 1024.0 * std::stod(line.substr(8));  // "RssAnon:  1234 kB"
  throw std::runtime_error("/proc/self/status has no RssAnon line: cannot measure the memory per particle");
}

struct SceneAtSize {
  Scene scene;
  std::size_t particles = 0;  // fluid + walls
};

template <int D>
std::size_t particle_count(const Scene& scene) {
  omp_set_num_threads(1);
  const Simulation<D> sim(scene);
  return sim.state().fluid.size() + sim.state().walls.size();
}

// The scene with dx scaled so that fluid + walls come within a few percent of `target`:
// fluid grows as dx^-D and walls as dx^(1-D), so the first guess is corrected twice.
template <int D>
SceneAtSize scale_scene(const BenchOptions& opt, long target) {
  Scene scene = load_scene(opt.scene_file, opt.sets);
  std::size_t n = particle_count<D>(scene);
  if (target <= 0) return {scene, n};
  double dx = scene.dx;
  for (int pass = 0; pass < 3; ++pass) {
    if (std::abs(static_cast<double>(n) / static_cast<double>(target) - 1.0) < 0.02) break;
    dx *= std::pow(static_cast<double>(n) / static_cast<double>(target), 1.0 / D);
    std::vector<std::string> sets = opt.sets;
    sets.push_back(fmt::format("dx={:.9g}", dx));
    scene = load_scene(opt.scene_file, sets);
    n = particle_count<D>(scene);
  }
  return {scene, n};
}

template <int D>
void bench_size(const BenchOptions& opt, long target) {
  const SceneAtSize sized = scale_scene<D>(opt, target);
  for (int threads : opt.threads) {
    omp_set_num_threads(threads);
    malloc_trim(0);  // the previous run's memory back to the system: a clean baseline
    const double rss0 = resident_bytes();
    Simulation<D> sim(sized.scene);
    for (long k = 0; k < opt.warmup; ++k) sim.advance();
    const PhaseTimes before = sim.times();
    const double start = omp_get_wtime();
    for (long k = 0; k < opt.steps; ++k) sim.advance();
    const double wall = omp_get_wtime() - start;
    const double bytes = (resident_bytes() - rss0) / static_cast<double>(sized.particles);
    const PhaseTimes& t = sim.times();
    auto share = [&](double now, double then) { return fmt::format("{:.0f}%", 100.0 * (now - then) / wall); };
    const double other = (t.integration - before.integration) + (t.filter - before.filter) +
                         (t.shifting - before.shifting) + (t.step_control - before.step_control);
    fmt::print("| {} | {} | {} | {} | {:.3f} | {:.3g} M | {} | {} | {} | {} | {} | {:.0f} |\n", sized.scene.name,
               sized.particles, threads, opt.steps, wall,
               static_cast<double>(sized.particles) * static_cast<double>(opt.steps) / wall / 1e6,
               share(t.neighbours, before.neighbours), share(t.rhs, before.rhs), share(t.derive, before.derive),
               fmt::format("{:.0f}%", 100.0 * other / wall), t.list_builds - before.list_builds, bytes);
    std::fflush(stdout);
  }
}

}  // namespace

int run_bench(const BenchOptions& opt) {
  spdlog::set_level(spdlog::level::warn);
  const Scene probe = load_scene(opt.scene_file, opt.sets);
  fmt::print(
      "| scene | particles | threads | steps | wall s | particle-steps/s | neighbours | rhs | derive | "
      "other | list builds | bytes/particle |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<long> sizes = opt.particles;
  if (sizes.empty()) sizes.push_back(0);
  for (long n : sizes) {
    if (probe.dimension == 2)
      bench_size<2>(opt, n);
    else
      bench_size<3>(opt, n);
  }
  return 0;
}

}  // namespace sph
