#pragma once
// Wall friction (the wall_friction slot): the shear stress of a turbulent boundary layer on
// the walls, which a resolution of millimetres cannot resolve (the viscous sublayer of a
// dam-break front on a smooth floor is tens of micrometres thick), from a wall function,
// as finite-volume codes do (Launder & Spalding 1974):
//   U / u* = y+                    for y+ = y u* / nu below y+_c (the viscous sublayer),
//   U / u* = ln(y+) / kappa + B    above it (the smooth-wall log law),
// with U the fluid's speed along the wall relative to it at a distance y from the wall
// surface, kappa = 0.41 and B = 5.2 (smooth walls), and y+_c where the two laws meet
// (11.1). The wall's shear stress is tau = rho u*^2, against the fluid's motion along it.
//
// In SPH (this file): each wall particle i of the inner wall row (|s_i| below one row
// spacing, s_i the vector to the wall surface, State::wall_surface) stands for an element
// of the wall surface of area A_i = (volume of a wall particle's lattice cell) / (row
// spacing). Pass 1, over those wall particles, samples the fluid in front of the element
// (fluid b within the kernel support of r_i, at a distance y_b = (r_b - p_i) . n_i > 0 from
// the surface point p_i = r_i + s_i, n_i = s_i / |s_i|), by the kernel weights w_b = V_b W_ib:
//   S_i = sum_b w_b,  U_i = |(sum_b w_b v_b / S_i - v_wall)_t|,  y_i = sum_b w_b y_b / S_i,
// solves the wall function for u*_i, and keeps k_i = A_i u*_i^2 / (U_i S_i) (State::wall_friction).
// Pass 2, over the fluid, adds to each fluid particle a the drag of every such element i
// within its support, in front of it:
//   dv_a/dt -= k_i W_ai (v_a - v_wall)_t   (t: the part along the wall, normal to n_i).
// The element's force on the fluid, sum_a m_a k_i W_ai U_i over fluid moving with the
// sampled mean, is then rho A_i u*_i^2 = tau_i A_i: the wall function's stress, spread over
// the fluid the element sees with its kernel weights, whatever the gap between the fluid
// and the wall. The drag is along each particle's own relative velocity: it only ever
// removes kinetic energy, which with `energy: thermal` goes into the particles' internal
// energy. Both passes are gathers (the same bits on any thread count).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/physics/slots.hpp"

namespace sph {

// The friction velocity u* (m/s) of the wall function above for a speed U (m/s) at a distance
// y (m) from a smooth wall, kinematic viscosity nu (m^2/s). y_plus_c: where U/u* = y+ and
// the log law meet.
inline double friction_velocity(double U, double y, double nu, double kappa, double b, double y_plus_c) {
  if (!(U > 0.0) || !(y > 0.0)) return 0.0;
  const double laminar = std::sqrt(nu * U / y);  // U = u*^2 y / nu
  if (laminar * y / nu <= y_plus_c) return laminar;
  // Log law: u* = U / (ln(y u* / nu) / kappa + B) by fixed-point iteration from the laminar
  // value, which lies above the root (y+ > y+_c): the map is a contraction there (its slope
  // is 1 / (ln(y+) + kappa B) < 0.2) and decreasing, so the iterates close in from both sides.
  double u = laminar;
  for (int it = 0; it < 50; ++it) {
    const double next = U / (std::log(y * u / nu) / kappa + b);
    if (std::abs(next - u) <= 1e-12 * U) return next;
    u = next;
  }
  return u;
}

// y+ where y+ = ln(y+) / kappa + B (the laminar and log laws meet), by Newton from 11.
inline double wall_function_crossing(double kappa, double b) {
  double y = 11.0;
  for (int it = 0; it < 50; ++it) {
    const double g = y - std::log(y) / kappa - b, dg = 1.0 - 1.0 / (kappa * y);
    y -= g / dg;
  }
  return y;
}

// What wall element i (k_i = s.wall_friction[i] > 0) does to fluid particle a at distance
// r < support from it: the drag acceleration (m/s^2) and the power per unit mass it takes
// from a's motion relative to the wall (W/kg, >= 0: -acc . (v_a - v_wall,i) = k_i W |rel_t|^2,
// the heat of `energy: thermal`). Both zero behind the element's surface.
template <int D>
struct WallDrag {
  Vec<D> acc = Vec<D>::Zero();
  double power = 0;
};

template <int D, class K>
inline WallDrag<D> wall_drag(const State<D>& s, const K& k, std::size_t a, std::size_t i, double r) {
  const double ki = s.wall_friction[i];
  if (ki == 0.0) return {};  // no element, or no fluid in front of it: no normal either
  const Vec<D> n = s.wall_friction_normal[i];
  if (n.dot(s.fluid.r[a]) <= s.wall_friction_level[i]) return {};
  Vec<D> rel = s.fluid.v[a];
  if (s.has_wall_motion()) rel -= s.wall_motion(i);
  rel -= rel.dot(n) * n;
  const double kw = ki * k.w(r);
  return {-kw * rel, kw * rel.squaredNorm()};
}

template <int D>
class NoWallFriction final : public WallFriction<D> {
 public:
  bool active() const override { return false; }
  void add_forces(State<D>&, const Kernel<D>&) const override {}
};

template <int D>
class LogLawWallFriction final : public WallFriction<D> {
 public:
  // nu: the fluid's kinematic viscosity, m^2/s; kappa, b: the log law's constants;
  // cell_volume: a wall particle's lattice cell (m^D), row_spacing: between wall rows (m).
  LogLawWallFriction(double nu, double kappa, double b, double cell_volume, double row_spacing)
      : nu_(nu),
        kappa_(kappa),
        b_(b),
        y_plus_c_(wall_function_crossing(kappa, b)),
        area_(cell_volume / row_spacing),
        row_(row_spacing) {}
  bool active() const override { return true; }
  bool uses_wall_geometry() const override { return true; }
  void add_forces(State<D>& s, const Kernel<D>& kernel) const override {
    std::visit(
        [&](const auto& k) {
          coefficients(s, k);
          drag(s, k);
        },
        kernel);
  }

 private:
  // Pass 1: k_i of every inner-row wall particle (0 where no fluid is in front of it).
  template <class K>
  void coefficients(State<D>& s, const K& k) const {
    const ParticleSet<D>& f = s.fluid;
    const ParticleSet<D>& w = s.walls;
    s.wall_friction.assign(w.size(), 0.0);
    s.wall_friction_level.resize(w.size());
    s.wall_friction_normal.resize(w.size());
    // Dynamic boundary particles keep each binned wall's fluid within support + skin
    // (wall_fluid; walls past its queries lie outside the grid, with no fluid in reach);
    // other wall models search the grid.
    const bool listed = !s.wall_fluid.offset.empty();
    const auto n = static_cast<long>(listed ? s.wall_fluid.offset.size() - 1 : s.walls_owned());
    const bool moving = s.has_wall_motion();
#pragma omp parallel for schedule(dynamic, 64)
    for (long i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (listed && s.wall_fluid.begin(ui) == s.wall_fluid.end(ui)) continue;
      const Vec<D> to_surface = s.wall_surface(ui);
      const double depth = to_surface.norm();
      if (!(depth > 0.0) || depth >= row_) continue;  // not an element of the surface
      const Vec<D> normal = to_surface / depth;
      const Vec<D> ri = w.r[ui], surface = ri + to_surface;
      double sum_w = 0, sum_y = 0;
      Vec<D> sum_v = Vec<D>::Zero();
      auto sample = [&](std::uint32_t b) {
        const double r2 = (f.r[b] - ri).squaredNorm();
        const double y = (f.r[b] - surface).dot(normal);
        if (r2 >= k.support2 || y <= 0.0) return;
        const double wb = f.m[b] / f.rho[b] * k.w(std::sqrt(r2));
        sum_w += wb;
        sum_y += wb * y;
        sum_v += wb * f.v[b];
      };
      if (listed)
        for (std::uint32_t q = s.wall_fluid.begin(ui), e = s.wall_fluid.end(ui); q < e; ++q)
          sample(s.wall_fluid.at(ui, q));
      else
        s.for_fluid_near(ri, sample);
      if (!(sum_w > 0.0)) continue;
      Vec<D> rel = sum_v / sum_w;
      if (moving) rel -= s.wall_motion(ui);
      rel -= rel.dot(normal) * normal;
      const double U = rel.norm();
      const double u_star = friction_velocity(U, sum_y / sum_w, nu_, kappa_, b_, y_plus_c_);
      if (!(u_star > 0.0)) continue;
      s.wall_friction[ui] = area_ * u_star * u_star / (U * sum_w);
      s.wall_friction_normal[ui] = normal;
      s.wall_friction_level[ui] = normal.dot(surface);
    }
    // A periodic image's element drags like its source, across the surface shifted with it.
    fill_wall_halo(s.wall_friction, s);
    fill_wall_halo(s.wall_friction_normal, s);
    const std::size_t owned = s.walls_owned();
    for (std::size_t c = 0; c < s.wall_halo.copies(); ++c)
      s.wall_friction_level[owned + c] =
          s.wall_friction_level[s.wall_halo.source[c]] + s.wall_friction_normal[owned + c].dot(s.wall_halo.shift[c]);
  }

  // Pass 2: each fluid particle's drag from the elements within its support.
  template <class K>
  void drag(State<D>& s, const K& k) const {
    // Walls in the pair loops (dbc, mdbc) or repulsive walls: the other list holds none.
    const NeighbourList& list = s.fluid_walls.offset.empty() ? s.fluid_repulsive : s.fluid_walls;
    const auto n = static_cast<long>(s.fluid_owned());
    // With the thermal energy equation the work the drag takes from the fluid's motion
    // relative to the wall is its heat: de_a/dt += sum_i power_ai (wall_drag), so that
    // kinetic plus thermal energy keeps the balance the pair terms give it.
    double* dedt = s.thermal() ? s.fluid.extra[s.dedt_field].data() : nullptr;
    double max_acc2 = s.max_accel * s.max_accel;
#pragma omp parallel for schedule(static) reduction(max : max_acc2)
    for (long a = 0; a < n; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const Vec<D> ra = s.fluid.r[ua];
      Vec<D> acc = Vec<D>::Zero();
      double heat = 0;
      bool any = false;
      for (std::uint32_t q = list.begin(ua), e = list.end(ua); q < e; ++q) {
        const std::uint32_t i = list.at(ua, q);
        if (s.wall_friction[i] == 0.0) continue;
        const double r2 = (ra - s.walls.r[i]).squaredNorm();
        if (r2 >= k.support2) continue;
        const WallDrag<D> drag = wall_drag<D>(s, k, ua, i, std::sqrt(r2));
        acc += drag.acc;
        heat += drag.power;
        any = true;
      }
      if (!any) continue;
      s.fluid.dvdt[ua] += acc;
      if (dedt) dedt[ua] += heat;
      max_acc2 = std::max(max_acc2, s.fluid.dvdt[ua].squaredNorm());
    }
    s.max_accel = std::sqrt(max_acc2);
  }

  double nu_, kappa_, b_, y_plus_c_, area_, row_;
};

}  // namespace sph
