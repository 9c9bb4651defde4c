#include "core/sim/simulation.hpp"

#include <omp.h>

#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/io/vtk_writer.hpp"
#include "core/physics/rhs.hpp"

namespace sph {

// ---- construction -------------------------------------------------------------------

template <int D>
Simulation<D>::Simulation(const Scene& scene) : scene_(scene) {
  const Registry& reg = builtin_registry();
  const BuildContext ctx = scene.build_context();
  const YAML::Node& r = scene.resolved;
  const YAML::Node phys = r["physics"];
  model_.kernel = reg.build<Kernel<D>>("kernel", phys["kernel"], ctx);
  model_.eos = reg.build<std::shared_ptr<EquationOfState>>("eos", phys["eos"], ctx);
  model_.viscosity = reg.build<Viscosity>("viscosity", phys["viscosity"], ctx);
  model_.diffusion = reg.build<DensityDiffusion>("density_diffusion", phys["density_diffusion"], ctx);
  model_.filter = reg.build<std::shared_ptr<DensityFilter<D>>>("density_filter", phys["density_filter"], ctx);
  model_.boundary = reg.build<std::shared_ptr<BoundaryModel<D>>>("boundary", phys["boundary"], ctx);
  model_.xsph = reg.build<XsphSettings>("xsph", phys["xsph"], ctx);
  model_.integrator = reg.build<std::shared_ptr<Integrator<D>>>("integrator", r["integrator"], ctx);
  model_.time_step = reg.build<std::shared_ptr<TimeStepControl<D>>>("time_step", r["time_step"], ctx);
  support_ = kernel_support(model_.kernel);

  s_.h = scene.h;
  s_.dx = scene.dx;
  s_.rho0 = scene.rho0;
  s_.c0 = scene.c0;
  for (int d = 0; d < D; ++d) s_.gravity[d] = scene.gravity[d];

  const int up = D - 1;
  const double g = std::abs(scene.gravity[up]);
  const double cell_volume = std::pow(scene.dx, D) / (scene.lattice == "bcc" ? 2.0 : 1.0);
  // Mass = density x lattice volume, with the hydrostatic density: the mass is then
  // consistent with the density, so a kernel sum (a Shepard or MLS filter) gives back
  // the hydrostatic density instead of rho0 (which would wipe out the initial pressure).

  // Fluid: each block on its lattice, hydrostatic density from the block's free surface.
  std::uint32_t next_id = 0;
  for (const auto& block : scene.fluid_blocks) {
    const auto pts = lattice_points<D>(block.box, scene.dx, scene.lattice);
    const std::size_t first = s_.fluid.size();
    s_.fluid.resize(first + pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::size_t i = first + k;
      s_.fluid.r[i] = pts[k];
      for (int d = 0; d < D; ++d) s_.fluid.v[i][d] = block.velocity[d];
      s_.fluid.rho[i] = model_.eos->density(scene.rho0 * g * (block.box.max[up] - pts[k][up]));
      s_.fluid.m[i] = s_.fluid.rho[i] * cell_volume;
      s_.fluid.id[i] = next_id++;
    }
  }
  // Walls: hydrostatic under a fluid block (within one support horizontally), else rho0.
  if (scene.has_tank) {
    const auto pts = tank_wall_points<D>(scene.tank, scene.tank_layers, scene.dx, scene.lattice);
    s_.walls.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      s_.walls.r[i] = pts[i];
      s_.walls.id[i] = next_id++;
      double rho = scene.rho0;
      for (const auto& block : scene.fluid_blocks) {
        bool under = pts[i][up] <= block.box.max[up];
        for (int d = 0; d < up; ++d)
          under = under && pts[i][d] >= block.box.min[d] - support_ && pts[i][d] <= block.box.max[d] + support_;
        if (under) rho = std::max(rho, model_.eos->density(scene.rho0 * g * (block.box.max[up] - pts[i][up])));
      }
      s_.walls.rho[i] = rho;
      s_.walls.m[i] = rho * cell_volume;
    }
  }
  sort_neighbours();
  derive(s_);
  rhs(s_);  // forces at t = 0 for the first time step
  const TimeStepChoice first = model_.time_step->next(s_);
  dt_ = first.dt;
  dt_criterion_ = first.criterion;
}

// ---- the stepper --------------------------------------------------------------------

template <int D>
void Simulation<D>::rhs(State<D>& s) {
  compute_rhs<D>(s, model_.kernel, model_.viscosity, model_.diffusion, model_.xsph,
                 model_.boundary->walls_evolve_density(s));
}

template <int D>
void Simulation<D>::derive(State<D>& s) {
  model_.boundary->after_update(s);
  model_.eos->apply(s.fluid.rho, s.fluid.p, s.fluid.c);
  model_.eos->apply(s.walls.rho, s.walls.p, s.walls.c);
  for (ParticleSet<D>* set : {&s.fluid, &s.walls}) {
    const auto n = static_cast<long>(set->size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) set->p_rho2[i] = set->p[i] / (set->rho[i] * set->rho[i]);
  }
}

template <int D>
void Simulation<D>::sort_neighbours() {
  ParticleSet<D>& f = s_.fluid;
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity());
  Vec<D> hi = -lo;
  double vmax2 = 0, amax2 = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    lo = lo.cwiseMin(f.r[i]);
    hi = hi.cwiseMax(f.r[i]);
    vmax2 = std::max({vmax2, f.v[i].squaredNorm(), f.drdt[i].squaredNorm()});
    amax2 = std::max(amax2, f.dvdt[i].squaredNorm());
  }
  if (f.size() == 0) lo = hi = Vec<D>::Zero();
  // Skin: twice the largest displacement a particle can make in the coming step
  // (velocity plus what the acceleration adds), with a 50% margin; so a pair that
  // comes within the support during the step is in the list built now.
  const double dt = dt_ > 0 ? dt_ : 0.0;
  s_.skin = std::max(0.01 * support_, 3.0 * dt * (std::sqrt(vmax2) + dt * std::sqrt(amax2)));
  const double radius = support_ + s_.skin;
  s_.grid.cover(lo, hi, radius);
  f.gather(s_.grid.sort(f.r, s_.fluid_cells));
  s_.walls.gather(s_.grid.sort(s_.walls.r, s_.wall_cells));
  build_neighbour_list(s_.grid, f.r, f.size(), f.r, s_.fluid_cells, radius, s_.fluid_fluid);
  build_neighbour_list(s_.grid, f.r, f.size(), s_.walls.r, s_.wall_cells, radius, s_.fluid_walls);
  if (model_.boundary->walls_evolve_density(s_))
    build_neighbour_list(s_.grid, s_.walls.r, s_.wall_cells.binned, f.r, s_.fluid_cells, radius, s_.wall_fluid);
}

template <int D>
void Simulation<D>::remove_lost_particles() {
  ParticleSet<D>& f = s_.fluid;
  const Box& dom = scene_.domain;
  std::vector<std::uint32_t> keep, lost;
  auto inside = [&](const Vec<D>& x) {
    for (int d = 0; d < D; ++d)
      if (!(x[d] >= dom.min[d] && x[d] <= dom.max[d])) return false;  // also catches NaN
    return true;
  };
  std::size_t n_out = 0;
  for (std::size_t i = 0; i < f.size(); ++i) n_out += inside(f.r[i]) ? 0 : 1;
  if (n_out == 0) return;
  keep.reserve(f.size() - n_out);
  for (std::size_t i = 0; i < f.size(); ++i) (inside(f.r[i]) ? keep : lost).push_back(static_cast<std::uint32_t>(i));
  const std::size_t first = s_.lost.size();
  s_.lost.resize(first + lost.size());
  for (std::size_t k = 0; k < lost.size(); ++k) {
    const std::uint32_t i = lost[k];
    s_.lost.r[first + k] = f.r[i];
    s_.lost.v[first + k] = f.v[i];
    s_.lost.rho[first + k] = f.rho[i];
    s_.lost.p[first + k] = f.p[i];
    s_.lost.m[first + k] = f.m[i];
    s_.lost.id[first + k] = f.id[i];
    s_.lost_time.push_back(s_.t);
    spdlog::warn("particle {} left the domain at t = {:.4f} s at ({}) and was removed", f.id[i], s_.t,
                 fmt::join(f.r[i].data(), f.r[i].data() + D, ", "));
  }
  f.gather(keep);
  if (static_cast<long>(lost.size()) > scene_.max_lost_per_step || f.size() == 0)
    throw RuntimeFailure(
        fmt::format("{} fluid particles left the domain in one step at t = {:.6f} s (step {}), {} "
                    "remain (max_lost_per_step = {}): the flow has blown up; a smaller time step "
                    "(time_step.cfl) or a larger c0 usually cures it",
                    lost.size(), s_.t, s_.step, f.size(), scene_.max_lost_per_step));
}

template <int D>
void Simulation<D>::check_health() const {
  const ParticleSet<D>& f = s_.fluid;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!std::isfinite(f.rho[i]) || !f.v[i].allFinite())
      throw RuntimeFailure(fmt::format("NaN or Inf in particle {} at ({}) at t = {:.6f} s (step {})", f.id[i],
                                       fmt::join(f.r[i].data(), f.r[i].data() + D, ", "), s_.t, s_.step));
  if (!(dt_ > 1e-12))
    throw RuntimeFailure(
        fmt::format("time step collapsed to {:.3g} s at t = {:.6f} s ({} criterion)", dt_, s_.t, dt_criterion_));
}

// ---- the time loop ------------------------------------------------------------------

template <int D>
void Simulation<D>::advance() {
  sort_neighbours();
  model_.integrator->step(s_, dt_, *this);
  s_.t += dt_;
  ++s_.step;
  const long every = model_.filter->every();
  if (every > 0 && s_.step % every == 0) {
    model_.filter->apply(s_, model_.kernel);
    derive(s_);
  }
  remove_lost_particles();
  const TimeStepChoice next = model_.time_step->next(s_);
  dt_ = next.dt;
  dt_criterion_ = next.criterion;
  check_health();
}

template <int D>
void Simulation<D>::run_until(double t_end) {
  while (s_.t < t_end - 1e-12 && (scene_.max_steps == 0 || s_.step < scene_.max_steps)) {
    dt_ = std::min(dt_, t_end - s_.t + 1e-15);
    advance();
  }
}

template <int D>
Measurements Simulation<D>::measure() const {
  const ParticleSet<D>& f = s_.fluid;
  const ParticleSet<D>& w = s_.walls;
  Measurements m;
  const int up = D - 1;
  const double g = -s_.gravity[up];
  const double front_top = scene_.floor_z() + 0.1;
  double front = -std::numeric_limits<double>::infinity(), psum = 0, max_v2 = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double v2 = f.v[i].squaredNorm();
    m.kinetic += 0.5 * f.m[i] * v2;
    m.potential += f.m[i] * g * f.r[i][up];
    max_v2 = std::max(max_v2, v2);
    if (f.r[i][up] < front_top) front = std::max(front, f.r[i][0]);
    psum += f.p[i];
    m.max_density_deviation = std::max(m.max_density_deviation, std::abs(f.rho[i] / s_.rho0 - 1.0));
  }
  double wsum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) wsum += w.p[i];
  m.max_speed = std::sqrt(max_v2);
  m.front = f.size() ? front : std::numeric_limits<double>::quiet_NaN();
  m.mean_p_fluid = f.size() ? psum / static_cast<double>(f.size()) : 0.0;
  m.mean_p_all = (f.size() + w.size()) ? (psum + wsum) / static_cast<double>(f.size() + w.size()) : 0.0;
  return m;
}

template <int D>
double Simulation<D>::pressure_at(const Vec<D>& x) const {
  const ParticleSet<D>& f = s_.fluid;
  if (!s_.grid.inside(x)) return std::numeric_limits<double>::quiet_NaN();
  return std::visit(
      [&](const auto& k) {
        double num = 0, den = 0;
        for (const auto& rg : s_.grid.ranges(x, s_.fluid_cells))
          for (std::uint32_t j = rg.begin; j < rg.end; ++j) {
            const double r = (x - f.r[j]).norm();
            if (r >= k.support) continue;
            const double wv = k.w(r) * f.m[j] / f.rho[j];
            num += f.p[j] * wv;
            den += wv;
          }
        return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
      },
      model_.kernel);
}

template class Simulation<2>;
template class Simulation<3>;

// ---- a run with output --------------------------------------------------------------

namespace {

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
    else if (name == "kind" || name == "id") {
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

  std::filesystem::create_directories(dir / "frames");
  io::PvdIndex pvd(dir / "particles.pvd");
  std::ofstream series(dir / "series.csv");
  series << "# t: s; dt: s; energies: J (2D: per m of width); speeds: m/s; front: m; pressures: Pa\n"
            "t,dt,step,kinetic_energy,potential_energy,total_energy,max_speed,front,mean_pressure_fluid,"
            "mean_pressure_all,max_density_deviation,particles_out,dt_criterion\n";
  int frame_no = 0;
  double last_frame_t = -1;
  auto write_series = [&] {
    const Measurements m = sim.measure();
    series << fmt::format("{:.9g},{:.6g},{},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{},{}\n", s.t,
                          sim.last_dt(), s.step, m.kinetic, m.potential, m.kinetic + m.potential, m.max_speed, m.front,
                          m.mean_p_fluid, m.mean_p_all, m.max_density_deviation, s.lost.size(),
                          sim.last_dt_criterion());
  };
  auto write_frame = [&] {
    if (!scene.write_frames) return;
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
    if (const std::string rep = sim.model().filter->report(); !rep.empty()) summary.notes.push_back({"filter", rep});
    if (s.fluid.size()) {
      const double listed = static_cast<double>(s.fluid_fluid.index.size() + s.fluid_walls.index.size());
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
  double next_series = scene.series_interval, next_frame = scene.output_interval;
  auto last_progress = clock::now();
  const auto run_start = clock::now();
  try {
    while (s.t < scene.end_time - 1e-12 && (scene.max_steps == 0 || s.step < scene.max_steps)) {
      sim.advance();
      if (s.t >= next_series - 1e-12) {
        write_series();
        while (next_series <= s.t + 1e-12) next_series += scene.series_interval;
      }
      if (s.t >= next_frame - 1e-12) {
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
    write_series();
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
