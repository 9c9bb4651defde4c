#pragma once
// Everything a run evolves, in flat arrays: the fluid and wall particle sets, their
// place in the cell grid, the clock, and the scene constants the right-hand side reads.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/neighbours/cell_grid.hpp"
#include "core/neighbours/neighbour_list.hpp"
#include "core/neighbours/periodic_halo.hpp"
#include "core/particles/particle_set.hpp"
#include "core/particles/sym_tensor.hpp"
#include "core/scene/shapes.hpp"

namespace sph {

template <int D>
struct State {
  ParticleSet<D> fluid;
  ParticleSet<D> walls;

  CellGrid<D> grid;
  typename CellGrid<D>::Index fluid_cells, wall_cells;
  // Within support + skin, kept over steps (core/neighbours/neighbour_list.hpp):
  NeighbourList fluid_fluid;  // fluid a -> fluid b
  NeighbourList fluid_walls;  // fluid a -> wall b
  NeighbourList wall_fluid;   // binned wall a -> fluid b (walls that evolve density)
  // Repulsive walls (BoundaryModel::walls_in_pairs() false): fluid a -> wall b, and then
  // fluid_walls is empty; with walls in the pair loops this one is empty.
  NeighbourList fluid_repulsive;
  double skin = 0;  // m

  // Periodic axes (core/neighbours/periodic_halo.hpp). During a step each set carries
  // its halo copies at its tail: loops that compute a particle's own terms run over
  // [0, owned) (the neighbour lists' query count), neighbour indices over the whole set.
  PeriodicBox<D> periodic;
  Halo<D> fluid_halo, wall_halo;
  // With a halo the sets are sorted by cell without their copies; these index the whole
  // set (own particles and copies) and map a sorted position to a particle (order).
  typename CellGrid<D>::Index fluid_all_cells, wall_all_cells;
  std::size_t fluid_owned() const { return fluid.size() - fluid_halo.copies(); }
  std::size_t walls_owned() const { return walls.size() - wall_halo.copies(); }
  // Calls visit(b) for every fluid particle b (own or halo copy) binned in the grid's cells
  // around x (the grid's point query: within support + skin), for the point queries of a
  // step (mDBC's ghost nodes, the wall friction's samples without wall lists).
  template <class Visit>
  void for_fluid_near(const Vec<D>& x, Visit&& visit) const {
    if (fluid_halo.copies() > 0) {
      const std::uint32_t* order = fluid_all_cells.order.data();
      for (const auto& range : grid.ranges(x, fluid_all_cells))
        for (std::uint32_t q = range.begin; q < range.end; ++q) visit(order[q]);
    } else {
      for (const auto& range : grid.ranges(x, fluid_cells))
        for (std::uint32_t q = range.begin; q < range.end; ++q) visit(q);
    }
  }

  // Thermal energy (4.7), only with `energy: thermal`: indices into fluid.extra of the
  // specific internal energy e (J/kg) and its rate (W/kg), and into walls.extra of the
  // walls' e (constant). The integrator evolves every (value, rate) pair in `evolved`.
  static constexpr std::size_t kNoField = static_cast<std::size_t>(-1);
  std::size_t e_field = kNoField, dedt_field = kNoField, wall_e_field = kNoField;
  bool thermal() const { return e_field != kNoField; }
  std::vector<std::array<std::size_t, 2>> evolved;  // fluid.extra (value, rate) pairs

  // Per-fluid-particle matrices and vectors of the corrections that need them, sized only
  // when a scene uses them (core/physics/kernel_correction.hpp): the kernel (gradient)
  // correction A_a, and delta-SPH's L_a (fluid only) and renormalised density gradient.
  std::vector<Mat<D>> gradient_correction, delta_l;
  VecArray<D> density_gradient;
  long correction_fallbacks = 0;  // L_a = I where the matrix was singular, summed over evaluations
  // Riemann solvers (core/physics/riemann_pass.hpp), sized only with the limiter on: the
  // fluid's density and velocity gradients (grad_v(i, j) = dv_i/dx_j), halo copies included.
  VecArray<D> riemann_grad_rho;
  std::vector<Mat<D>> riemann_grad_v;
  // The conservative Riemann scheme evolves the fluid masses: fluid.extra indices of m (kg)
  // and dm/dt (kg/s), in `evolved`; Stepper::derive copies m into fluid.m after each update.
  std::size_t mass_field = kNoField, dmdt_field = kNoField;

  // Wall geometry, only for the boundary models that read it or the `normal` output:
  // index into walls.extra of the first of D scalars holding, for each wall particle, the
  // vector to the nearest point of the wall surface (half a row spacing inside the
  // inner wall rows: dx/2 on a cubic lattice, dx/4 on a bcc one). Its direction is the wall normal into the fluid.
  std::size_t wall_surface_field = kNoField;
  // Wall friction (plugins/friction), only with one on: per wall particle, the drag
  // coefficient k_i of its surface element (m^(D+1)/s; 0: none), the unit normal n_i into
  // the fluid and n_i . (surface point), m, from the last evaluation.
  std::vector<double> wall_friction, wall_friction_level;
  VecArray<D> wall_friction_normal;
  bool has_wall_geometry() const { return wall_surface_field != kNoField; }
  Vec<D> wall_surface(std::size_t i) const {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = walls.extra[wall_surface_field + static_cast<std::size_t>(d)][i];
    return v;
  }

  // Solids (geometry.solids), only in scenes that name or move one: indices into
  // walls.extra of the solid a wall particle belongs to (0: the tank, k + 1: solids[k]),
  // and for moving solids of D scalars each: the particle's place at t = 0 (m), its surface
  // vector at t = 0 (with wall geometry) and the solid's own velocity there (m/s), which a
  // wall model that rewrites walls.v (mDBC's no-slip) keeps as the wall's motion.
  std::size_t wall_solid_field = kNoField, wall_origin_field = kNoField, wall_surface0_field = kNoField,
              wall_motion_field = kNoField;
  bool has_wall_motion() const { return wall_motion_field != kNoField; }
  Vec<D> wall_motion(std::size_t i) const {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = walls.extra[wall_motion_field + static_cast<std::size_t>(d)][i];
    return v;
  }

  // Floating bodies (geometry.solids[].floating), in the order of the solids: each a rigid
  // body whose pose (centre of mass now, its velocity, rotation and spin since t = 0)
  // the time loop advances from the fluid's loads and gravity (Simulation::move_floating).
  struct FloatingBody {
    std::size_t solid = 0;                               // index into the scene's solids
    double mass = 0;                                     // kg (2D: kg per m of width)
    Eigen::Matrix3d inertia0 = Eigen::Matrix3d::Zero();  // about the centre, at t = 0, kg m^2 (2D: per m)
    Pose<D> pose;                                        // origin: the centre at t = 0; at: the centre now, m
    Pose<D> step_pose;                                   // where its particles stand during the step being taken
    std::array<double, 6> loads{0, 0, 0, 0, 0, 0};       // the fluid's force (N) and torque (N m) last step
  };
  std::vector<FloatingBody> floating;

  double t = 0;   // simulated time, s
  long step = 0;  // completed steps

  // Scene constants (SI).
  double h = 0, dx = 0, rho0 = 0, c0 = 0;
  Vec<D> gravity = Vec<D>::Zero();

  // Written by each right-hand-side evaluation, read by the time-step control:
  double max_accel = 0;  // max_a |dv_a/dt|, m/s^2
  double max_mu = 0;     // max_a max_b |h v_ab . r_ab / (r_ab^2 + eta^2)|, m/s
  double max_nu = 0;     // largest kinematic viscosity (laminar nu + max_a nu_t), m^2/s; 0 without one

  // Laminar + SPS viscosity only (empty otherwise): tau_a / rho_a^2 of every fluid
  // particle, indexed like `fluid`, m^5/(kg s^2). Rewritten by every right-hand side.
  std::vector<SymTensor<D>> sps_tau;

  // Fluid particles that left the domain: removed from the computation, kept here
  // with the time they left, and reported.
  ParticleSet<D> lost;
  std::vector<double> lost_time;
  std::vector<std::uint8_t> lost_cause;  // 1: left the domain, 2: passed through a tank wall
  long through_walls = 0;                // fluid particles removed for passing through a wall
};

// Copies a per-fluid-particle quantity (a scratch array indexed like s.fluid) of the own
// particles onto their halo copies, for the passes that read it of neighbours.
// fill_wall_halo: the same for a per-wall-particle quantity (indexed like s.walls).
template <class T, int D>
void fill_halo(std::vector<T>& field, const Halo<D>& halo, std::size_t owned) {
  for (std::size_t k = 0; k < halo.copies(); ++k) field[owned + k] = field[halo.source[k]];
}
template <class T, int D>
void fill_fluid_halo(std::vector<T>& field, const State<D>& s) {
  fill_halo(field, s.fluid_halo, s.fluid_owned());
}
template <class T, int D>
void fill_wall_halo(std::vector<T>& field, const State<D>& s) {
  fill_halo(field, s.wall_halo, s.walls_owned());
}

// sum_b weight(b) W_ab over the neighbours b (in `set`) that `list` holds for particle i
// at ri, within the kernel's support: the kernel sums of summation density and of the
// kernel correction.
template <int D, class K, class Weight>
double kernel_sum(const K& k, const Vec<D>& ri, std::size_t i, const ParticleSet<D>& set, const NeighbourList& list,
                  Weight weight) {
  double sum = 0;
  for (std::uint32_t q = list.begin(i), q_end = list.end(i); q < q_end; ++q) {
    const std::uint32_t j = list.at(i, q);
    const double r2 = (ri - set.r[j]).squaredNorm();
    if (r2 < k.support2) sum += weight(j) * k.w(std::sqrt(r2));
  }
  return sum;
}

// kernel_sum over fluid particle i's fluid neighbours with its own term added: the lists
// leave a particle out of its own, and a sum that stands for a density needs W(0).
template <int D, class K, class Weight>
double fluid_kernel_sum_with_self(const K& k, const State<D>& s, std::size_t i, Weight weight) {
  return weight(static_cast<std::uint32_t>(i)) * k.w(0.0) +
         kernel_sum(k, s.fluid.r[i], i, s.fluid, s.fluid_fluid, weight);
}

}  // namespace sph
