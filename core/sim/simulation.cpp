#include "core/sim/simulation.hpp"

// The time loop with output (run_scene); Simulation<D> itself is in simulation_impl.hpp.

#include <omp.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/config/text_match.hpp"
#include "core/io/append_file.hpp"
#include "core/io/checkpoint.hpp"
#include "core/io/partial_file.hpp"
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
    } else if (name == "solid") {  // -1 fluid, 0 the tank's walls, k + 1 geometry.solids[k]
      ff.is_int = true;
      ff.i32.assign(n, 0);
      for (std::size_t i = 0; i < nf; ++i) ff.i32[i] = -1;
      if (s.wall_solid_field != State<D>::kNoField)
        for (std::size_t i = 0; i < nw; ++i)
          ff.i32[nf + i] = static_cast<std::int32_t>(s.walls.extra[s.wall_solid_field][i]);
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

std::shared_ptr<spdlog::logger> make_logger(const std::filesystem::path& log_file, bool append) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file.string(), !append);
  auto logger = std::make_shared<spdlog::logger>("sph", spdlog::sinks_init_list{console, file});
  logger->set_pattern("[%H:%M:%S] %^%l%$ %v");
  logger->flush_on(spdlog::level::info);
  return logger;
}

// SIGINT / SIGTERM / SIGHUP: the run finishes its step, writes a checkpoint and stops (exit 5).
// Before the run loop (setup: nothing computed yet) a signal ends the process at once,
// and so does a second signal at any time: exit 128 + signal (130 for SIGINT), the
// temporary file being written removed, so no partial file is left.
volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_in_loop = 0;  // 1 while the loop can stop with a checkpoint

// C++ linkage, so internal to this file: an `extern "C"` handler is one global symbol,
// and a program defining its own of that name would take its place in the library.
void on_stop_signal(int sig) {
  if (g_stop_signal || !g_in_loop) {
    io::remove_partial_files();
    static const char kSetup[] = "\nsph: stopped during setup or output by a signal; nothing more is written\n";
    static const char kAgain[] = "\nsph: stopped at once by a second signal; the last checkpoint stays\n";
    const char* text = g_stop_signal ? kAgain : kSetup;
    const std::size_t len = g_stop_signal ? sizeof(kAgain) - 1 : sizeof(kSetup) - 1;
    if (::write(STDERR_FILENO, text, len) < 0) {
    }
    ::_exit(128 + sig);
  }
  g_stop_signal = sig;
}

// Installed for the whole of run_scene (setup included) and restored when it returns.
// SIGXFSZ (a file past `ulimit -f`) is ignored so that the write fails with EFBIG and
// the run ends as with a full disk (exit 4, the last good output kept).
struct StopSignals {
  struct sigaction old_int {
  }, old_term{}, old_hup{}, old_xfsz{};
  StopSignals() {
    g_stop_signal = 0;
    g_in_loop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGHUP, &sa, &old_hup);  // the terminal closed: as SIGTERM
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGXFSZ, &ignore, &old_xfsz);
  }
  ~StopSignals() {
    g_in_loop = 0;
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGHUP, &old_hup, nullptr);
    sigaction(SIGXFSZ, &old_xfsz, nullptr);
  }
};

// The next time after t of a series counted on in steps of `interval` from `next`: one
// step at a time as always, but computed where that would take many steps (an interval
// far below dt), so that no interval can stall the loop.
double next_after(double next, double interval, double t) {
  for (int k = 0; k < 64 && next <= t + 1e-12; ++k) next += interval;
  if (next <= t + 1e-12) next = std::max(interval * (std::floor((t + 1e-12) / interval) + 1), std::nextafter(t, 1e300));
  return next;
}

// The run loop's own state, which a checkpoint carries besides the simulation's.
struct LoopState {
  double next_series = 0, next_frame = 0, next_checkpoint = 0, last_frame_t = -1;
  std::uint64_t frame_no = 0, next_frame_time = 0, next_surface = 0;
  std::int64_t series_bytes = 0;  // length of series.csv when the checkpoint was taken
  std::uint8_t warned_mach = 0, warned_density = 0;
  double wall_seconds = 0;  // of the run so far, before this process
  std::vector<std::pair<double, std::string>> pvd;

  void save(io::ByteWriter& w) const {
    w.put(next_series);
    w.put(next_frame);
    w.put(next_checkpoint);
    w.put(last_frame_t);
    w.put(frame_no);
    w.put(next_frame_time);
    w.put(next_surface);
    w.put(series_bytes);
    w.put(warned_mach);
    w.put(warned_density);
    w.put(wall_seconds);
    w.put<std::uint64_t>(pvd.size());
    for (const auto& [t, f] : pvd) {
      w.put(t);
      w.put_string(f);
    }
  }
  void restore(io::ByteReader& r) {
    next_series = r.get<double>();
    next_frame = r.get<double>();
    next_checkpoint = r.get<double>();
    last_frame_t = r.get<double>();
    frame_no = r.get<std::uint64_t>();
    next_frame_time = r.get<std::uint64_t>();
    next_surface = r.get<std::uint64_t>();
    series_bytes = r.get<std::int64_t>();
    warned_mach = r.get<std::uint8_t>();
    warned_density = r.get<std::uint8_t>();
    wall_seconds = r.get<double>();
    const auto n = r.get<std::uint64_t>();
    pvd.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = r.get<double>();
      pvd.emplace_back(t, r.get_string());
    }
  }
};

namespace fs = std::filesystem;

// Checkpoint files in dir/checkpoints, newest (highest step) first.
std::vector<fs::path> checkpoint_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec))
    if (e.path().extension() == ".ckpt") out.push_back(e.path());
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() > b.filename(); });
  return out;
}

// What an allocation that failed needed against what this process and machine have.
std::string memory_report(const Scene& scene) {
  auto gib = [](double b) { return b / (1024.0 * 1024.0 * 1024.0); };
  double rss = 0, available = -1;
  std::ifstream status("/proc/self/status"), meminfo("/proc/meminfo");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) rss = std::atof(line.c_str() + 6) * 1024.0;  // the peak resident
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemAvailable:", 0) == 0) available = std::atof(line.c_str() + 13) * 1024.0;
  const double total = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  std::string limit = "none";
  if (struct rlimit as{}; getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    limit = fmt::format("{:.3g} GiB", gib(static_cast<double>(as.rlim_cur)));
  return fmt::format(
      "out of memory: an allocation failed. The scene needs about {:.3g} GiB ({:.3g} particles, the scene check's "
      "estimate); this process held up to {:.3g} GiB; the machine has {:.3g} GiB available of {:.3g} GiB, and the "
      "address-space limit (ulimit -v) is {}. Raise dx (memory goes as dx^-{}), or run where more memory is free",
      gib(scene.estimated_bytes), scene.estimated_particles, gib(rss), available < 0 ? 0.0 : gib(available), gib(total),
      limit, scene.dimension);
}

// An output folder is one run's at a time: an exclusive flock on DIR/.sph.lock, held
// until the process ends. The kernel drops it on any exit, SIGKILL included, so a lock
// file left behind never blocks a later run or --resume; the holder writes its pid in it.
class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() { release(); }
  // "" once held; else why not (another run holds it, with its pid).
  std::string take(const fs::path& dir) {
    release();
    const fs::path file = dir / ".sph.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      return fmt::format("the output folder {} is not writable: cannot create its lock file {}: {}", dir.string(),
                         file.string(), std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      release();
      return fmt::format(
          "another sph run (pid {}) is writing to {}: wait for it to end, or give another -o (two runs in one folder "
          "would mix their files)",
          pid.substr(0, pid.find_first_not_of("0123456789")), dir.string());
    }
    const std::string pid = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    }  // the pid is for messages only
    return "";
  }
  void release() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// The step of series.csv's last row within its first `bytes` (a resumed run's file), -1
// if none: the row a run ends with is not written twice.
long last_series_step(const fs::path& file, long long bytes) {
  std::ifstream in(file, std::ios::binary);
  const long long from = std::max(0LL, bytes - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(bytes - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  tail.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  while (!tail.empty() && tail.back() == '\n') tail.pop_back();
  const std::size_t start = tail.rfind('\n') == std::string::npos ? 0 : tail.rfind('\n') + 1;
  // t,dt,step,...: the third field
  const std::size_t a = tail.find(',', start), b = a == std::string::npos ? a : tail.find(',', a + 1);
  if (b == std::string::npos || !std::isdigit(static_cast<unsigned char>(tail[start]))) return -1;
  return std::atol(tail.c_str() + b + 1);
}

template <int D>
int run_dimension(const Scene& scene, const fs::path& dir, const RunOptions& options,
                  std::unique_ptr<Simulation<D>> built) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  io::RunSummary summary;
  summary.scene_file = scene.file;
  summary.scene_name = scene.name;
  summary.scene_hash = io::fnv1a_hex(scene.resolved_text());
  summary.dimension = D;
  summary.end_time = scene.end_time;
  summary.threads = omp_get_max_threads();

  summary.fluid_particles = built->state().fluid.size();
  summary.wall_particles = built->state().walls.size();
  summary.bytes_per_particle = built->state().fluid.bytes_per_particle();
  LoopState loop;
  loop.next_series = scene.series_interval;
  loop.next_frame = scene.output_interval;
  loop.next_checkpoint = scene.checkpoint_interval;
  if (options.resume) {  // the newest checkpoint that reads back whole and fits this scene
    std::string why_not;
    bool restored = false;
    for (const fs::path& file : checkpoint_files(dir)) {
      std::string why;
      std::optional<std::string> payload = io::read_checkpoint(file, D, why);
      try {
        if (payload) {
          io::ByteReader r(*payload);
          if (r.get_string() != summary.scene_hash)
            throw std::runtime_error("was written for another scene (scene.resolved.yaml was changed)");
          built->restore_state(r);
          loop.restore(r);
          if (!r.done()) throw std::runtime_error("has data beyond what this program reads");
          // The lists the checkpoint was taken after, rebuilt from the same particles (the
          // uninterrupted run's at_list_rebuild), before anything reads them.
          built->at_list_rebuild(false);
          spdlog::info("resuming from {} at t = {:.6f} s (step {})", file.string(), built->state().t,
                       built->state().step);
          restored = true;
          break;
        }
      } catch (const std::exception& e) {
        why = e.what();
        built = std::make_unique<Simulation<D>>(scene);  // undo a partial restore
      }
      spdlog::warn("checkpoint {} {}: skipped", file.string(), why);
      why_not += fmt::format("\n  {}: {}", file.string(), why);
    }
    if (!restored) {
      spdlog::error("no checkpoint in {}/checkpoints to resume from{}", dir.string(),
                    why_not.empty() ? " (none was written)" : why_not);
      return kExitSceneError;
    }
  }
  Simulation<D>& sim = *built;
  State<D>& s = sim.state();
  spdlog::info("scene {} ({}D): {} fluid + {} wall particles, dx = {} m, h = {:.5g} m, c0 = {:.4g} m/s", scene.name, D,
               s.fluid.size(), s.walls.size(), scene.dx, scene.h, scene.c0);
  spdlog::info("{} dt = {:.4g} s ({}), end time {} s, {} threads", options.resume ? "current" : "first", sim.last_dt(),
               sim.last_dt_criterion(), scene.end_time, summary.threads);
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
        (scene.end_time - s.t) / sim.last_dt());
  }
  // A wall model that needs deeper walls than the tank has (PluginEntry::min_wall_depth_h).
  if (const PluginEntry* wall =
          scene.has_tank
              ? scene.registry().find("boundary", scene.resolved["physics"]["boundary"]["type"].as<std::string>())
              : nullptr;
      wall && wall->min_wall_depth_h > 0) {
    const double row = row_spacing(scene.dx, scene.lattice), depth = scene.tank_layers * row;
    if (depth < wall->min_wall_depth_h * scene.h)
      spdlog::warn(
          "{} with walls {} rows deep ({:.3g} m) against h = {:.3g} m: {}; geometry.tank.layers = {} makes them "
          "{} h deep",
          wall->name, scene.tank_layers, depth, scene.h, wall->min_wall_depth_why,
          static_cast<int>(std::ceil(wall->min_wall_depth_h * scene.h / row)), wall->min_wall_depth_h);
  }

  fs::create_directories(dir / "frames");
  io::PvdIndex pvd(dir / "particles.pvd");
  io::AppendFile series;
  const MeasurementSpec& spec = scene.measurements;
  long last_row_step = -1;  // the step of series.csv's last row
  if (options.resume) {
    series.open(dir / "series.csv", loop.series_bytes);
    last_row_step = last_series_step(dir / "series.csv", loop.series_bytes);
    // Frames deleted since the checkpoint are not listed: the index names only files that exist.
    std::vector<std::pair<double, std::string>> frames;
    for (const auto& entry : loop.pvd)
      if (fs::exists(dir / entry.second)) frames.push_back(entry);
    if (frames.size() != loop.pvd.size())
      spdlog::warn("{} of the {} frames particles.pvd listed at the checkpoint are missing from {}: no longer listed",
                   loop.pvd.size() - frames.size(), loop.pvd.size(), (dir / "frames").string());
    pvd.reset(frames);
  } else {
    series.open(dir / "series.csv");
    std::string extra_columns;  // the scene's probes, gauges, forces and floating bodies
    for (const Probe& p : spec.probes) extra_columns += ",p_" + p.name;
    for (const Gauge& g : spec.gauges) extra_columns += ",h_" + g.name;
    for (const ForceRegion& r : spec.forces)
      extra_columns +=
          D == 2 ? fmt::format(",F_{0}_x,F_{0}_z", r.name) : fmt::format(",F_{0}_x,F_{0}_y,F_{0}_z", r.name);
    for (const auto& b : s.floating) {  // floating bodies: centre of mass (m), 2D also the angle (rad)
      const std::string& name = scene.solids[b.solid].name;
      const std::string n = name.empty() ? fmt::format("solid{}", b.solid) : name;
      extra_columns += D == 2 ? fmt::format(",{0}_x,{0}_z,{0}_angle", n) : fmt::format(",{0}_x,{0}_y,{0}_z", n);
    }
    series.append(
        "# t: s; dt: s; energies: J (2D: per m of width); speeds: m/s; mach: max speed / c0; "
        "front, front_joined, column_height: m; "
        "pressures (p_*): Pa; water levels (h_*): m; forces (F_*): N (2D: per m of width); floating bodies' centres "
        "(NAME_x, ...): m, "
        "angles (NAME_angle, about y, +z towards +x): rad\n"
        "t,dt,step,kinetic_energy,potential_energy,thermal_energy,total_energy,max_speed,front,front_joined,"
        "column_height,mean_pressure_fluid,mean_pressure_all,max_density_deviation,mach,particles_out,dt_criterion" +
        extra_columns + "\n");
  }
  // healthy false: the state that failed, whose positions may be NaN: no neighbour search
  // for the probes and forces, which are written as NaN.
  auto write_series = [&](bool healthy = true) {
    if (healthy && s.step == last_row_step) return;  // this state's row is written already (the last step)
    last_row_step = s.step;
    PhaseTimer timer(sim.times().output, &sim.times().neighbours);
    const Measurements m = sim.measure();
    std::string row = fmt::format(
        "{:.9g},{:.6g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{:.4g},{},{}",
        s.t, sim.last_dt(), s.step, m.kinetic, m.potential, m.thermal, m.kinetic + m.potential + m.thermal, m.max_speed,
        m.front, m.front_joined, m.column_height, m.mean_p_fluid, m.mean_p_all, m.max_density_deviation,
        m.max_speed / scene.c0, s.lost.size(), sim.last_dt_criterion());
    // Weak compressibility holds while the flow stays below Mach 0.1 (density varies about
    // Mach^2, 1%): said once each, the first time a limit is passed.
    if (!loop.warned_mach && m.max_speed > 0.1 * scene.c0) {
      loop.warned_mach = 1;
      spdlog::warn(
          "Mach number {:.3f} (max speed {:.3g} m/s, c0 {:.3g} m/s) passes 0.1 at t = {:.4f} s: raise "
          "fluid.c0 (or c0_coefficient) to at least 10 times the largest speed",
          m.max_speed / scene.c0, m.max_speed, scene.c0, s.t);
    }
    if (!loop.warned_density && m.max_density_deviation > 0.03) {
      loop.warned_density = 1;
      spdlog::warn(
          "density varies by {:.1f}% (max |rho/rho0 - 1|) at t = {:.4f} s, beyond 3% (hydrostatic "
          "compression alone gives about 1% at c0 = 10 sqrt(g H)): raise fluid.c0 or lower time_step.cfl",
          100 * m.max_density_deviation, s.t);
    }
    if (healthy) {
      const auto samples = sim.sample();
      for (double p : samples.probe_p) row += fmt::format(",{:.6g}", p);
      for (double h : samples.gauge_h) row += fmt::format(",{:.6g}", h);
      for (const auto& F : samples.force)
        for (int d = 0; d < D; ++d) row += fmt::format(",{:.6g}", F[static_cast<std::size_t>(d)]);
    } else {
      for (std::size_t k = 0; k < spec.probes.size() + spec.gauges.size() + D * spec.forces.size(); ++k) row += ",nan";
    }
    for (const auto& b : s.floating) {
      for (int d = 0; d < D; ++d) row += fmt::format(",{:.9g}", b.pose.at[d]);
      if (D == 2) row += fmt::format(",{:.9g}", std::atan2(b.pose.rotation(0, D - 1), b.pose.rotation(0, 0)));
    }
    series.append(row + "\n");
    if (series.buffered() > (1u << 16)) series.flush();
  };
  // Free-surface particles at the scene's surface_times: the first state at or after each.
  auto write_surfaces = [&] {
    while (loop.next_surface < spec.surface_times.size() && s.t >= spec.surface_times[loop.next_surface] - 1e-12) {
      PhaseTimer timer(sim.times().output, &sim.times().neighbours);
      const double asked = spec.surface_times[loop.next_surface];
      fs::create_directories(dir / "surface");
      std::string csv = fmt::format("# free-surface fluid particles at t = {:.9g} s (asked for {} s); m\n{}\n", s.t,
                                    asked, D == 2 ? "x,z" : "x,y,z");
      for (const Vec<D>& x : sim.free_surface())
        csv += D == 2 ? fmt::format("{:.6g},{:.6g}\n", x[0], x[1])
                      : fmt::format("{:.6g},{:.6g},{:.6g}\n", x[0], x[1], x[2]);
      io::write_text_atomic(dir / "surface" / fmt::format("surface_{:.4f}.csv", asked), csv);
      ++loop.next_surface;
    }
  };
  auto write_frame = [&] {
    if (!scene.write_frames) return;
    PhaseTimer timer(sim.times().output);
    const std::string name = fmt::format("frames/frame_{:05d}.vtu", loop.frame_no++);
    io::write_vtu(dir / name, make_frame(s, scene.output_fields));
    pvd.add(s.t, name);
    loop.last_frame_t = s.t;
    series.flush();  // the series as far as the frames go
  };
  // The last two checkpoints are kept: the newer may be the one a kill interrupted.
  auto write_checkpoint = [&] {
    PhaseTimer timer(sim.times().output);
    series.flush();
    // The loop's state as a resumed run starts it: the files' extent and the wall time so far.
    LoopState saved = loop;
    saved.series_bytes = series.size();
    saved.pvd = pvd.entries();
    saved.wall_seconds += std::chrono::duration<double>(clock::now() - t0).count();
    io::ByteWriter w;
    w.put_string(summary.scene_hash);
    sim.save_state(w);
    saved.save(w);
    fs::create_directories(dir / "checkpoints");
    io::write_checkpoint(dir / "checkpoints" / fmt::format("step_{:012d}.ckpt", s.step), D, w.bytes());
    const auto files = checkpoint_files(dir);
    for (std::size_t k = 2; k < files.size(); ++k) fs::remove(files[k]);
  };
  auto finish = [&](const std::string& status, int code, const std::string& message, const std::string& cause = "") {
    series.flush();
    summary.status = status;
    summary.exit_code = code;
    summary.message = message;
    summary.failure_cause = cause;
    summary.t = s.t;
    summary.steps = s.step;
    summary.particles_out = s.lost.size();
    summary.wall_seconds = loop.wall_seconds + std::chrono::duration<double>(clock::now() - t0).count();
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
    if (s.through_walls > 0)
      summary.notes.push_back({"through_walls", fmt::format("{} fluid particles passed through the tank's walls "
                                                            "and were removed (particles_out.csv)",
                                                            s.through_walls)});
    if (s.fluid.size()) {
      const double listed = static_cast<double>(s.fluid_fluid.entries() + s.fluid_walls.entries());
      summary.notes.push_back(
          {"neighbour_list",
           fmt::format("{:.1f} listed neighbours per fluid particle (support + skin {:.3g} m), {} bytes of lists",
                       listed / static_cast<double>(s.fluid.size()), s.skin,
                       s.fluid_fluid.bytes() + s.fluid_walls.bytes() + s.wall_fluid.bytes())});
    }
    if (!s.lost_time.empty()) {
      std::string csv =
          "# particles removed after leaving the domain or passing through a wall; SI units\n"
          "id,t,x,y_or_z,z,vx,vy_or_vz,vz,cause\n";
      for (std::size_t i = 0; i < s.lost.size(); ++i) {
        csv += fmt::format("{},{:.9g}", s.lost.id[i], s.lost_time[i]);
        for (int d = 0; d < 3; ++d) csv += d < D ? fmt::format(",{:.9g}", s.lost.r[i][d]) : ",";
        for (int d = 0; d < 3; ++d) csv += d < D ? fmt::format(",{:.9g}", s.lost.v[i][d]) : ",";
        csv += s.lost_cause[i] == 2 ? ",through_wall\n" : ",left_domain\n";
      }
      io::write_text_atomic(dir / "particles_out.csv", csv);
    }
    io::write_text_atomic(dir / "summary.json", summary.to_json());
    return code;
  };

  // A checkpoint falls due at its simulated time and is taken at the next neighbour-list
  // rebuild (Simulation::at_list_rebuild), forced after kCheckpointWait steps without one:
  // both rules depend on the simulation only, so a resumed run repeats them.
  // The first is taken at the start, so that a run which fails early keeps one too.
  constexpr long kCheckpointWait = 200;
  bool checkpoint_due = scene.checkpoint_interval > 0 && !options.resume;
  long waited = 0;
  auto last_progress = clock::now();
  const auto run_start = clock::now();
  const long steps_before = s.step;
  const double t_before = s.t;
  g_in_loop = 1;  // from here a first signal stops the run after a checkpoint
  try {
    if (!options.resume) {
      write_series();
      write_frame();
      write_surfaces();
      passed(scene.frame_times, loop.next_frame_time, s.t);  // those at t = 0 are the first frame
    }
    while (s.t < scene.end_time - 1e-12 && (scene.max_steps == 0 || s.step < scene.max_steps)) {
      if (checkpoint_due || g_stop_signal) {
        // At step 0 the lists are the constructor's, just built: rebuilt again at once.
        if (sim.at_list_rebuild(g_stop_signal || waited >= kCheckpointWait || s.step == 0)) {
          write_checkpoint();
          checkpoint_due = false;
          waited = 0;
          if (g_stop_signal) {
            const char* name = g_stop_signal == SIGINT ? "SIGINT" : (g_stop_signal == SIGHUP ? "SIGHUP" : "SIGTERM");
            spdlog::warn(
                "{}: stopped at t = {:.6f} s (step {}) after writing a checkpoint; go on with: sph run "
                "--resume {}",
                name, s.t, s.step, shell_quoted(dir.string()));
            finish("interrupted", kExitInterrupted, fmt::format("stopped by {}; resume with sph run --resume", name));
            return kExitInterrupted;
          }
        } else {
          ++waited;
        }
      }
      sim.advance();
      if (s.t >= loop.next_series - 1e-12) {
        write_series();
        loop.next_series = next_after(loop.next_series, scene.series_interval, s.t);
      }
      write_surfaces();
      const bool at_frame_time = passed(scene.frame_times, loop.next_frame_time, s.t);
      if (s.t >= loop.next_frame - 1e-12 || at_frame_time) {
        write_frame();
        loop.next_frame = next_after(loop.next_frame, scene.output_interval, s.t);
      }
      if (scene.checkpoint_interval > 0 && s.t >= loop.next_checkpoint - 1e-12) {
        checkpoint_due = true;
        loop.next_checkpoint = next_after(loop.next_checkpoint, scene.checkpoint_interval, s.t);
      }
      // Every 2 s of wall time: series.csv written out (never more than that behind) and
      // the progress line.
      const auto now = clock::now();
      if (now - last_progress <= std::chrono::seconds(2)) continue;
      last_progress = now;
      series.flush();
      if (options.progress) {
        const double el = std::chrono::duration<double>(now - run_start).count();
        const double rate = (s.t - t_before) / el;
        spdlog::info("t = {:.4f} / {} s, step {}, {:.0f} steps/s, dt = {:.3g} s ({}), ETA {:.0f} s", s.t,
                     scene.end_time, s.step, static_cast<double>(s.step - steps_before) / el, sim.last_dt(),
                     sim.last_dt_criterion(), rate > 0 ? (scene.end_time - s.t) / rate : 0.0);
      }
    }
    write_series();
    if (loop.last_frame_t != s.t) write_frame();
    finish("completed", kExitOk, "");
  } catch (const RuntimeFailure& e) {
    spdlog::error("run failed ({}): {}", e.cause(), e.what());
    write_series(false);
    // The state it failed in, for diagnosis, beside the frames (which stay the good ones);
    // the last checkpoint stays too.
    if (scene.write_frames) {
      PhaseTimer timer(sim.times().output);
      io::write_vtu(dir / "failed_state.vtu", make_frame(s, scene.output_fields));
      spdlog::info("the failed state is in {}; the last good frame is {}", (dir / "failed_state.vtu").string(),
                   loop.frame_no ? fmt::format("frames/frame_{:05d}.vtu", loop.frame_no - 1) : "none");
    }
    finish("failed", kExitRuntimeFailure, e.what(), e.cause());
    return kExitRuntimeFailure;
  } catch (const std::bad_alloc&) {
    const std::string why = memory_report(scene);
    spdlog::error("run failed (memory) at t = {:.6f} s (step {}): {}", s.t, s.step, why);
    write_series(false);
    finish("failed", kExitRuntimeFailure, why, "memory");
    return kExitRuntimeFailure;
  } catch (const OutputError& e) {
    // Disk full or past the file-size limit: what was written whole stays (no half row,
    // no temporary file); rows that cannot be written are dropped, and summary.json,
    // small, says why if it can still be written.
    spdlog::error("{}", e.what());
    try {  // the rows so far, if series.csv itself is not what failed
      series.flush();
    } catch (const OutputError&) {
      series.discard();
    }
    try {
      finish("failed", kExitIoError, e.what(), "output");
    } catch (const std::exception& again) {
      spdlog::error("summary.json cannot be written either: {}", again.what());
    }
    return kExitIoError;
  }
  spdlog::info("done: {} steps to t = {:.4f} s in {:.2f} s ({:.3g} particle-steps/s), {} particles out", s.step, s.t,
               summary.wall_seconds, summary.particle_steps_per_second, s.lost.size());
  return kExitOk;
}

template <int D>
int run_in(const Scene& scene, const RunOptions& options) {
  const fs::path dir = options.output_dir.empty() ? fs::path(scene.output_directory) : options.output_dir;
  StopSignals signals;  // a signal during setup ends the process at once: nothing is computed yet
  // The particles first, before any folder is made: a scene the run cannot start (too
  // little memory, a first dt below what a run can take) leaves nothing behind.
  std::unique_ptr<Simulation<D>> built;
  try {
    built = std::make_unique<Simulation<D>>(scene);
  } catch (const std::bad_alloc&) {
    spdlog::error("{}", memory_report(scene));
    return kExitRuntimeFailure;
  }
  if (!options.resume && !(built->last_dt() >= 1e-12))  // the health check's floor (dt_collapse)
    throw SceneError({SceneIssue{
        scene.file, 0, 0, "fluid",
        fmt::format("the first time step would be {:.3g} s ({}), below the 1e-12 s a run can take: c0 = {:.4g} m/s "
                    "and h = {:.4g} m; give a c0 (or c0_coefficient) of the flow's speed scale times 10 to 40",
                    built->last_dt(), built->last_dt_criterion(), scene.c0, scene.h)}});
  // An interval below the first dt gives a row every step while dt stays above it: what an
  // impact pressure wants (configs/spheric_test2.yaml samples at 1e-4 s against a first dt
  // of 1.13e-4 s), so said, not refused; the 10^6 rows the check allows bound the file.
  if (!options.resume && scene.series_interval < built->last_dt())
    spdlog::warn(
        "output.series_interval {} s is shorter than the first time step, {:.4g} s ({}): series.csv gets a row every "
        "step while dt stays above the interval",
        scene.series_interval, built->last_dt(), built->last_dt_criterion());

  std::error_code ec;
  FolderLock lock;
  auto lock_or_refuse = [&]() {
    const std::string why = lock.take(dir);
    if (!why.empty()) spdlog::error("{}", why);
    return why.empty();
  };
  if (options.resume && !fs::is_directory(dir, ec)) {
    spdlog::error("{} is not a results folder: nothing to resume", dir.string());
    return kExitSceneError;
  }
  if (fs::is_directory(dir, ec) && !lock_or_refuse()) return kExitIoError;
  // Results of an earlier run in the same folder are kept, not overwritten or mixed
  // with this run's frames: that folder is renamed with the time it was moved aside.
  // So are a killed or stopped run's files (no summary.json yet): a new run would mix its
  // frames and checkpoints with theirs (`--resume` goes on with them instead).
  const bool earlier = fs::exists(dir / "summary.json", ec) || fs::exists(dir / "scene.resolved.yaml", ec) ||
                       fs::exists(dir / "checkpoints", ec) || fs::exists(dir / "series.csv", ec);
  if (!options.resume && earlier) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    fs::path aside;
    for (int k = 0;; ++k) {
      aside = dir.string() + fmt::format(".{:%Y%m%d-%H%M%S}{}", fmt::localtime(now), k ? fmt::format("-{}", k) : "");
      if (!fs::exists(aside)) break;
    }
    fs::rename(dir, aside, ec);
    if (ec) {
      spdlog::error("{} holds an earlier run and cannot be moved aside to {}: {}", dir.string(), aside.string(),
                    ec.message());
      return kExitIoError;
    }
    lock.release();  // it went along with the earlier run
    spdlog::info("{} held an earlier run: moved to {}", dir.string(), aside.string());
  }
  if (options.resume) {  // a completed run has nothing to go on with
    std::ifstream in(dir / "summary.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("\"status\": \"completed\"") != std::string::npos) {
      spdlog::error("the run in {} completed (summary.json): there is nothing to resume", dir.string());
      return kExitSceneError;
    }
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    spdlog::error("cannot create the output folder {}: {}", dir.string(), ec ? ec.message() : "not a folder");
    return kExitIoError;
  }
  if (!lock_or_refuse()) return kExitIoError;
  {
    std::ofstream probe(dir / ".write_test");
    if (!probe) {
      spdlog::error("the output folder {} is not writable: {}", dir.string(), std::strerror(errno));
      return kExitIoError;
    }
  }
  fs::remove(dir / ".write_test", ec);
  std::shared_ptr<spdlog::logger> logger;
  try {
    logger = make_logger(dir / "run.log", options.resume);
  } catch (const spdlog::spdlog_ex& e) {
    spdlog::error("cannot write the log {}: {}", (dir / "run.log").string(), e.what());
    return kExitIoError;
  }
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  int code = kExitIoError;
  try {
    if (!options.resume) io::write_text_atomic(dir / "scene.resolved.yaml", scene.resolved_text());
    code = run_dimension<D>(scene, dir, options, std::move(built));
  } catch (const OutputError& e) {  // disk full, folder removed, ...
    spdlog::error("{}", e.what());
    code = kExitIoError;
  } catch (const fs::filesystem_error& e) {
    spdlog::error("{}", e.what());
    code = kExitIoError;
  } catch (const std::bad_alloc&) {
    spdlog::error("{}", memory_report(scene));
    code = kExitRuntimeFailure;
  } catch (...) {
    spdlog::set_default_logger(previous);
    throw;
  }
  spdlog::set_default_logger(previous);
  return code;
}

}  // namespace

int run_scene(const Scene& scene, const RunOptions& options) {
  return scene.dimension == 2 ? run_in<2>(scene, options) : run_in<3>(scene, options);
}

}  // namespace sph
