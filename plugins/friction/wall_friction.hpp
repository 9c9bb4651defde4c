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
#include <type_traits>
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
  // Log law: the root of F(u) = u (ln(y u / nu) / kappa + B) - U by Newton's method from the
  // laminar value. F is increasing and convex there (y+ > 1), and F(laminar) < 0 (past y+_c
  // the log law lies below U/u* = y+): the first step lands above the root, the next ones
  // fall to it monotonically, quadratically (4 to 6 logarithms, against 12 to 15 for the
  // fixed-point map u <- U / (ln(y u / nu) / kappa + B), whose slope is only 0.1-0.2).
  double u = laminar;
  for (int it = 0; it < 50; ++it) {
    const double law = std::log(y * u / nu) / kappa + b;
    const double step = (u * law - U) / (law + 1.0 / kappa);
    u -= step;
    if (std::abs(step) <= 1e-12 * U) break;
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

// The drag of the wall elements idx[0, count) (State::wall_friction and its normals and
// levels) on a fluid particle at ra moving at va: its acceleration (m/s^2), the power per
// unit mass it takes from the particle's motion relative to the walls (W/kg, >= 0: the heat
// of `energy: thermal`, kHeat only) and how many elements act. An element adds
//   acc -= k_i W_ai rel_t,  power += k_i W_ai |rel_t|^2,  rel_t = ((v_a - v_wall,i) along the wall)
// where k_i > 0 (0: no element, or no fluid in front of it, and then no normal either),
// within the support, in front of its surface only. idx is padded to whole 8-lane vectors
// (core/neighbours/neighbour_list.hpp): branch-free, so it vectorises across the list as the
// pair loops do (core/physics/rhs.hpp); the kernel by value, as sample_list's below, and
// inlined (a call per particle costs a few percent of a 2D run: measured). The one formula
// of the drag: the friction's pass and the wall force's pairs (core/measure) use it.
template <int D>
struct WallDrag {
  Vec<D> acc = Vec<D>::Zero();
  double power = 0;
  std::uint32_t hits = 0;
};

template <int D, class K, bool kMoving, bool kHeat>
[[gnu::always_inline]] inline WallDrag<D> wall_drag(const K k, const State<D>& s, const Vec<D>& ra, const Vec<D>& va,
                                                    const std::uint32_t* idx, std::uint32_t count) {
  const double support2 = k.support2;
  const double *wr = flat_data<D>(s.walls.r), *wn = flat_data<D>(s.wall_friction_normal);
  const double *wk = s.wall_friction.data(), *wl = s.wall_friction_level.data();
  const double* wm[3] = {nullptr, nullptr, nullptr};  // the walls' own motion, per axis
  if constexpr (kMoving)
    for (int d = 0; d < D; ++d) wm[d] = s.walls.extra[s.wall_motion_field + static_cast<std::size_t>(d)].data();
  const double ra0 = ra[0], ra1 = D > 1 ? ra[1] : 0.0, ra2 = D > 2 ? ra[2] : 0.0;
  const double va0 = va[0], va1 = D > 1 ? va[1] : 0.0, va2 = D > 2 ? va[2] : 0.0;
  const std::uint32_t n_vec = (count + 7u) & ~7u;
  double acc0 = 0, acc1 = 0, acc2 = 0, heat = 0;
  std::uint32_t hits = 0;
#pragma omp simd simdlen(8) reduction(+ : acc0, acc1, acc2, heat, hits)
  for (std::uint32_t q = 0; q < n_vec; ++q) {
    const auto i = static_cast<std::int32_t>(idx[q]);
    const double d0 = ra0 - wr[D * i], n0 = wn[D * i];
    double d1 = 0, d2 = 0, n1 = 0, n2 = 0;
    if constexpr (D > 1) d1 = ra1 - wr[D * i + 1], n1 = wn[D * i + 1];
    if constexpr (D > 2) d2 = ra2 - wr[D * i + 2], n2 = wn[D * i + 2];
    const double r2 = d0 * d0 + d1 * d1 + d2 * d2;
    const double ki = wk[i];
    const bool in = (q < count) & (ki != 0.0) & (r2 < support2) & (n0 * ra0 + n1 * ra1 + n2 * ra2 > wl[i]);
    double rel0 = va0, rel1 = va1, rel2 = va2;
    if constexpr (kMoving) {
      rel0 -= wm[0][i];
      if constexpr (D > 1) rel1 -= wm[1][i];
      if constexpr (D > 2) rel2 -= wm[2][i];
    }
    const double rn = rel0 * n0 + rel1 * n1 + rel2 * n2;
    rel0 -= rn * n0, rel1 -= rn * n1, rel2 -= rn * n2;
    const double kw = ki * w_inside(k, std::sqrt(r2));
    // Selects, not products with a mask: an unset normal may hold anything.
    acc0 += in ? -kw * rel0 : 0.0;
    acc1 += in ? -kw * rel1 : 0.0;
    acc2 += in ? -kw * rel2 : 0.0;
    if constexpr (kHeat) heat += in ? kw * (rel0 * rel0 + rel1 * rel1 + rel2 * rel2) : 0.0;
    hits += in ? 1u : 0u;
  }
  WallDrag<D> out;
  out.acc[0] = acc0;
  if constexpr (D > 1) out.acc[1] = acc1;
  if constexpr (D > 2) out.acc[2] = acc2;
  out.power = heat;
  out.hits = hits;
  return out;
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
          using K = std::decay_t<decltype(k)>;
          coefficients(s, k);
          // Dispatched once per pass: the loop is specialised for moving walls and heat.
          const bool moving = s.has_wall_motion(), heat = s.thermal();
          if (moving && heat)
            drag<K, true, true>(s, k);
          else if (moving)
            drag<K, true, false>(s, k);
          else if (heat)
            drag<K, false, true>(s, k);
          else
            drag<K, false, false>(s, k);
        },
        kernel);
  }

 private:
  // An element's samples of the fluid in front of it: S = sum_b w_b, sum_b w_b y_b and
  // sum_b w_b v_b, w_b = V_b W_ib.
  struct Samples {
    double w = 0, y = 0;
    Vec<D> v = Vec<D>::Zero();
  };

  // The samples over a list of fluid indices idx[0, n), padded to whole 8-lane vectors
  // (core/neighbours/neighbour_list.hpp): branch-free, so the compiler vectorises it across
  // the list, as the pair loops (core/physics/rhs.hpp). d = r_b - r_i, y_b = d . n - depth.
  // The kernel by value: read through a reference, GCC 12 left this loop scalar (measured).
  template <class K>
  [[gnu::always_inline]] static Samples sample_list(const K k, const ParticleSet<D>& f, const std::uint32_t* idx,
                                                    std::uint32_t n, const Vec<D>& ri, const Vec<D>& normal,
                                                    double depth) {
    const double *fr = flat_data<D>(f.r), *fv = flat_data<D>(f.v), *fm = f.m.data(), *frho = f.rho.data();
    const double support2 = k.support2;
    const double ri0 = ri[0], ri1 = D > 1 ? ri[1] : 0.0, ri2 = D > 2 ? ri[2] : 0.0;
    const double n0 = normal[0], n1 = D > 1 ? normal[1] : 0.0, n2 = D > 2 ? normal[2] : 0.0;
    const std::uint32_t n_vec = (n + 7u) & ~7u;
    double sw = 0, sy = 0, sv0 = 0, sv1 = 0, sv2 = 0;
#pragma omp simd simdlen(8) reduction(+ : sw, sy, sv0, sv1, sv2)
    for (std::uint32_t q = 0; q < n_vec; ++q) {
      const auto j = static_cast<std::int32_t>(idx[q]);
      const double d0 = fr[D * j] - ri0;
      double d1 = 0, d2 = 0;
      if constexpr (D > 1) d1 = fr[D * j + 1] - ri1;
      if constexpr (D > 2) d2 = fr[D * j + 2] - ri2;
      const double r2 = d0 * d0 + d1 * d1 + d2 * d2;
      const double y = d0 * n0 + d1 * n1 + d2 * n2 - depth;
      const bool in = (q < n) & (r2 < support2) & (y > 0.0);
      const double wb = in ? fm[j] / frho[j] * w_inside(k, std::sqrt(r2)) : 0.0;
      sw += wb;
      sy += wb * y;
      sv0 += wb * fv[D * j];
      if constexpr (D > 1) sv1 += wb * fv[D * j + 1];
      if constexpr (D > 2) sv2 += wb * fv[D * j + 2];
    }
    Samples out{sw, sy, Vec<D>::Zero()};
    out.v[0] = sv0;
    if constexpr (D > 1) out.v[1] = sv1;
    if constexpr (D > 2) out.v[2] = sv2;
    return out;
  }

  // Pass 1: k_i of every inner-row wall particle (0 where no fluid is in front of it).
  template <class K>
  void coefficients(State<D>& s, const K& k_in) const {
    const K k = k_in;  // a local copy: read through a reference, GCC 12 does not vectorise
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
#pragma omp parallel
    {
      std::vector<std::uint32_t> scratch;  // a relative list as indices
#pragma omp for schedule(dynamic, 64)
      for (long i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        if (listed && s.wall_fluid.begin(ui) == s.wall_fluid.end(ui)) continue;
        const Vec<D> to_surface = s.wall_surface(ui);
        const double depth = to_surface.norm();
        if (!(depth > 0.0) || depth >= row_) continue;  // not an element of the surface
        const Vec<D> normal = to_surface / depth;
        const Vec<D> ri = w.r[ui], surface = ri + to_surface;
        Samples sm;
        if (listed) {
          const std::uint32_t count = s.wall_fluid.end(ui) - s.wall_fluid.begin(ui);
          sm = sample_list(k, f, padded_indices(s.wall_fluid, ui, scratch), count, ri, normal, depth);
        } else {  // the grid's candidates, padded with the first to whole 8-lane vectors
          scratch.clear();
          s.for_fluid_near(ri, [&](std::uint32_t b) { scratch.push_back(b); });
          const auto count = static_cast<std::uint32_t>(scratch.size());
          if (count == 0) continue;
          scratch.resize((count + 7u) & ~7u, scratch[0]);
          sm = sample_list(k, f, scratch.data(), count, ri, normal, depth);
        }
        if (!(sm.w > 0.0)) continue;
        Vec<D> rel = sm.v / sm.w;
        if (moving) rel -= s.wall_motion(ui);
        rel -= rel.dot(normal) * normal;
        const double U = rel.norm();
        const double u_star = friction_velocity(U, sm.y / sm.w, nu_, kappa_, b_, y_plus_c_);
        if (!(u_star > 0.0)) continue;
        s.wall_friction[ui] = area_ * u_star * u_star / (U * sm.w);
        s.wall_friction_normal[ui] = normal;
        s.wall_friction_level[ui] = normal.dot(surface);
      }
    }
    // A periodic image's element drags like its source, across the surface shifted with it.
    fill_wall_halo(s.wall_friction, s);
    fill_wall_halo(s.wall_friction_normal, s);
    const std::size_t owned = s.walls_owned();
    for (std::size_t c = 0; c < s.wall_halo.copies(); ++c)
      s.wall_friction_level[owned + c] =
          s.wall_friction_level[s.wall_halo.source[c]] + s.wall_friction_normal[owned + c].dot(s.wall_halo.shift[c]);
  }

  // Pass 2: each fluid particle's drag from the elements within its support (wall_drag,
  // over its padded wall list). kMoving: walls with a motion of their own; kHeat: `energy:
  // thermal` (the drag's power).
  template <class K, bool kMoving, bool kHeat>
  void drag(State<D>& s, const K& k_in) const {
    const K k = k_in;
    // Walls in the pair loops (dbc, mdbc) or repulsive walls: the other list holds none.
    const NeighbourList& list = s.fluid_walls.offset.empty() ? s.fluid_repulsive : s.fluid_walls;
    const auto n = static_cast<long>(s.fluid_owned());
    // With the thermal energy equation the work the drag takes from the fluid's motion
    // relative to the wall is its heat: de_a/dt += sum_i power_ai, so that kinetic plus
    // thermal energy keeps the balance the pair terms give it.
    double* dedt = kHeat ? s.fluid.extra[s.dedt_field].data() : nullptr;
    double max_acc2 = s.max_accel * s.max_accel;
#pragma omp parallel reduction(max : max_acc2)
    {
      std::vector<std::uint32_t> scratch;
#pragma omp for schedule(static)
      for (long a = 0; a < n; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        const std::uint32_t count = list.end(ua) - list.begin(ua);
        if (count == 0) continue;
        const WallDrag<D> dr = wall_drag<D, K, kMoving, kHeat>(k, s, s.fluid.r[ua], s.fluid.v[ua],
                                                               padded_indices(list, ua, scratch), count);
        if (dr.hits == 0) continue;
        s.fluid.dvdt[ua] += dr.acc;
        if constexpr (kHeat) dedt[ua] += dr.power;
        max_acc2 = std::max(max_acc2, s.fluid.dvdt[ua].squaredNorm());
      }
    }
    s.max_accel = std::sqrt(max_acc2);
  }

  double nu_, kappa_, b_, y_plus_c_, area_, row_;
};

}  // namespace sph
