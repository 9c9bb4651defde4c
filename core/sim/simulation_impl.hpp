#pragma once
// Member definitions of Simulation<D>, instantiated once per dimension in
// simulation_2d.cpp and simulation_3d.cpp (two translation units, so the many
// specialised pair loops of each dimension compile in parallel).
#include "core/sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/io/checkpoint.hpp"
#include "core/io/vtk_writer.hpp"
#include "core/measure/free_surface.hpp"
#include "core/measure/front.hpp"
#include "core/measure/wall_force.hpp"
#include "core/measure/water_level.hpp"
#include "core/physics/energy_rate.hpp"
#include "core/physics/rhs.hpp"

namespace sph {

// ---- construction -------------------------------------------------------------------

template <int D>
Simulation<D>::Simulation(const Scene& scene) : scene_(scene) {
  const Registry& reg = scene.registry();
  const BuildContext ctx = scene.build_context();
  const YAML::Node& r = scene.resolved;
  const YAML::Node phys = r["physics"];
  model_.kernel = reg.build<Kernel<D>>("kernel", phys["kernel"], ctx);
  model_.eos = reg.build<std::shared_ptr<EquationOfState>>("eos", phys["eos"], ctx);
  model_.density = reg.build<std::shared_ptr<DensityModel<D>>>("density", phys["density"], ctx);
  model_.energy = reg.build<EnergySettings>("energy", phys["energy"], ctx);
  model_.viscosity = reg.build<Viscosity>("viscosity", phys["viscosity"], ctx);
  model_.diffusion = reg.build<DensityDiffusion>("density_diffusion", phys["density_diffusion"], ctx);
  model_.tensile = reg.build<TensileCorrection>("tensile_correction", phys["tensile_correction"], ctx);
  model_.correction = reg.build<KernelCorrection>("kernel_correction", phys["kernel_correction"], ctx);
  model_.filter = reg.build<std::shared_ptr<DensityFilter<D>>>("density_filter", phys["density_filter"], ctx);
  model_.shifting = reg.build<std::shared_ptr<ParticleShifting<D>>>("shifting", phys["shifting"], ctx);
  model_.boundary = reg.build<std::shared_ptr<BoundaryModel<D>>>("boundary", phys["boundary"], ctx);
  model_.friction = reg.build<std::shared_ptr<WallFriction<D>>>("wall_friction", phys["wall_friction"], ctx);
  model_.xsph = reg.build<XsphSettings>("xsph", phys["xsph"], ctx);
  model_.riemann = reg.build<RiemannSettings>("riemann_solver", phys["riemann_solver"], ctx);
  model_.integrator = reg.build<std::shared_ptr<Integrator<D>>>("integrator", r["integrator"], ctx);
  model_.time_step = reg.build<std::shared_ptr<TimeStepControl<D>>>("time_step", r["time_step"], ctx);
  support_ = kernel_support(model_.kernel);
  // dr/dt is an array of its own only with XSPH; walls never move by it.
  s_.fluid.use_transport_velocity(model_.xsph.eps != 0.0);
  s_.walls.use_transport_velocity(false);
  s_.lost.use_transport_velocity(false);
  if (!scene.measurements.forces.empty() &&
      (!model_.boundary->walls_in_pairs() || model_.riemann.scheme != RiemannSettings::Scheme::none))
    throw SceneError({SceneIssue{scene.file, 0, 0, "measurements.forces",
                                 "wall forces (measurements.forces, named solids) are summed from the fluid pass's "
                                 "pair terms: they need walls in the pair loops (boundary: dbc or mdbc) and no "
                                 "riemann_solver"}});

  s_.h = scene.h;
  s_.dx = scene.dx;
  s_.rho0 = scene.rho0;
  s_.c0 = scene.c0;
  for (int d = 0; d < D; ++d) s_.gravity[d] = scene.gravity[d];
  s_.periodic.axis = scene.periodic;
  for (int d = 0; d < D; ++d) {
    s_.periodic.lo[d] = scene.domain.min[d];
    s_.periodic.length[d] = scene.domain.max[d] - scene.domain.min[d];
  }
  // Along a periodic axis a lattice point on the upper face (or beyond the period) is
  // the image of one on the lower face: it is not placed.
  auto in_period = [&](const Vec<D>& x) {
    for (int d = 0; d < D; ++d)
      if (scene.periodic[static_cast<std::size_t>(d)] &&
          !(x[d] >= scene.domain.min[d] - 1e-9 * scene.dx && x[d] < scene.domain.max[d] - 1e-6 * scene.dx))
        return false;
    return true;
  };

  const int up = D - 1;
  const double g = std::abs(scene.gravity[up]);
  const double cell_volume = std::pow(scene.dx, D) / (scene.lattice == "bcc" ? 2.0 : 1.0);
  // Mass = density x lattice volume, with the hydrostatic density: the mass is then
  // consistent with the density, so a kernel sum (a Shepard or MLS filter) gives back
  // the hydrostatic density instead of rho0 (which would wipe out the initial pressure).

  // Fluid: each block on its lattice, hydrostatic density from the block's free surface.
  std::uint32_t next_id = 0;
  for (const auto& block : scene.fluid_blocks) {
    VecArray<D> pts = fluid_points<D>(block.shape, scene.dx, scene.lattice);
    if (block.carved > 0) {  // the scene check counted these and said so
      const std::vector<char> carved = carved_mask<D>(scene, pts);
      std::size_t k = 0;
      std::erase_if(pts, [&](const Vec<D>&) { return carved[k++] != 0; });
    }
    if (s_.periodic.any()) std::erase_if(pts, [&](const Vec<D>& x) { return !in_period(x); });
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
  // Walls: the tank's, then the solids'. Hydrostatic under a fluid block (within one
  // support horizontally), else rho0.
  const VecArray<D> tank_pts = scene.has_tank ? tank_wall_points<D>(scene.tank, scene.tank_layers, scene.dx,
                                                                    scene.lattice, scene.periodic, scene.domain)
                                              : VecArray<D>();
  const SolidParticles<D> solid = solid_particles<D>(scene);
  const std::size_t n_tank = tank_pts.size();
  s_.walls.resize(n_tank + solid.r.size());
  for (std::size_t i = 0; i < s_.walls.size(); ++i) {
    const Vec<D> x = i < n_tank ? tank_pts[i] : solid.r[i - n_tank];
    s_.walls.r[i] = x;
    s_.walls.id[i] = next_id++;
    double rho = scene.rho0;
    for (const auto& block : scene.fluid_blocks) {
      bool under = x[up] <= block.box.max[up];
      for (int d = 0; d < up; ++d)
        under = under && x[d] >= block.box.min[d] - support_ && x[d] <= block.box.max[d] + support_;
      if (under) rho = std::max(rho, model_.eos->density(scene.rho0 * g * (block.box.max[up] - x[up])));
    }
    s_.walls.rho[i] = rho;
    s_.walls.m[i] = rho * cell_volume;
  }
  const auto& fields = scene.output_fields;
  const bool reads_surface = model_.boundary->uses_wall_geometry() || model_.friction->uses_wall_geometry();
  const bool geometry = reads_surface || std::find(fields.begin(), fields.end(), "normal") != fields.end();
  if (geometry) {
    for (std::size_t k = 0; k < scene.solids.size(); ++k)
      if (!has_surface(scene.solids[k].shape) && reads_surface)
        throw SceneError(
            {SceneIssue{scene.file, 0, 0, fmt::format("geometry.solids[{}].shape", k),
                        "the wall model or wall friction reads the wall surface (normals, distances), which particles "
                        "from a file do not give: use a box, plane or cylinder, or boundary: dbc with "
                        "wall_friction: none"}});
    // The tank's wall surface lies half a row spacing inside its inner wall rows (rows are
    // dx apart on a cubic lattice, dx/2 on a bcc one): where the walls' own volume ends;
    // a solid's, half a row outside its particles.
    const VecArray<D> surface =
        tank_wall_surface<D>(tank_pts, scene.tank, 0.5 * row_spacing(scene.dx, scene.lattice), scene.periodic);
    for (int d = 0; d < D; ++d) {
      const std::size_t k = s_.walls.add_scalar("surface_" + std::to_string(d));
      if (d == 0) s_.wall_surface_field = k;
      for (std::size_t i = 0; i < s_.walls.size(); ++i)
        s_.walls.extra[k][i] = i < n_tank ? surface[i][d] : solid.surface[i - n_tank][d];
    }
  }
  const bool named =
      std::any_of(scene.solids.begin(), scene.solids.end(), [](const Solid& so) { return !so.name.empty(); });
  if (named || scene.has_moving_solids()) {
    s_.wall_solid_field = s_.walls.add_scalar("solid");
    for (std::size_t i = n_tank; i < s_.walls.size(); ++i)
      s_.walls.extra[s_.wall_solid_field][i] = static_cast<double>(solid.solid[i - n_tank] + 1);
  }
  if (scene.has_moving_solids()) {
    auto add_vector = [&](const char* name) {
      std::size_t first = 0;
      for (int d = 0; d < D; ++d) {
        const std::size_t k = s_.walls.add_scalar(name + std::to_string(d));
        if (d == 0) first = k;
      }
      return first;
    };
    s_.wall_origin_field = add_vector("origin_");
    s_.wall_motion_field = add_vector("motion_v_");
    if (geometry) s_.wall_surface0_field = add_vector("surface0_");
    for (std::size_t i = 0; i < s_.walls.size(); ++i)
      for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
        s_.walls.extra[s_.wall_origin_field + d][i] = s_.walls.r[i][static_cast<int>(d)];
        if (geometry) s_.walls.extra[s_.wall_surface0_field + d][i] = s_.walls.extra[s_.wall_surface_field + d][i];
      }
    for (const Solid& so : scene.solids) moving_.push_back(so.moves() ? 1 : 0);
    // Floating bodies: mass, centre and inertia from their particles, each standing for its
    // lattice cell at the body's density.
    for (std::size_t k = 0; k < scene.solids.size(); ++k) {
      const Solid& so = scene.solids[k];
      floating_of_solid_.push_back(so.floating.on ? static_cast<int>(s_.floating.size()) : -1);
      if (!so.floating.on) continue;
      typename State<D>::FloatingBody body;
      body.solid = k;
      const double m = so.floating.density * cell_volume;
      Vec<D> centre = Vec<D>::Zero();
      for (std::size_t i = 0; i < solid.r.size(); ++i)
        if (solid.solid[i] == k) {
          body.mass += m;
          centre += m * solid.r[i];
        }
      if (!(body.mass > 0))
        throw SceneError({SceneIssue{scene.file, 0, 0, fmt::format("geometry.solids[{}]", k),
                                     "the floating body has no particles (is it inside the tank's walls or an "
                                     "earlier solid?)"}});
      centre /= body.mass;
      for (std::size_t i = 0; i < solid.r.size(); ++i)
        if (solid.solid[i] == k) {
          const Vec<D> rc = solid.r[i] - centre;
          const Eigen::Vector3d r3 =
              D == 2 ? Eigen::Vector3d(rc[0], 0, rc[D - 1]) : Eigen::Vector3d(rc[0], rc[1], rc[D - 1]);
          body.inertia0 += m * (r3.squaredNorm() * Eigen::Matrix3d::Identity() - r3 * r3.transpose());
        }
      body.pose.origin = body.pose.at = centre;
      body.step_pose = body.pose;
      spdlog::info("floating body {} ({}): mass {:.6g} kg{}, centre ({}), inertia about y {:.6g} kg m^2{}", k,
                   so.name.empty() ? "unnamed" : so.name, body.mass, D == 2 ? " per m" : "",
                   fmt::join(centre.data(), centre.data() + D, ", "), body.inertia0(1, 1), D == 2 ? " per m" : "");
      s_.floating.push_back(body);
    }
    move_solids(0.0, false);
  }
  if (model_.energy.thermal) {  // the arrays exist only when the equation is on
    s_.e_field = s_.fluid.add_scalar("e");
    s_.dedt_field = s_.fluid.add_scalar("dedt");
    s_.wall_e_field = s_.walls.add_scalar("e");
    s_.evolved.push_back({s_.e_field, s_.dedt_field});
    const double e0 = model_.eos->initial_energy();
    std::fill(s_.fluid.extra[s_.e_field].begin(), s_.fluid.extra[s_.e_field].end(), e0);
    std::fill(s_.walls.extra[s_.wall_e_field].begin(), s_.walls.extra[s_.wall_e_field].end(), e0);
  }
  if (model_.riemann.scheme == RiemannSettings::Scheme::conservative) {  // masses evolve
    s_.mass_field = s_.fluid.add_scalar("mass");
    s_.dmdt_field = s_.fluid.add_scalar("dmdt");
    s_.evolved.push_back({s_.mass_field, s_.dmdt_field});
    s_.fluid.extra[s_.mass_field] = s_.fluid.m;
  }
  sort_neighbours();
  derive(s_);
  rhs(s_);  // forces at t = 0 for the first time step
  drop_halo();
  const TimeStepChoice first = model_.time_step->next(s_);
  dt_ = first_dt_ = first.dt;
  dt_criterion_ = first.criterion;
}

// Moving solids: every particle of a moving solid to its place at time t (a floating body:
// at its pose during the step being taken, or at the step's end), with the solid's velocity
// there (walls.v, and the wall-motion field a wall model keeps), its surface vector turned
// with it.
template <int D>
void Simulation<D>::move_solids(double t, bool in_step) {
  if (!s_.has_wall_motion()) return;
  std::vector<Pose<D>> poses;
  for (std::size_t k = 0; k < scene_.solids.size(); ++k) {
    const int body = floating_of_solid_[k];
    if (body < 0) {
      poses.push_back(pose_at<D>(scene_.solids[k].motion, t));
    } else {
      const auto& fb = s_.floating[static_cast<std::size_t>(body)];
      poses.push_back(in_step ? fb.step_pose : fb.pose);
    }
  }
  ParticleSet<D>& w = s_.walls;
  const auto n = static_cast<long>(s_.walls_owned());
  const std::size_t solid_f = s_.wall_solid_field, origin_f = s_.wall_origin_field, motion_f = s_.wall_motion_field;
  const std::size_t surf0_f = s_.wall_surface0_field, surf_f = s_.wall_surface_field;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto k = static_cast<long>(w.extra[solid_f][ui]) - 1;
    if (k < 0 || !moving_[static_cast<std::size_t>(k)]) continue;
    const Pose<D>& pose = poses[static_cast<std::size_t>(k)];
    Vec<D> x0, s0;
    for (int d = 0; d < D; ++d) {
      x0[d] = w.extra[origin_f + static_cast<std::size_t>(d)][ui];
      if (surf0_f != State<D>::kNoField) s0[d] = w.extra[surf0_f + static_cast<std::size_t>(d)][ui];
    }
    w.r[ui] = pose.place(x0);
    w.v[ui] = pose.speed_at(w.r[ui]);
    for (int d = 0; d < D; ++d) w.extra[motion_f + static_cast<std::size_t>(d)][ui] = w.v[ui][d];
    if (surf0_f != State<D>::kNoField) {
      const Vec<D> sv = pose.rotate(s0);
      for (int d = 0; d < D; ++d) w.extra[surf_f + static_cast<std::size_t>(d)][ui] = sv[d];
    }
  }
}

// Floating bodies over the coming step (symplectic Euler, the fluid's loads at the step's
// start): velocity and spin kicked by the fluid's force and torque and gravity, then the
// pose drifted by dt; during the step their particles stand at the pose of its midpoint.
template <int D>
void Simulation<D>::move_floating(double dt) {
  if (s_.floating.empty()) return;
  sort_neighbours();
  std::vector<int> body(s_.walls.size(), -1);
  const std::vector<double>& solid = s_.walls.extra[s_.wall_solid_field];
  for (std::size_t i = 0; i < body.size(); ++i) {
    const auto k = static_cast<long>(solid[i]) - 1;
    if (k >= 0) body[i] = floating_of_solid_[static_cast<std::size_t>(k)];
  }
  VecArray<D> centres;
  for (const auto& b : s_.floating) centres.push_back(b.pose.at);
  const auto loads = body_loads<D>(s_, model_.kernel, model_.viscosity, model_.tensile, body, centres);
  drop_halo();
  // The rotation by the angle vector w (rad): about y in 2D.
  auto turn = [](const Eigen::Vector3d& w) -> Mat<D> {
    if constexpr (D == 2) {
      return rotation_about_y<2>(w[1]);
    } else {
      const double a = w.norm();
      return a > 0 ? Mat<D>(Eigen::AngleAxisd(a, w / a).toRotationMatrix()) : Mat<D>::Identity();
    }
  };
  for (std::size_t k = 0; k < s_.floating.size(); ++k) {
    auto& b = s_.floating[k];
    b.loads = loads[k];
    Vec<D> force;
    for (int d = 0; d < D; ++d) force[d] = loads[k][static_cast<std::size_t>(d)];
    Pose<D>& p = b.pose;
    p.velocity += dt * (force / b.mass + s_.gravity);
    const Eigen::Vector3d torque(loads[k][3], loads[k][4], loads[k][5]);
    // A body with no extent about an axis (one particle, one row in 3D) does not turn.
    if constexpr (D == 2) {
      if (b.inertia0(1, 1) > 0) p.spin[1] += dt * torque[1] / b.inertia0(1, 1);
    } else {
      const Eigen::Matrix3d inertia = p.rotation * b.inertia0 * p.rotation.transpose();
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(inertia);
      if (lu.isInvertible()) p.spin += dt * lu.solve(torque - p.spin.cross(inertia * p.spin));
    }
    b.step_pose = p;
    b.step_pose.at = p.at + 0.5 * dt * p.velocity;
    b.step_pose.rotation = turn(0.5 * dt * p.spin) * p.rotation;
    p.at += dt * p.velocity;
    p.rotation = turn(dt * p.spin) * p.rotation;
  }
}

// ---- the stepper --------------------------------------------------------------------

template <int D>
void Simulation<D>::rhs(State<D>& s) {
  PhaseTimer timer(times_.rhs);
  compute_rhs<D>(s, model_.kernel, model_.viscosity, model_.diffusion, model_.tensile, model_.xsph,
                 model_.boundary->walls_evolve_density(s), model_.correction, model_.riemann);
  model_.boundary->add_wall_forces(s);
  if (s.thermal()) compute_energy_rate<D>(s, model_.kernel, model_.viscosity);
  model_.friction->add_forces(s, model_.kernel);  // after the energy rate: adds its heat to it
}

template <int D>
void Simulation<D>::derive(State<D>& s) {
  PhaseTimer timer(times_.derive);
  model_.boundary->after_update(s, model_.kernel);
  if (s.mass_field != State<D>::kNoField) s.fluid.m = s.fluid.extra[s.mass_field];
  model_.density->update(s, model_.kernel);
  if (s.fluid_halo.copies()) refresh_halo(s.fluid, s.fluid_halo);
  if (s.wall_halo.copies()) refresh_halo(s.walls, s.wall_halo);
  if (model_.eos->uses_energy()) {
    model_.eos->apply(s.fluid.rho, s.fluid.extra[s.e_field], s.fluid.p, s.fluid.c);
    model_.eos->apply(s.walls.rho, s.walls.extra[s.wall_e_field], s.walls.p, s.walls.c);
  } else {
    model_.eos->apply(s.fluid.rho, s.fluid.p, s.fluid.c);
    model_.eos->apply(s.walls.rho, s.walls.p, s.walls.c);
  }
  for (ParticleSet<D>* set : {&s.fluid, &s.walls}) {
    const auto n = static_cast<long>(set->size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) set->p_rho2[i] = set->p[i] / (set->rho[i] * set->rho[i]);
  }
}

// True if the lists built at fluid_r_built_ / wall_r_built_ still hold every pair that can
// come within the support during the coming step. A pair left out of the lists stood at
// least support + skin apart at the build and has closed in by |d_a - d_b| since, d the
// displacements; every such difference lies within the diameter of the set of all
// displacements (fluid and walls), which is at most the diagonal of their bounding box and
// at most twice the largest displacement. The lists hold while the smaller of those two
// bounds plus the step's own allowance stays below the skin. A flow that moves as a whole
// (the tongue of a dam break, the column falling behind it) closes no pair, but no particle
// may move more than a skin (grid queries, below): lists live up to twice as many steps as
// with twice the largest displacement. Exact (the displacements themselves, not a bound
// from the largest speed), so any motion counts: integrators, XSPH, a test's edits.
template <int D>
bool Simulation<D>::lists_still_hold(double step_skin) const {
  if (fluid_r_built_.size() != s_.fluid.size() || wall_r_built_.size() != s_.walls.size()) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo0 = kInf, lo1 = kInf, lo2 = kInf, hi0 = -kInf, hi1 = -kInf, hi2 = -kInf, m2 = 0;
  for (const auto* sets : {&s_.fluid.r, &s_.walls.r}) {
    const VecArray<D>& now = *sets;
    const VecArray<D>& then = sets == &s_.fluid.r ? fluid_r_built_ : wall_r_built_;
    const auto n = static_cast<long>(now.size());
#pragma omp parallel for schedule(static) reduction(min : lo0, lo1, lo2) reduction(max : hi0, hi1, hi2, m2)
    for (long i = 0; i < n; ++i) {
      const Vec<D> d = now[i] - then[i];
      lo0 = std::min(lo0, d[0]), hi0 = std::max(hi0, d[0]);
      if constexpr (D > 1) lo1 = std::min(lo1, d[1]), hi1 = std::max(hi1, d[1]);
      if constexpr (D > 2) lo2 = std::min(lo2, d[2]), hi2 = std::max(hi2, d[2]);
      m2 = std::max(m2, d.squaredNorm());
    }
  }
  if (!(hi0 >= lo0)) return step_skin < s_.skin;  // no particles
  // Queries of the grid's cells at a point (pressure probes, mDBC's ghost nodes) find a
  // particle within the support of the point from its cell at the build: no particle may
  // have moved a skin from it, during the coming step included.
  if (!(std::sqrt(m2) + 0.5 * step_skin < s_.skin)) return false;
  double box2 = (hi0 - lo0) * (hi0 - lo0);
  if constexpr (D > 1) box2 += (hi1 - lo1) * (hi1 - lo1);
  if constexpr (D > 2) box2 += (hi2 - lo2) * (hi2 - lo2);
  const double closing = std::min(std::sqrt(box2), 2.0 * std::sqrt(m2));
  if (closing + step_skin < s_.skin) return true;
  // Cell by cell (the build's grid, cells of side R = support + skin, which still index the
  // particles: they are not re-sorted between builds). A pair whose cells are three or more
  // apart along some axis stood at least 2R apart, and so may close in by up to
  // support + 2 skin; the grid reaches two cells past the fluid (sort_neighbours), so a wall
  // outside it stood at least 2R from every fluid particle too: the bound over all
  // particles must stay below that.
  const double radius = support_ + s_.skin;
  if (!(closing + step_skin < radius + s_.skin)) return false;
  // A pair whose cells are at most two apart along every axis stood at least R apart if it
  // is not listed: it closes in by at most what the bounding boxes of the displacements
  // around the two allow, which must stay below the skin. The boxes are kept per block of
  // 2 cells along each axis (a quarter of the cells in 2D, an eighth in 3D): two cells at
  // most two apart lie in blocks at most one apart.
  const CellGrid<D>& g = s_.grid;
  const std::size_t nc = g.cell_count();
  const auto& fs = s_.fluid_cells.start;
  const auto& ws = s_.wall_cells.start;
  if (fs.size() != nc + 1 || ws.size() != nc + 1) return false;
  const std::array<int, 3>& dims = g.dims();
  std::array<int, 3> bdims{1, 1, 1};
  for (int k = 0; k < D; ++k) bdims[k] = (dims[k] + 1) / 2;
  const long nb = static_cast<long>(bdims[0]) * bdims[1] * bdims[2];
  block_lo_.resize(static_cast<std::size_t>(nb) * D);
  block_hi_.resize(static_cast<std::size_t>(nb) * D);
  auto coords = [](long id, const std::array<int, 3>& n, int* c) {
    for (int k = 0; k < D; ++k) c[k] = static_cast<int>(id % n[k]), id /= n[k];
  };
#pragma omp parallel for schedule(static)
  for (long blk = 0; blk < nb; ++blk) {
    int cb[3] = {0, 0, 0};
    coords(blk, bdims, cb);
    Vec<D> lo = Vec<D>::Constant(kInf), hi = Vec<D>::Constant(-kInf);
    for (int z = 2 * cb[2]; z < std::min(2 * cb[2] + 2, dims[2]); ++z)
      for (int y = 2 * cb[1]; y < std::min(2 * cb[1] + 2, dims[1]); ++y)
        for (int x = 2 * cb[0]; x < std::min(2 * cb[0] + 2, dims[0]); ++x) {
          const long c = x + static_cast<long>(dims[0]) * (y + static_cast<long>(dims[1]) * z);
          for (std::uint32_t i = fs[c]; i < fs[c + 1]; ++i) {
            const Vec<D> d = s_.fluid.r[i] - fluid_r_built_[i];
            lo = lo.cwiseMin(d), hi = hi.cwiseMax(d);
          }
          for (std::uint32_t i = ws[c]; i < ws[c + 1]; ++i) {
            const Vec<D> d = s_.walls.r[i] - wall_r_built_[i];
            lo = lo.cwiseMin(d), hi = hi.cwiseMax(d);
          }
        }
    // Stored in single precision, rounded outwards (the box only grows): half the memory.
    for (int k = 0; k < D; ++k) {
      float l = static_cast<float>(lo[k]), u = static_cast<float>(hi[k]);
      if (static_cast<double>(l) > lo[k]) l = std::nextafter(l, -std::numeric_limits<float>::infinity());
      if (static_cast<double>(u) < hi[k]) u = std::nextafter(u, std::numeric_limits<float>::infinity());
      block_lo_[D * blk + k] = l, block_hi_[D * blk + k] = u;
    }
  }
  double worst2 = 0;
#pragma omp parallel for schedule(static) reduction(max : worst2)
  for (long a = 0; a < nb; ++a) {
    if (!(block_hi_[D * a] >= block_lo_[D * a])) continue;  // no particles
    int ca[3] = {0, 0, 0};
    coords(a, bdims, ca);
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int k = 0; k < D; ++k) lo[k] = std::max(ca[k] - 1, 0), hi[k] = std::min(ca[k] + 1, bdims[k] - 1);
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const long b = x + static_cast<long>(bdims[0]) * (y + static_cast<long>(bdims[1]) * z);
          if (!(block_hi_[D * b] >= block_lo_[D * b])) continue;
          double c2 = 0;
          for (int k = 0; k < D; ++k) {
            const double span =
                std::max(static_cast<double>(block_hi_[D * a + k]) - static_cast<double>(block_lo_[D * b + k]),
                         static_cast<double>(block_hi_[D * b + k]) - static_cast<double>(block_lo_[D * a + k]));
            c2 += span * span;
          }
          worst2 = std::max(worst2, c2);
        }
  }
  return std::sqrt(worst2) + step_skin < s_.skin;
}

template <int D>
void Simulation<D>::sort_neighbours() {
  // Timed here, whoever calls it (the step, or a series sample between steps that finds the
  // lists used up: that rebuild spares the next step's).
  PhaseTimer timer(times_.neighbours);
  ParticleSet<D>& f = s_.fluid;
  const auto n_fluid = static_cast<long>(f.size());
  double vmax2 = 0, amax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2)
  for (long i = 0; i < n_fluid; ++i) {
    vmax2 = std::max({vmax2, f.v[i].squaredNorm(), f.transport(static_cast<std::size_t>(i)).squaredNorm()});
    amax2 = std::max(amax2, f.dvdt[i].squaredNorm());
  }
  // Step skin: twice the largest displacement a particle can make in the coming step
  // (velocity plus what the acceleration adds), with a 50% margin; so a pair that
  // comes within the support during the step is in the list built now.
  const double dt = dt_ > 0 ? dt_ : 0.0;
  const double step_skin = std::max(0.01 * support_, 3.0 * dt * (std::sqrt(vmax2) + dt * std::sqrt(amax2)));
  const bool periodic = s_.periodic.any();
  // Lists kept over steps (Verlet lists): built with a skin of kReusedSkin x support, and
  // rebuilt (with the cell sort) once the particles have used it up, every 5-20 steps in a
  // dam break. Not with periodic halos (dropped and rebuilt every step) or shifting (whose
  // bound is a share of the step skin). kReusedSkin trades list length (x 1.21 entries in
  // 2D, 1.33 in 3D) against rebuilds: docs/performance.md.
  constexpr double kReusedSkin = 0.1;
  const bool reuse = !periodic && !model_.shifting->active();
  if (reuse && lists_still_hold(step_skin)) return;
  ++times_.list_builds;
  s_.skin = reuse ? std::max(step_skin, kReusedSkin * support_) : step_skin;
  const double radius = support_ + s_.skin;
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity());
  Vec<D> hi = -lo;
  for (const Vec<D>& x : f.r) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (f.size() == 0) lo = hi = Vec<D>::Zero();
  for (int d = 0; d < D && periodic; ++d) {
    if (!s_.periodic.axis[static_cast<std::size_t>(d)]) continue;
    if (!(2.0 * radius < s_.periodic.length[d]))
      throw RuntimeFailure(
          fmt::format("the period along axis {} ({} m) is shorter than twice the neighbour radius "
                      "(support {} m + skin {} m) at t = {:.6f} s: make the domain longer",
                      d, s_.periodic.length[d], support_, s_.skin, s_.t));
    lo[d] = s_.periodic.lo[d] - radius;  // room for the halo copies
    hi[d] = s_.periodic.lo[d] + s_.periodic.length[d] + radius;
  }
  // Kept lists: the grid reaches one cell further than the search needs, two past the
  // fluid, so that a wall left outside it stood at least 2R from every fluid particle
  // (lists_still_hold).
  if (reuse) lo.array() -= radius, hi.array() += radius;
  s_.grid.cover(lo, hi, radius);
  f.gather(s_.grid.sort(f.r, s_.fluid_cells));
  s_.walls.gather(s_.grid.sort(s_.walls.r, s_.wall_cells));
  const bool walls_evolve = model_.boundary->walls_may_evolve_density();
  // Walls in the pair loops, or (repulsive walls) in their own list and in no pair loop.
  const bool in_pairs = model_.boundary->walls_in_pairs();
  NeighbourList& to_walls = in_pairs ? s_.fluid_walls : s_.fluid_repulsive;
  NeighbourList& no_walls = in_pairs ? s_.fluid_repulsive : s_.fluid_walls;
  no_walls.clear();  // no list, no memory: every range empty
  fluid_r_built_.clear();
  wall_r_built_.clear();
  if (!periodic) {
    build_neighbour_list(s_.grid, f.r, f.size(), f.r, s_.fluid_cells, radius, s_.fluid_fluid);
    build_neighbour_list(s_.grid, f.r, f.size(), s_.walls.r, s_.wall_cells, radius, to_walls);
    if (walls_evolve)
      build_neighbour_list(s_.grid, s_.walls.r, s_.wall_cells.binned, f.r, s_.fluid_cells, radius, s_.wall_fluid);
    if (reuse) {
      fluid_r_built_ = f.r;
      wall_r_built_ = s_.walls.r;
    }
    return;
  }
  // Own particles stay in cell order (they were just gathered); the copies join the
  // tail, and the lists index the whole sets through the second sort's order.
  const std::size_t nf = f.size();
  build_halo(f, s_.periodic, radius, s_.fluid_halo);
  build_halo(s_.walls, s_.periodic, radius, s_.wall_halo);
  auto& fa = s_.fluid_all_cells;
  auto& wa = s_.wall_all_cells;
  fa.order = s_.grid.sort(f.r, fa);
  wa.order = s_.grid.sort(s_.walls.r, wa);
  build_neighbour_list(s_.grid, f.r, nf, f.r, fa, radius, s_.fluid_fluid, fa.order.data());
  build_neighbour_list(s_.grid, f.r, nf, s_.walls.r, wa, radius, to_walls, wa.order.data());
  if (walls_evolve)
    build_neighbour_list(s_.grid, s_.walls.r, s_.wall_cells.binned, f.r, fa, radius, s_.wall_fluid, fa.order.data());
}

template <int D>
void Simulation<D>::drop_halo() {
  if (!s_.periodic.any()) return;
  strip_halo(s_.fluid, s_.fluid_halo);
  strip_halo(s_.walls, s_.wall_halo);
  s_.periodic.wrap(s_.fluid.r, s_.fluid.size());
}

template <int D>
void Simulation<D>::remove_lost_particles() {
  ParticleSet<D>& f = s_.fluid;
  const Box& dom = scene_.domain;
  const bool walls = scene_.has_tank && scene_.health.max_through_walls >= 0;  // -1: no wall check
  const double row = row_spacing(scene_.dx, scene_.lattice);
  // 0: stays; 1: left the domain; 2: passed through a tank wall (past its inner row by
  // half a row: a wall model that holds the fluid off never lets one get there).
  // Solids (not file shapes, which have no inside): a particle a quarter row past their
  // outer particle rows, in the solid's own frame (x0 = origin + R^T (x - at)) for a
  // moving one, has passed through it.
  const bool check_solids = !scene_.solids.empty() && scene_.health.max_through_walls >= 0;
  std::vector<Pose<D>> poses;
  if (check_solids)
    for (std::size_t k = 0; k < scene_.solids.size(); ++k) {
      const int body = floating_of_solid_.empty() ? -1 : floating_of_solid_[k];
      poses.push_back(body >= 0 ? s_.floating[static_cast<std::size_t>(body)].pose
                                : pose_at<D>(scene_.solids[k].motion, s_.t));
    }
  auto where = [&](const Vec<D>& x) -> std::uint8_t {
    if (!contains<D>(dom, x)) return 1;  // NaN is outside
    if (walls && in_tank_solid<D>(scene_.tank, scene_.tank_layers, row, scene_.periodic, x, -0.5)) return 2;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Solid& so = scene_.solids[k];
      if (!has_surface(so.shape)) continue;
      const Vec<D> x0 = poses[k].origin + poses[k].rotation.transpose() * (x - poses[k].at);
      if (in_solid<D>(so.shape, row, x0, nullptr, -0.25)) return 2;
    }
    return 0;
  };
  long n_out = 0;
  const auto n = static_cast<long>(f.size());
#pragma omp parallel for schedule(static) reduction(+ : n_out)
  for (long i = 0; i < n; ++i) n_out += where(f.r[i]) ? 1 : 0;
  if (n_out == 0) return;
  std::vector<std::uint32_t> keep, lost;
  std::vector<std::uint8_t> cause;
  keep.reserve(f.size() - static_cast<std::size_t>(n_out));
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::uint8_t w = where(f.r[i]);
    (w ? lost : keep).push_back(static_cast<std::uint32_t>(i));
    if (w) cause.push_back(w);
  }
  const std::size_t first = s_.lost.size();
  s_.lost.resize(first + lost.size());
  long left = 0, through = 0;
  for (std::size_t k = 0; k < lost.size(); ++k) {
    const std::uint32_t i = lost[k];
    s_.lost.r[first + k] = f.r[i];
    s_.lost.v[first + k] = f.v[i];
    s_.lost.rho[first + k] = f.rho[i];
    s_.lost.p[first + k] = f.p[i];
    s_.lost.m[first + k] = f.m[i];
    s_.lost.id[first + k] = f.id[i];
    s_.lost_time.push_back(s_.t);
    s_.lost_cause.push_back(cause[k]);
    (cause[k] == 1 ? left : through) += 1;
    spdlog::warn("particle {} {} at t = {:.4f} s at ({}) and was removed", f.id[i],
                 cause[k] == 1 ? "left the domain" : "passed through a wall", s_.t,
                 fmt::join(f.r[i].data(), f.r[i].data() + D, ", "));
  }
  f.gather(keep);
  s_.through_walls += through;
  auto at = [&](std::size_t k) {
    return fmt::format("{}", fmt::join(s_.lost.r[k].data(), s_.lost.r[k].data() + D, ", "));
  };
  if ((walls || check_solids) && s_.through_walls > scene_.health.max_through_walls) {
    std::size_t k = s_.lost.size() - 1;
    while (s_.lost_cause[k] != 2) --k;  // this step removed one
    throw RuntimeFailure(
        "through_walls",
        fmt::format("{} fluid particles have passed through {} by t = {:.6f} s (step {}; "
                    "health.max_through_walls = {}), the last, particle {}, at ({}): the wall model does not hold "
                    "the fluid at this speed: more wall layers (geometry.tank.layers), a smaller time step "
                    "(time_step.cfl), a larger c0, or another boundary model",
                    s_.through_walls, scene_.solids.empty() ? "the tank's walls" : "the walls (the tank's or a solid)",
                    s_.t, s_.step, scene_.health.max_through_walls, s_.lost.id[k], at(k)));
  }
  if (left > scene_.max_lost_per_step) {
    std::size_t k = first;
    while (s_.lost_cause[k] != 1) ++k;
    throw RuntimeFailure(
        "out_of_domain",
        fmt::format("{} fluid particles left the domain in one step at t = {:.6f} s (step {}; max_lost_per_step = "
                    "{}), the first, particle {}, at ({}): the flow has blown up; a smaller time step "
                    "(time_step.cfl) or a larger c0 usually cures it",
                    left, s_.t, s_.step, scene_.max_lost_per_step, s_.lost.id[k], at(k)));
  }
  if (f.size() == 0) {
    const std::size_t k = s_.lost.size() - 1;
    throw RuntimeFailure(s_.lost_cause[k] == 1 ? "out_of_domain" : "through_walls",
                         fmt::format("no fluid particle is left at t = {:.6f} s (step {}): the last, particle {}, "
                                     "{} at ({})",
                                     s_.t, s_.step, s_.lost.id[k],
                                     s_.lost_cause[k] == 1 ? "left the domain" : "passed through a wall", at(k)));
  }
}

template <int D>
void Simulation<D>::check_health() const {
  const ParticleSet<D>& f = s_.fluid;
  // One parallel pass for the first broken particle of each kind (the lowest index: the
  // same on any thread count), then the message from outside the parallel region.
  const auto n = static_cast<long>(f.size());
  const double bound = scene_.health.max_density_deviation, inv_rho0 = 1.0 / s_.rho0;
  long first_nan = n, first_dense = n;
#pragma omp parallel for schedule(static) reduction(min : first_nan, first_dense)
  for (long i = 0; i < n; ++i) {
    if (!std::isfinite(f.rho[i]) || !f.v[i].allFinite() || !f.r[i].allFinite())
      first_nan = std::min(first_nan, i);
    else if (std::abs(f.rho[i] * inv_rho0 - 1.0) > bound)
      first_dense = std::min(first_dense, i);
  }
  auto where = [&](long i) {
    const auto k = static_cast<std::size_t>(i);
    return fmt::format("particle {} at ({}) at t = {:.6f} s (step {})", f.id[k],
                       fmt::join(f.r[k].data(), f.r[k].data() + D, ", "), s_.t, s_.step);
  };
  if (first_nan == n && first_dense == n) return;
  // The scene's diffusive terms, which Verlet's leapfrog step amplifies (its failure_hint).
  std::string diffusive;
  if (!std::holds_alternative<NoDiffusion>(model_.diffusion)) diffusive = "physics.density_diffusion";
  if (!std::holds_alternative<NoViscosity>(model_.viscosity))
    diffusive += (diffusive.empty() ? "" : ", ") + std::string("physics.viscosity");
  const std::string hint = model_.integrator->failure_hint(diffusive);
  if (first_nan < n)
    throw RuntimeFailure("nan", fmt::format("NaN or Inf in {}: the step before it blew up; a smaller time step "
                                            "(time_step.cfl) or more viscosity usually cures it{}",
                                            where(first_nan), hint));
  if (first_dense < n) {
    const double rho = f.rho[static_cast<std::size_t>(first_dense)];
    throw RuntimeFailure(
        "density_bound",
        fmt::format("density {:.6g} kg/m^3 (|rho/rho0 - 1| = {:.3g} > health.max_density_deviation = {}) in {}: "
                    "the fluid is far from incompressible; raise c0 (fluid.c0_coefficient), add a density "
                    "filter or diffusion, or lower time_step.cfl{}",
                    rho, std::abs(rho * inv_rho0 - 1.0), bound, where(first_dense), hint));
  }
}

template <int D>
void Simulation<D>::check_time_step() const {
  if (!(dt_ > 1e-12) || !(dt_ >= scene_.health.min_dt_fraction * first_dt_))
    throw RuntimeFailure("dt_collapse",
                         fmt::format("time step collapsed to {:.3g} s ({} criterion; the first was {:.3g} s, "
                                     "health.min_dt_fraction = {}) at t = {:.6f} s (step {}): forces or speeds "
                                     "have run away; look at the last frame for the particles that did it",
                                     dt_, dt_criterion_, first_dt_, scene_.health.min_dt_fraction, s_.t, s_.step));
}

// ---- checkpoints --------------------------------------------------------------------

namespace detail {

template <int D>
void put_vecs(io::ByteWriter& w, const VecArray<D>& a) {
  std::vector<double> flat(a.size() * D);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < D; ++d) flat[D * i + static_cast<std::size_t>(d)] = a[i][d];
  w.put_vector(flat);
}

template <int D>
VecArray<D> get_vecs(io::ByteReader& r) {
  const std::vector<double> flat = r.get_vector<double>();
  if (flat.size() % D) throw std::runtime_error("checkpoint: a vector array of the wrong length");
  VecArray<D> a(flat.size() / D);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < D; ++d) a[i][d] = flat[D * i + static_cast<std::size_t>(d)];
  return a;
}

template <int D>
void put_set(io::ByteWriter& w, const ParticleSet<D>& p) {
  put_vecs<D>(w, p.r);
  put_vecs<D>(w, p.v);
  w.put_vector(p.rho);
  w.put_vector(p.p);
  w.put_vector(p.c);
  w.put_vector(p.p_rho2);
  w.put_vector(p.m);
  w.put_vector(p.id);
  put_vecs<D>(w, p.dvdt);
  put_vecs<D>(w, p.drdt);  // empty without a transport velocity
  w.put_vector(p.drhodt);
  w.put<std::uint64_t>(p.extra.size());
  for (std::size_t k = 0; k < p.extra.size(); ++k) {
    w.put_string(p.extra_names[k]);
    w.put_vector(p.extra[k]);
  }
}

// Into `p`, whose extra fields (made by the constructor) must come first, in order.
template <int D>
void get_set(io::ByteReader& r, ParticleSet<D>& p, const char* what) {
  ParticleSet<D> q;
  q.transport_velocity = p.transport_velocity;
  q.r = get_vecs<D>(r);
  q.v = get_vecs<D>(r);
  q.rho = r.get_vector<double>();
  q.p = r.get_vector<double>();
  q.c = r.get_vector<double>();
  q.p_rho2 = r.get_vector<double>();
  q.m = r.get_vector<double>();
  q.id = r.get_vector<std::uint32_t>();
  q.dvdt = get_vecs<D>(r);
  q.drdt = get_vecs<D>(r);
  q.drhodt = r.get_vector<double>();
  const auto n_extra = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n_extra; ++k) {
    q.extra_names.push_back(r.get_string());
    q.extra.push_back(r.get_vector<double>());
  }
  const std::size_t n = q.r.size();
  if (!q.transport_velocity) VecArray<D>().swap(q.drdt);  // an older checkpoint's copy of v
  if (q.drdt.size() != (q.transport_velocity ? n : 0))
    throw std::runtime_error(fmt::format("checkpoint: the {} have {} transport velocity (another physics?)", what,
                                         q.transport_velocity ? "no" : "a"));
  bool sizes = q.v.size() == n && q.rho.size() == n && q.p.size() == n && q.c.size() == n && q.p_rho2.size() == n &&
               q.m.size() == n && q.id.size() == n && q.dvdt.size() == n && q.drhodt.size() == n;
  for (const auto& e : q.extra) sizes = sizes && e.size() == n;
  if (!sizes) throw std::runtime_error(fmt::format("checkpoint: the {} arrays differ in length", what));
  for (std::size_t k = 0; k < p.extra_names.size(); ++k)
    if (k >= q.extra_names.size() || q.extra_names[k] != p.extra_names[k])
      throw std::runtime_error(
          fmt::format("checkpoint: the {} have no field '{}' (another physics?)", what, p.extra_names[k]));
  p = std::move(q);
}

}  // namespace detail

template <int D>
bool Simulation<D>::at_list_rebuild(bool force) {
  const long before = times_.list_builds;
  if (force) {
    fluid_r_built_.clear();
    wall_r_built_.clear();
  }
  sort_neighbours();
  drop_halo();
  return times_.list_builds != before;
}

template <int D>
void Simulation<D>::save_state(io::ByteWriter& w) const {
  w.put(s_.t);
  w.put(s_.step);
  w.put(dt_);
  w.put(first_dt_);
  w.put_string(dt_criterion_);
  w.put(s_.max_accel);
  w.put(s_.max_mu);
  w.put(s_.max_nu);
  w.put(s_.correction_fallbacks);
  w.put(s_.through_walls);
  detail::put_set<D>(w, s_.fluid);
  detail::put_set<D>(w, s_.walls);
  detail::put_set<D>(w, s_.lost);
  w.put_vector(s_.lost_time);
  w.put_vector(s_.lost_cause);
  for (const auto& b : s_.floating) {  // the bodies' poses (their mass and inertia come from the scene)
    std::vector<double> pose;
    for (int d = 0; d < D; ++d) pose.insert(pose.end(), {b.pose.at[d], b.pose.velocity[d]});
    for (int i = 0; i < D * D; ++i) pose.push_back(b.pose.rotation.data()[i]);
    for (int i = 0; i < 3; ++i) pose.push_back(b.pose.spin[i]);
    w.put_vector(pose);
  }
}

template <int D>
void Simulation<D>::restore_state(io::ByteReader& r) {
  s_.t = r.get<double>();
  s_.step = r.get<long>();
  dt_ = r.get<double>();
  first_dt_ = r.get<double>();
  dt_criterion_ = r.get_string();
  s_.max_accel = r.get<double>();
  s_.max_mu = r.get<double>();
  s_.max_nu = r.get<double>();
  s_.correction_fallbacks = r.get<long>();
  s_.through_walls = r.get<long>();
  const std::size_t walls = s_.walls.size();
  detail::get_set<D>(r, s_.fluid, "fluid particles");
  detail::get_set<D>(r, s_.walls, "wall particles");
  if (s_.walls.size() != walls)
    throw std::runtime_error(fmt::format("checkpoint: {} wall particles, the scene makes {}", s_.walls.size(), walls));
  detail::get_set<D>(r, s_.lost, "removed particles");
  s_.lost_time = r.get_vector<double>();
  s_.lost_cause = r.get_vector<std::uint8_t>();
  if (s_.lost_time.size() != s_.lost.size() || s_.lost_cause.size() != s_.lost.size())
    throw std::runtime_error("checkpoint: the removed particles' times or causes are missing");
  for (auto& b : s_.floating) {
    const std::vector<double> pose = r.get_vector<double>();
    if (pose.size() != static_cast<std::size_t>(2 * D + D * D + 3))
      throw std::runtime_error("checkpoint: a floating body's pose is missing");
    for (int d = 0; d < D; ++d) {
      b.pose.at[d] = pose[static_cast<std::size_t>(2 * d)];
      b.pose.velocity[d] = pose[static_cast<std::size_t>(2 * d + 1)];
    }
    for (int i = 0; i < D * D; ++i) b.pose.rotation.data()[i] = pose[static_cast<std::size_t>(2 * D + i)];
    for (int i = 0; i < 3; ++i) b.pose.spin[i] = pose[static_cast<std::size_t>(2 * D + D * D + i)];
    b.step_pose = b.pose;
  }
  fluid_r_built_.clear();  // the next step rebuilds the lists, as at_list_rebuild did
  wall_r_built_.clear();
}

// ---- the time loop ------------------------------------------------------------------

template <int D>
void Simulation<D>::advance() {
  // Moving solids at the step's midpoint: the walls the step's forces see.
  move_floating(dt_);
  move_solids(s_.t + 0.5 * dt_, true);
  sort_neighbours();
  {
    // The integrator's own share: its step less the right-hand sides, derive() and any
    // neighbour search within it.
    const double inner = times_.rhs + times_.derive + times_.neighbours, start = omp_get_wtime();
    model_.integrator->step(s_, dt_, *this);
    times_.integration += (omp_get_wtime() - start) - (times_.rhs + times_.derive + times_.neighbours - inner);
  }
  s_.t += dt_;
  ++s_.step;
  move_solids(s_.t, false);  // the state at the step's end: its walls there too (frames, measurements)
  // Shifting moves particles within the step's lists (its bound keeps them valid), before
  // the filter; derive() then refreshes the halo and a summation density.
  if (model_.shifting->active()) {
    {
      PhaseTimer timer(times_.shifting);
      model_.shifting->apply(s_, model_.kernel, dt_);
    }
    derive(s_);
  }
  const long every = model_.filter->every();
  if (every > 0 && s_.step % every == 0) {
    {
      PhaseTimer timer(times_.filter);
      model_.filter->apply(s_, model_.kernel);
    }
    derive(s_);
  }
  PhaseTimer timer(times_.step_control);
  drop_halo();
  check_health();
  remove_lost_particles();
  const TimeStepChoice next = model_.time_step->next(s_);
  dt_ = next.dt;
  dt_criterion_ = next.criterion;
  check_time_step();
}

template <int D>
void Simulation<D>::evaluate_derivatives() {
  sort_neighbours();
  derive(s_);
  rhs(s_);
  drop_halo();
}

template <int D>
void Simulation<D>::apply_density_filter() {
  sort_neighbours();
  derive(s_);
  model_.filter->apply(s_, model_.kernel);
  derive(s_);
  drop_halo();
}

template <int D>
void Simulation<D>::apply_shifting() {
  sort_neighbours();
  derive(s_);
  model_.shifting->apply(s_, model_.kernel, dt_);
  derive(s_);
  drop_halo();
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
  const MeasurementSpec& spec = scene_.measurements;
  const double front_top = scene_.floor_z() + spec.front_band;
  const double back = scene_.has_tank ? scene_.tank.min[0] : -std::numeric_limits<double>::infinity();
  const double column_x = back + spec.column_band.value_or(support_);
  double psum = 0, max_v2 = 0;
  double column = -std::numeric_limits<double>::infinity();
  std::vector<double> near_floor;  // x of the fluid within front_band of the floor
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double v2 = f.v[i].squaredNorm();
    m.kinetic += 0.5 * f.m[i] * v2;
    m.potential += f.m[i] * g * f.r[i][up];
    if (s_.thermal()) m.thermal += f.m[i] * f.extra[s_.e_field][i];
    max_v2 = std::max(max_v2, v2);
    if (f.r[i][up] < front_top) near_floor.push_back(f.r[i][0]);
    if (f.r[i][0] < column_x) column = std::max(column, f.r[i][up]);
    psum += f.p[i];
    m.max_density_deviation = std::max(m.max_density_deviation, std::abs(f.rho[i] / s_.rho0 - 1.0));
  }
  double wsum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) wsum += w.p[i];
  m.max_speed = std::sqrt(max_v2);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  m.front = near_floor.empty() ? nan : *std::max_element(near_floor.begin(), near_floor.end());
  m.front_joined = joined_front(std::move(near_floor), spec.front_gap.value_or(support_));
  m.column_height = std::isfinite(column) ? column - scene_.floor_z() : nan;
  m.mean_p_fluid = f.size() ? psum / static_cast<double>(f.size()) : 0.0;
  m.mean_p_all = (f.size() + w.size()) ? (psum + wsum) / static_cast<double>(f.size() + w.size()) : 0.0;
  return m;
}

template <int D>
double Simulation<D>::min_spacing() const {
  const auto n = static_cast<long>(s_.fluid_owned());
  double min2 = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : min2)
  for (long i = 0; i < n; ++i) {
    for (std::uint32_t q = s_.fluid_fluid.begin(i), e = s_.fluid_fluid.end(i); q < e; ++q)  // i not among them
      min2 = std::min(min2, (s_.fluid.r[i] - s_.fluid.r[s_.fluid_fluid.at(i, q)]).squaredNorm());
    for (const NeighbourList* l : {&s_.fluid_walls, &s_.fluid_repulsive})
      for (std::uint32_t q = l->begin(i), e = l->end(i); q < e; ++q)
        min2 = std::min(min2, (s_.fluid.r[i] - s_.walls.r[l->at(i, q)]).squaredNorm());
  }
  return std::sqrt(min2);
}

template <int D>
typename Simulation<D>::Samples Simulation<D>::sample() {
  const MeasurementSpec& spec = scene_.measurements;
  Samples out;
  // Gauges read positions only; probes and forces need the neighbour lists.
  for (const Gauge& g : spec.gauges)
    out.gauge_h.push_back(std::visit(
        [&](const auto& k) { return water_level<D>(s_.fluid, s_.fluid_owned(), k, point_of<D>(g.position)); },
        model_.kernel));
  if (spec.probes.empty() && spec.forces.empty()) return out;
  sort_neighbours();
  for (const Probe& p : spec.probes) out.probe_p.push_back(pressure_at(point_of<D>(p.position)));
  const ParticleSet<D>& w = s_.walls;
  std::vector<char> in_box(w.size());
  for (const ForceRegion& region : spec.forces) {
    if (region.solid >= 0) {
      const std::vector<double>& solid = w.extra[s_.wall_solid_field];
      for (std::size_t i = 0; i < w.size(); ++i) in_box[i] = solid[i] == region.solid + 1;
    } else {
      for (std::size_t i = 0; i < w.size(); ++i) in_box[i] = contains<D>(region.box, w.r[i]);
    }
    out.force.push_back(wall_force<D>(s_, model_.kernel, model_.viscosity, model_.tensile, in_box));
  }
  drop_halo();
  return out;
}

template <int D>
VecArray<D> Simulation<D>::free_surface() {
  sort_neighbours();
  VecArray<D> out;
  for (std::uint32_t i : free_surface_particles<D>(s_, model_.kernel)) out.push_back(s_.fluid.r[i]);
  drop_halo();
  return out;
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

}  // namespace sph
