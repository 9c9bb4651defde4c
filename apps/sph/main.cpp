// The `sph` command: run, check, list plugins, benchmark and sweep.
#include <malloc.h>

#include <csignal>

#include <omp.h>

#include <filesystem>
#include <iostream>
#include <system_error>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "apps/sph/bench.hpp"
#include "apps/sph/sweep.hpp"
#include "core/config/errors.hpp"
#include "core/config/text_match.hpp"
#include "core/registry/plugin_loader.hpp"
#include "core/registry/registry.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

namespace {

void print_plugins(const sph::Registry& reg, const std::string& only) {
  for (const auto& slot : reg.slots()) {
    if (!only.empty() && slot != only) continue;
    fmt::print("{}: {}\n", slot, reg.slot_doc(slot));
    for (const auto& name : reg.names(slot)) {
      const sph::PluginEntry& e = reg.get(slot, name);
      std::vector<std::string> dims;
      for (int d : e.dimensions) dims.push_back(std::to_string(d) + "D");
      fmt::print("  {:<22} {} [{}]\n", name, e.summary, fmt::join(dims, " "));
      if (!e.origin.empty()) fmt::print("  {:<22} from: {}\n", "", e.origin);
      if (!e.reference.empty()) fmt::print("  {:<22} ref: {}\n", "", e.reference);
      if (e.h_over_dx[1] > 0)
        fmt::print("  {:<22} sound at h_over_dx in [{}, {}]: {}\n", "", e.h_over_dx[0], e.h_over_dx[1],
                   e.h_over_dx_why);
      if (e.min_wall_depth_h > 0)
        fmt::print("  {:<22} walls at least {} h deep: {}\n", "", e.min_wall_depth_h, e.min_wall_depth_why);
      if (e.reads_wall_surface)
        fmt::print("  {:<22} reads the wall surface: solids of particles from a file are refused\n", "");
      for (const auto& p : e.params) {
        fmt::print("  {:<22}   {} ({}{}{}{}): {}\n", "", p.key, p.kind_name(),
                   p.fallback ? ", default " + *p.fallback : (p.required ? ", required" : ""),
                   p.range_text().empty() ? "" : ", range " + p.range_text(), p.unit.empty() ? "" : ", " + p.unit,
                   p.doc);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Particle arrays and neighbour lists of 32 KiB and more straight from the system and
  // back to it when freed. glibc's default threshold rises to the largest block freed (up
  // to 32 MiB), after which a sort's freed scratch and old lists stay resident in the heap:
  // about 35 bytes per particle at 100k particles, 20 at 5k (docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 32 * 1024);
  // stdout may be a pipe whose reader has gone (`sph run ... | head -1`): a lost line of
  // output must not kill a run or a sweep (their results are in files).
  std::signal(SIGPIPE, SIG_IGN);
  // The log on stderr: stdout carries only what a command prints (`sph check` prints the
  // resolved scene there, a file a user may run again).
  spdlog::set_default_logger(spdlog::stderr_color_mt("sph_console"));
  CLI::App app{"sph: weakly-compressible SPH for free-surface flows (dam breaks)"};
  app.require_subcommand(1);

  std::string scene_file, out_dir, slot;
  std::vector<std::string> sets, libraries;
  bool quiet = false;

  std::string resume_dir;
  auto* run = app.add_subcommand("run", "run a scene and write its results");
  auto* run_scene_opt = run->add_option("scene", scene_file, "scene YAML file");
  auto* resume_opt = run->add_option("--resume", resume_dir,
                                     "go on with the run in this results folder from its newest valid checkpoint (its "
                                     "scene.resolved.yaml; no scene or --set)")
                         ->excludes(run_scene_opt);
  run->add_option("-o,--output", out_dir, "results folder (default: the scene's output.directory)");
  run->add_option("--set", sets, "override a scene key, e.g. --set physics.viscosity.alpha=0.1")->take_all();
  run->add_flag("-q,--quiet", quiet, "no progress line");
  run->callback([&] {
    if (run_scene_opt->count() == 0 && resume_opt->count() == 0) {
      // `--set k=v scene.yaml`: --set takes every word after it, the scene included.
      for (const auto& s : sets)
        if (s.find('=') == std::string::npos)
          throw CLI::ValidationError("--set", fmt::format("'{}' is not KEY=VALUE: if it is the scene file, give it "
                                                          "before --set (sph run {} --set ...)",
                                                          s, s));
      throw CLI::RequiredError("a scene file or --resume DIR");
    }
    if (resume_opt->count() && (!sets.empty() || !out_dir.empty()))
      throw CLI::ValidationError("--resume", "continues the run as it was: no --set and no -o");
  });

  auto* check = app.add_subcommand("check", "validate a scene and print it resolved; run nothing");
  check->add_option("scene", scene_file, "scene YAML file")->required();
  check->add_option("--set", sets, "override a scene key")->take_all();

  auto* plugins = app.add_subcommand("plugins", "list every plugin with its parameters");
  plugins->add_option("slot", slot, "only this slot");
  plugins->add_option("--scene", scene_file, "also the plugins of the libraries this scene's `plugins:` key names");
  plugins->add_option("--load", libraries, "also the plugins of this library (.so); repeat for more")
      ->allow_extra_args(false);

  sph::BenchOptions bench_opt;
  auto* bench = app.add_subcommand(
      "bench", "particle-steps per second and the time split of a scene, scaled to given particle counts");
  bench->add_option("scene", bench_opt.scene_file, "scene YAML file")->required();
  bench->add_option("--set", bench_opt.sets, "override a scene key (before scaling)")->take_all();
  bench
      ->add_option("-n,--particles", bench_opt.particles,
                   "particle counts (fluid + walls) to scale dx to, e.g. -n 5000 20000; default: the scene's")
      ->delimiter(',')
      ->check(CLI::Range(100L, 1000000000L));
  bench->add_option("-t,--threads", bench_opt.threads, "OpenMP thread counts, e.g. -t 1,2 (default)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  bench->add_option("--warmup", bench_opt.warmup, "steps before timing (default 20)")
      ->check(CLI::Range(0L, 1000000000L));
  bench->add_option("--steps", bench_opt.steps, "steps timed (default 200)")->check(CLI::Range(1L, 1000000000L));

  sph::SweepOptions sweep_opt;
  auto* sweep = app.add_subcommand(
      "sweep", "run a sweep file's combinations (separate processes, -j at a time) and tabulate and chart them");
  sweep->add_option("sweep_file", sweep_opt.file, "sweep YAML file (docs/sweeps.md)")->required();
  sweep->add_option("-o,--output", sweep_opt.output_dir, "sweep folder (default results/sweeps/NAME)");
  sweep->add_option("-j,--jobs", sweep_opt.jobs, "runs at once (default 1)")->check(CLI::Range(1, 1024));
  sweep->add_option("-t,--threads", sweep_opt.threads, "OpenMP threads per run (default: cores / jobs)")
      ->check(CLI::Range(1, 1024));
  sweep->add_flag("--check", sweep_opt.check,
                  "exit 6 if a run misses its expected outcome or its committed error (expected_errors)");
  sweep->add_flag("--write-expected", sweep_opt.write_expected,
                  "write the completed runs' errors to the sweep's expected_errors file");
  sweep->add_flag("--list", sweep_opt.list, "print the runs (and which are finished) and stop");
  sweep->add_flag(
      "--no-charts", [&](std::int64_t) { sweep_opt.charts = false; }, "write the table only");
  sweep->add_flag("-q,--quiet", sweep_opt.quiet, "no line per run");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : sph::kExitUsage;
  }

  try {
    if (*plugins) {
      std::shared_ptr<const sph::Registry> scene_reg =
          scene_file.empty() ? nullptr : sph::load_scene_registry(scene_file);
      sph::Registry reg = scene_reg ? *scene_reg : sph::builtin_registry();
      for (const auto& lib : libraries) {
        try {
          sph::load_plugin_library(lib, reg);
        } catch (const sph::PluginLoadError& e) {
          fmt::print(stderr, "error: --load {}: {}\n", lib, e.what());
          return sph::kExitSceneError;
        }
      }
      if (!slot.empty() && !reg.has_slot(slot)) {
        fmt::print(stderr, "unknown slot '{}'; slots: {}\n", slot, fmt::join(reg.slots(), ", "));
        return sph::kExitUsage;
      }
      print_plugins(reg, slot);
      return 0;
    }
    if (*bench) return sph::run_bench(bench_opt);
    if (*sweep) return sph::run_sweep(sweep_opt);
    if (!resume_dir.empty()) scene_file = (std::filesystem::path(resume_dir) / "scene.resolved.yaml").string();
    const sph::Scene scene = sph::load_scene(scene_file, sets);
    if (*check) {
      // The tank's walls as the run builds them: every row on its face (docs/scenes.md).
      if (const auto problems = sph::tank_row_problems(scene); !problems.empty()) {
        fmt::print(stderr, "error: {}: geometry.tank: the walls are not built as the scene gives them:\n  {}\n",
                   scene_file, fmt::join(problems, "\n  "));
        return sph::kExitSceneError;
      }
      fmt::print(
          "# {} is valid; the tank's walls have every row on their faces. Resolved scene (defaults filled "
          "in):\n{}",
          scene_file, scene.resolved_text());
      return 0;
    }
    sph::RunOptions opt;
    opt.output_dir = resume_dir.empty() ? out_dir : resume_dir;
    opt.progress = !quiet;
    opt.resume = !resume_dir.empty();
    const int code = sph::run_scene(scene, opt);
    const std::string dir = opt.output_dir.empty() ? scene.output_directory : opt.output_dir.string();
    if ((code == sph::kExitOk || code == sph::kExitRuntimeFailure || code == sph::kExitInterrupted) &&
        std::filesystem::exists(std::filesystem::path(dir) / "summary.json")) {
      try {
        fmt::print(
            "\nResults in {0}/\n  summary.json        run summary (status, steps, particle-steps/s, provenance)\n"
            "  series.csv          time series: energies, front, mean pressures, particles out\n"
            "  particles.pvd       open in ParaView (File > Open), frames in frames/*.vtu\n"
            "  scene.resolved.yaml the scene with every default filled in\n  run.log             the log\n"
            "  checkpoints/        the last two checkpoints: sph run --resume {1} goes on from them\n",
            dir, sph::shell_quoted(dir));
      } catch (const std::system_error&) {  // stdout closed: the results are in the folder all the same
      }
    }
    return code;
  } catch (const sph::SceneError& e) {
    fmt::print(stderr, "error: the scene cannot be run:\n{}\n", e.what());
    return sph::kExitSceneError;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "error: out of memory before the run started (reading the scene or its files): free memory, "
               "or lift `ulimit -v`\n");
    return sph::kExitRuntimeFailure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return sph::kExitRuntimeFailure;
  }
}
