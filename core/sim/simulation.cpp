#include "core/sim/simulation.hpp"

// The time loop with output (run_scene); Simulation<D> itself is in simulation_impl.hpp.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/io/vtk_writer.hpp"

namespace sph {

// ---- a run with output --------------------------------------------------------------

namespace {

// Advances `next` past the times (ascending) reached at t; true if it passed any.
bool passed(const std::vector<double>& times, std::size_t& next, double t) {
  const std::size_t from = next;
  while (next < times.size() && t >= times[next] - 1e-12) ++next;
  return next != from;
}

template <int D>
io::Frame make_frame(const State<D>& s, const std::vector<std::string>& fields) {
  io::Frame fr;
  const std::size_t nf = s.fluid.size(), nw = s.walls.size(), n = nf + nw;
  fr.points.resize(3 * n, 0.0);
  auto vec3 = [&](const Vec<D>& v, double* out) {
    // 2D (x, z) is written as (x, 0, z).
    if constexpr (D == 2) {
      out[0] = v[0];
      out[1] = 0.0;
      out[2] = v[1];
    } else {
      for (int d = 0; d < 3; ++d) out[d] = v[d];
    }
  };
  for (std::size_t i = 0; i < nf; ++i) vec3(s.fluid.r[i], &fr.points[3 * i]);
  for (std::size_t i = 0; i < nw; ++i) vec3(s.walls.r[i], &fr.points[3 * (nf + i)]);
  for (const auto& name : fields) {
    io::FrameField ff;
    ff.name = name;
    auto scalars = [&](const std::vector<double>& a, const std::vector<double>& b) {
      ff.f64.insert(ff.f64.end(), a.begin(), a.end());
      ff.f64.insert(ff.f64.end(), b.begin(), b.end());
    };
    auto vectors = [&](const VecArray<D>& a, const VecArray<D>& b) {
      ff.components = 3;
      ff.f64.resize(3 * n);
      for (std::size_t i = 0; i < nf; ++i) vec3(a[i], &ff.f64[3 * i]);
      for (std::size_t i = 0; i < nw; ++i) vec3(b[i], &ff.f64[3 * (nf + i)]);
    };
    if (name == "velocity")
      vectors(s.fluid.v, s.walls.v);
    else if (name == "acceleration")
      vectors(s.fluid.dvdt, s.walls.dvdt);
    else if (name == "pressure")
      scalars(s.fluid.p, s.walls.p);
    else if (name == "density")
      scalars(s.fluid.rho, s.walls.rho);
    else if (name == "mass")
      scalars(s.fluid.m, s.walls.m);
    else if (name == "energy")  // the scene check asks for energy: thermal
      scalars(s.fluid.extra[s.e_field], s.walls.extra[s.wall_e_field]);
    else if (name == "normal") {  // unit wall normal into the fluid; zero for fluid
      VecArray<D> normal(nw, Vec<D>::Zero());
      for (std::size_t i = 0; i < nw && s.has_wall_geometry(); ++i) normal[i] = s.wall_surface(i).normalized();
      vectors(VecArray<D>(nf, Vec<D>::Zero()), normal);
    } else if (name == "kind" || name == "id") {
      ff.is_int = true;
      ff.i32.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        ff.i32[i] =
            name == "kind" ? (i < nf ? 0 : 1) : static_cast<std::int32_t>(i < nf ? s.fluid.id[i] : s.walls.id[i - nf]);
    }
    fr.fields.push_back(std::move(ff));
  }
  return fr;
}

std::shared_ptr<spdlog::logger> make_logger(const std::filesystem::path& log_file) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file.string(), true);
  auto logger = std::make_shared<spdlog::logger>("sph", spdlog::sinks_init_list{console, file});
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

template <int D>
int run_dimension(const Scene& scene, const std::filesystem::path& dir, bool progress) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  io::RunSummary summary;
  summary.scene_file = scene.file;
  summary.scene_name = scene.name;
  summary.scene_hash = io::fnv1a_hex(scene.resolved_text());
  summary.dimension = D;
  summary.end_time = scene.end_time;
  summary.threads = omp_get_max_threads();

  Simulation<D> sim(scene);
  State<D>& s = sim.state();
  summary.fluid_particles = s.fluid.size();
  summary.wall_particles = s.walls.size();
  summary.bytes_per_particle = s.fluid.bytes_per_particle();
  spdlog::info("scene {} ({}D): {} fluid + {} wall particles, dx = {} m, h = {:.5g} m, c0 = {:.4g} m/s", scene.name, D,
               s.fluid.size(), s.walls.size(), scene.dx, scene.h, scene.c0);
  spdlog::info("first dt = {:.4g} s ({}), end time {} s, {} threads", sim.last_dt(), sim.last_dt_criterion(),
               scene.end_time, summary.threads);
  {  // What a user checks before trusting a run: spacing, masses, domain, cost.
    auto [m_lo, m_hi] = std::minmax_element(s.fluid.m.begin(), s.fluid.m.end());
    const Box& dom = scene.domain;
    const double particles = static_cast<double>(s.fluid.size() + s.walls.size());
    spdlog::info(
        "min particle spacing {:.4g} m, fluid mass per particle {:.4g} to {:.4g} kg{}, domain [{}] to [{}] m, "
        "about {:.0f} MiB of particle arrays, about {:.0f} steps (end time / first dt)",
        sim.min_spacing(), s.fluid.size() ? *m_lo : 0.0, s.fluid.size() ? *m_hi : 0.0,
        D == 2 ? " (per m of width)" : "", fmt::join(dom.min.begin(), dom.min.begin() + D, ", "),
        fmt::join(dom.max.begin(), dom.max.begin() + D, ", "),
        particles * static_cast<double>(s.fluid.bytes_per_particle()) / (1024.0 * 1024.0),
        scene.end_time / sim.last_dt());
  }

  std::filesystem::create_directories(dir / "frames");
  io::PvdIndex pvd(dir / "particles.pvd");
  std::ofstream series(dir / "series.csv");
  const MeasurementSpec& spec = scene.measurements;
  std::string extra_columns;  // the scene's probes and forces
  for (const Probe& p : spec.probes) extra_columns += ",p_" + p.name;
  for (const ForceRegion& r : spec.forces)
    extra_columns += D == 2 ? fmt::format(",F_{0}_x,F_{0}_z", r.name) : fmt::format(",F_{0}_x,F_{0}_y,F_{0}_z", r.name);
  series << "# t: s; dt: s; energies: J (2D: per m of width); speeds: m/s; mach: max speed / c0; "
            "front, front_joined, column_height: m; "
            "pressures (p_*): Pa; forces (F_*): N (2D: per m of width)\n"
            "t,dt,step,kinetic_energy,potential_energy,thermal_energy,total_energy,max_speed,front,front_joined,"
            "column_height,mean_pressure_fluid,mean_pressure_all,max_density_deviation,mach,particles_out,dt_criterion"
         << extra_columns << "\n";
  int frame_no = 0;
  double last_frame_t = -1;
  bool warned_mach = false, warned_density = false;
  // healthy false: the state that failed, whose positions may be NaN: no neighbour search
  // for the probes and forces, which are written as NaN.
  auto write_series = [&](bool healthy = true) {
    PhaseTimer timer(sim.times().output);
    const Measurements m = sim.measure();
    series << fmt::format(
        "{:.9g},{:.6g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{:.4g},{},{}",
        s.t, sim.last_dt(), s.step, m.kinetic, m.potential, m.thermal, m.kinetic + m.potential + m.thermal, m.max_speed,
        m.front, m.front_joined, m.column_height, m.mean_p_fluid, m.mean_p_all, m.max_density_deviation,
        m.max_speed / scene.c0, s.lost.size(), sim.last_dt_criterion());
    // Weak compressibility holds while the flow stays below Mach 0.1 (density varies about
    // Mach^2, 1%): said once each, the first time a limit is passed.
    if (!warned_mach && m.max_speed > 0.1 * scene.c0) {
      warned_mach = true;
      spdlog::warn(
          "Mach number {:.3f} (max speed {:.3g} m/s, c0 {:.3g} m/s) passes 0.1 at t = {:.4f} s: raise "
          "fluid.c0 (or c0_coefficient) to at least 10 times the largest speed",
          m.max_speed / scene.c0, m.max_speed, scene.c0, s.t);
    }
    if (!warned_density && m.max_density_deviation > 0.03) {
      warned_density = true;
      spdlog::warn(
          "density varies by {:.1f}% (max |rho/rho0 - 1|) at t = {:.4f} s, beyond 3% (hydrostatic "
          "compression alone gives about 1% at c0 = 10 sqrt(g H)): raise fluid.c0 or lower time_step.cfl",
          100 * m.max_density_deviation, s.t);
    }
    if (healthy) {
      const auto samples = sim.sample();
      for (double p : samples.probe_p) series << fmt::format(",{:.6g}", p);
      for (const auto& F : samples.force)
        for (int d = 0; d < D; ++d) series << fmt::format(",{:.6g}", F[static_cast<std::size_t>(d)]);
    } else {
      for (std::size_t k = 0; k < spec.probes.size() + D * spec.forces.size(); ++k) series << ",nan";
    }
    series << "\n";
  };
  // Free-surface particles at the scene's surface_times: the first state at or after each.
  std::size_t next_surface = 0;
  auto write_surfaces = [&] {
    while (next_surface < spec.surface_times.size() && s.t >= spec.surface_times[next_surface] - 1e-12) {
      PhaseTimer timer(sim.times().output);
      std::filesystem::create_directories(dir / "surface");
      std::string csv = fmt::format("# free-surface fluid particles at t = {:.9g} s (asked for {} s); m\n{}\n", s.t,
                                    spec.surface_times[next_surface], D == 2 ? "x,z" : "x,y,z");
      for (const Vec<D>& x : sim.free_surface())
        csv += D == 2 ? fmt::format("{:.6g},{:.6g}\n", x[0], x[1])
                      : fmt::format("{:.6g},{:.6g},{:.6g}\n", x[0], x[1], x[2]);
      io::write_text_atomic(dir / "surface" / fmt::format("surface_{:.4f}.csv", spec.surface_times[next_surface]), csv);
      ++next_surface;
    }
  };
  auto write_frame = [&] {
    if (!scene.write_frames) return;
    PhaseTimer timer(sim.times().output);
    const std::string name = fmt::format("frames/frame_{:05d}.vtu", frame_no++);
    io::write_vtu(dir / name, make_frame(s, scene.output_fields));
    pvd.add(s.t, name);
    last_frame_t = s.t;
  };
  auto finish = [&](const std::string& status, int code, const std::string& message) {
    series.flush();
    summary.status = status;
    summary.exit_code = code;
    summary.message = message;
    summary.t = s.t;
    summary.steps = s.step;
    summary.particles_out = s.lost.size();
    summary.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    summary.particle_steps_per_second = summary.wall_seconds > 0
                                            ? static_cast<double>(summary.fluid_particles + summary.wall_particles) *
                                                  static_cast<double>(s.step) / summary.wall_seconds
                                            : 0.0;
    summary.notes.push_back({"time_split", describe(sim.times(), summary.wall_seconds)});
    if (const std::string rep = sim.model().filter->report(); !rep.empty()) summary.notes.push_back({"filter", rep});
    if (const std::string rep = sim.model().shifting->report(); !rep.empty()) {
      summary.notes.push_back({"shifting", rep});
      spdlog::info("shifting: {}", rep);
    }
    if (s.correction_fallbacks > 0)  // kgc or delta-SPH: singular matrices replaced by I
      summary.notes.push_back(
          {"kernel_correction",
           fmt::format("{} particle evaluations with L = I (too few neighbours)", s.correction_fallbacks)});
    if (s.fluid.size()) {
      const double listed = static_cast<double>(s.fluid_fluid.offset.back() + s.fluid_walls.offset.back());
      summary.notes.push_back(
          {"neighbour_list",
           fmt::format("{:.1f} listed neighbours per fluid particle (support + skin {:.3g} m), {} bytes of lists",
                       listed / static_cast<double>(s.fluid.size()), s.skin,
                       s.fluid_fluid.bytes() + s.fluid_walls.bytes() + s.wall_fluid.bytes())});
    }
    if (!s.lost_time.empty()) {
      std::string csv = "# particles removed after leaving the domain; SI units\nid,t,x,y_or_z,z,vx,vy_or_vz,vz\n";
      for (std::size_t i = 0; i < s.lost.size(); ++i) {
        csv += fmt::format("{},{:.9g}", s.lost.id[i], s.lost_time[i]);
        for (int d = 0; d < 3; ++d) csv += d < D ? fmt::format(",{:.9g}", s.lost.r[i][d]) : ",";
        for (int d = 0; d < 3; ++d) csv += d < D ? fmt::format(",{:.9g}", s.lost.v[i][d]) : ",";
        csv += "\n";
      }
      io::write_text_atomic(dir / "particles_out.csv", csv);
    }
    io::write_text_atomic(dir / "summary.json", summary.to_json());
    return code;
  };

  write_series();
  write_frame();
  write_surfaces();
  double next_series = scene.series_interval, next_frame = scene.output_interval;
  std::size_t next_frame_time = 0;  // into scene.frame_times; those at t = 0 are the first frame
  passed(scene.frame_times, next_frame_time, s.t);
  auto last_progress = clock::now();
  const auto run_start = clock::now();
  try {
    while (s.t < scene.end_time - 1e-12 && (scene.max_steps == 0 || s.step < scene.max_steps)) {
      sim.advance();
      if (s.t >= next_series - 1e-12) {
        write_series();
        while (next_series <= s.t + 1e-12) next_series += scene.series_interval;
      }
      write_surfaces();
      const bool at_frame_time = passed(scene.frame_times, next_frame_time, s.t);
      if (s.t >= next_frame - 1e-12 || at_frame_time) {
        write_frame();
        while (next_frame <= s.t + 1e-12) next_frame += scene.output_interval;
      }
      const auto now = clock::now();
      if (progress && now - last_progress > std::chrono::seconds(2)) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - run_start).count();
        const double rate = s.t / el;
        spdlog::info("t = {:.4f} / {} s, step {}, {:.0f} steps/s, dt = {:.3g} s ({}), ETA {:.0f} s", s.t,
                     scene.end_time, s.step, static_cast<double>(s.step) / el, sim.last_dt(), sim.last_dt_criterion(),
                     rate > 0 ? (scene.end_time - s.t) / rate : 0.0);
      }
    }
  } catch (const RuntimeFailure& e) {
    spdlog::error("run failed: {}", e.what());
    write_series(false);
    write_frame();  // the state it failed in, for diagnosis
    finish("failed", kExitRuntimeFailure, e.what());
    return kExitRuntimeFailure;
  }
  write_series();
  if (last_frame_t != s.t) write_frame();
  finish("completed", kExitOk, "");
  spdlog::info("done: {} steps to t = {:.4f} s in {:.2f} s ({:.3g} particle-steps/s), {} particles out", s.step, s.t,
               summary.wall_seconds, summary.particle_steps_per_second, s.lost.size());
  return kExitOk;
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& options) {
  const std::filesystem::path dir =
      options.output_dir.empty() ? std::filesystem::path(scene.output_directory) : options.output_dir;
  std::error_code ec;
  // Results of an earlier run in the same folder are kept, not overwritten or mixed
  // with this run's frames: that folder is renamed with the time it was moved aside.
  if (std::filesystem::exists(dir / "summary.json", ec)) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::filesystem::path aside;
    for (int k = 0;; ++k) {
      aside = dir.string() + fmt::format(".{:%Y%m%d-%H%M%S}{}", fmt::localtime(now), k ? fmt::format("-{}", k) : "");
      if (!std::filesystem::exists(aside)) break;
    }
    std::filesystem::rename(dir, aside, ec);
    if (ec) {
      spdlog::error("{} holds an earlier run and cannot be moved aside to {}: {}", dir.string(), aside.string(),
                    ec.message());
      return kExitIoError;
    }
    spdlog::info("{} held an earlier run: moved to {}", dir.string(), aside.string());
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    spdlog::error("cannot create the output folder {}: {}", dir.string(), ec.message());
    return kExitIoError;
  }
  {
    std::ofstream probe(dir / ".write_test");
    if (!probe) {
      spdlog::error("the output folder {} is not writable", dir.string());
      return kExitIoError;
    }
  }
  std::filesystem::remove(dir / ".write_test");
  auto logger = make_logger(dir / "run.log");
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  io::write_text_atomic(dir / "scene.resolved.yaml", scene.resolved_text());
  int code = scene.dimension == 2 ? run_dimension<2>(scene, dir, options.progress)
                                  : run_dimension<3>(scene, dir, options.progress);
  spdlog::set_default_logger(previous);
  return code;
}

}  // namespace sph
