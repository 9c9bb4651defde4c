#pragma once
// Riemann-solver SPH (slot `riemann_solver`, docs/physics.md "Riemann solvers"): the pressure
// and the density rate of a pair come from a one-dimensional Riemann problem along the pair
// line, between the states of a (left) and b (right) reconstructed at the pair's midpoint.
// It replaces the pressure, continuity and viscous terms of the fluid pass (rhs.hpp), which
// then does not run; the wall pass is unchanged.
//
//   e = (r_b - r_a) / |r_b - r_a|, left/right velocities along e: u_L, u_R, impedances Z = rho c.
//   Linearised (acoustic) solver, exact for linear acoustics (Toro 2009, 9.3; SPHysics' Morris branch):
//     p* = (Z_R p_L + Z_L p_R + Z_L Z_R (u_L - u_R)) / (Z_L + Z_R)
//     u* = (Z_L u_L + Z_R u_R + p_L - p_R) / (Z_L + Z_R)
//     rho*_K = rho_K + (p* - p_K) / c_K^2                   (K = L, R: the star states)
//   MUSCL reconstruction with a beta-minmod limiter (Toro 2009, 14.3; SPHysics' TVD option):
//     phi_L = phi_a + d, phi_R = phi_b - d, d = limited(grad phi_a . (r_m - r_a), grad phi_b . (r_b - r_m), phi_b -
//     phi_a) for phi = rho and u (along e); p_K = p_a + c_a^2 (rho_K - rho_a) (the EOS linearised).
//   Conservative (Vila 1999, an ALE scheme whose interfaces move with v0 = (v_a + v_b) / 2):
//     dm_a/dt   = -2 V_a sum_b V_b rho* (v* - v0) . grad_a W_ab               (mass flux: masses evolve)
//     drho_a/dt = sum_b V_b (rho_a v_ab - 2 rho* (v* - v0)) . grad_a W_ab      (from m and dV_a/dt = -V_a sum V_b v_ab
//     . grad W) dv_a/dt   = -(2 / rho_a) sum_b V_b (p* grad_a W_ab + rho* (v* - v_a) (v* - v0) . grad_a W_ab) + g v* =
//     u* e + the upwind particle's velocity across e; rho* the upwind star density.
//   Non-conservative (Parshikov & Medin 2002, after Parshikov 2000; masses fixed):
//     drho_a/dt = 2 rho_a sum_b V_b (v_a - v*) . grad_a W_ab
//     dv_a/dt   = -(2 / rho_a) sum_b V_b p* grad_a W_ab + g
//   Walls (dynamic boundary particles) are the right state with their own density, pressure and
//   velocity, first order, in the Lagrangian form (no mass flux into a wall), for both schemes.
// Every loop is a gather (a writes only to a): the results do not depend on the thread count.
#include <algorithm>
#include <cmath>

#include "core/physics/slots.hpp"
#include "core/sim/state.hpp"
#include "plugins/kernels/kernel.hpp"

namespace sph {

namespace riemann {

struct Star {
  double p = 0;  // Pa
  double u = 0;  // m/s, along e
};

// The linearised Riemann solver's interface pressure and velocity.
inline Star acoustic_star(double rho_l, double c_l, double p_l, double u_l, double rho_r, double c_r, double p_r,
                          double u_r) {
  const double zl = rho_l * c_l, zr = rho_r * c_r;
  const double inv = 1.0 / (zl + zr);
  return {(zr * p_l + zl * p_r + zl * zr * (u_l - u_r)) * inv, (zl * u_l + zr * u_r + p_l - p_r) * inv};
}

// beta-minmod of two slopes: 0 where they differ in sign; beta = 1 is minmod, 2 superbee.
inline double beta_minmod(double x, double y, double beta) {
  if (x * y <= 0.0) return 0.0;
  const double ax = std::abs(x), ay = std::abs(y);
  const double m = std::max(std::min(beta * ax, ay), std::min(ax, beta * ay));
  return x > 0 ? m : -m;
}

// The increment d of the reconstruction phi_L = phi_a + d, phi_R = phi_b - d from the two
// one-sided increments toward the midpoint and the jump phi_b - phi_a: limited, of the jump's
// sign and at most half of it, so the reconstructed states never cross (the pair stays TVD).
// Symmetric in the two increments and odd in all three arguments, so the pair (b, a) gets the
// mirrored reconstruction and the pair fluxes stay antisymmetric.
inline double limited_increment(double da, double db, double jump, double beta) {
  const double d = beta_minmod(da, db, beta);
  if (d * jump <= 0.0) return 0.0;
  const double half = 0.5 * std::abs(jump);
  return std::abs(d) < half ? d : std::copysign(half, jump);
}

}  // namespace riemann

namespace detail {

// Limiter pre-pass: s.riemann_grad_rho[a] = sum_b V_b (rho_b - rho_a) grad_a W_ab and
// s.riemann_grad_v[a] = sum_b V_b (v_b - v_a) (x) grad_a W_ab over fluid neighbours (as
// SPHysics' gradients), for the own fluid particles; the caller fills the halo copies.
template <int D, class K>
void riemann_gradients(State<D>& s, const K& k) {
  const ParticleSet<D>& f = s.fluid;
  const long n = static_cast<long>(s.fluid_fluid.offset.size()) - 1;
  s.riemann_grad_rho.resize(f.size());
  s.riemann_grad_v.resize(f.size());
  Vec<D>* grho = s.riemann_grad_rho.data();
  Mat<D>* gv = s.riemann_grad_v.data();
#pragma omp parallel for schedule(dynamic, 128)
  for (long i = 0; i < n; ++i) {
    const Vec<D> ri = f.r[i], vi = f.v[i];
    const double rhoi = f.rho[i];
    Vec<D> gr = Vec<D>::Zero();
    Mat<D> g = Mat<D>::Zero();
    for (std::uint32_t q = s.fluid_fluid.begin(i), e = s.fluid_fluid.end(i); q < e; ++q) {
      const std::uint32_t j = s.fluid_fluid.at(i, q);
      const Vec<D> dr = ri - f.r[j];
      const double r2 = dr.squaredNorm();
      if (r2 >= k.support2 || r2 == 0.0) continue;
      const Vec<D> gw = (f.m[j] / f.rho[j] * k.grad_factor(std::sqrt(r2))) * dr;  // V_b grad_a W_ab
      gr += (f.rho[j] - rhoi) * gw;
      g.noalias() += (f.v[j] - vi) * gw.transpose();
    }
    grho[i] = gr;
    gv[i] = g;
  }
}

// The Riemann fluid pass: fluid dv/dt, dr/dt, drho/dt (and dm/dt, conservative) over fluid
// and wall neighbours; the limiter reads the gradients of riemann_gradients().
template <int D, class K, bool kConservative>
void riemann_pass(State<D>& s, const K& k, const RiemannSettings& rs, double eps) {
  ParticleSet<D>& f = s.fluid;
  const ParticleSet<D>& w = s.walls;
  const double support2 = k.support2;
  const double h = k.h, eta2 = 0.01 * h * h;
  const double beta = rs.beta;
  const bool limiter = rs.limiter;
  const bool xsph = eps != 0.0;
  const bool transport = f.transport_velocity;
  if (xsph && !transport) throw RuntimeFailure("XSPH without a transport-velocity array (internal error)");
  const Vec<D> g = s.gravity;
  const auto n = static_cast<long>(s.fluid_owned());
  const Vec<D>* grho = limiter ? s.riemann_grad_rho.data() : nullptr;
  const Mat<D>* gv = limiter ? s.riemann_grad_v.data() : nullptr;
  double* dmdt = nullptr;  // conservative: masses evolve (State::mass_field); none in a bare State
  if constexpr (kConservative)
    if (s.dmdt_field != State<D>::kNoField) dmdt = f.extra[s.dmdt_field].data();
  double max_mu = 0, max_acc2 = 0;

#pragma omp parallel for schedule(dynamic, 128) reduction(max : max_mu, max_acc2)
  for (long i = 0; i < n; ++i) {
    const Vec<D> ri = f.r[i], vi = f.v[i];
    const double rhoi = f.rho[i], ci = f.c[i], pi = f.p[i];
    const double vol_i = f.m[i] / rhoi;
    double drho = 0, dm = 0, mu_i = 0;
    Vec<D> acc = Vec<D>::Zero(), xs = Vec<D>::Zero();

    // One neighbour b; kFluid: b is fluid (reconstructed; mass flux with the conservative scheme).
    auto pair = [&]<bool kFluid>(std::uint32_t j) {
      const ParticleSet<D>& set = kFluid ? f : w;
      const Vec<D> dr = ri - set.r[j];  // r_ab
      const double r2 = dr.squaredNorm();
      if (r2 >= support2 || r2 == 0.0) return;
      const double r = std::sqrt(r2);
      const double F = k.grad_factor(r);
      const Vec<D> gw = F * dr;  // grad_a W_ab
      const Vec<D> vb = set.v[j];
      const double rhob = set.rho[j], cb = set.c[j], pb = set.p[j];
      const double vol_b = set.m[j] / rhob;
      const Vec<D> e = dr * (-1.0 / r);  // from a to b
      const double ua = vi.dot(e), ub = vb.dot(e);
      double rho_l = rhoi, rho_r = rhob, u_l = ua, u_r = ub;
      if (kFluid && limiter) {
        // Increments toward the midpoint: grad phi_a . (r_m - r_a) with r_m - r_a = -r_ab / 2;
        // along e for the velocity: e . (grad v_a (r_m - r_a)) = r_ab . grad v_a r_ab / (2 r).
        const double d_rho =
            riemann::limited_increment(-0.5 * grho[i].dot(dr), -0.5 * grho[j].dot(dr), rhob - rhoi, beta);
        const double inv2r = 0.5 / r;
        const double d_u =
            riemann::limited_increment(dr.dot(gv[i] * dr) * inv2r, dr.dot(gv[j] * dr) * inv2r, ub - ua, beta);
        rho_l += d_rho;
        rho_r -= d_rho;
        u_l += d_u;
        u_r -= d_u;
      }
      const double p_l = pi + ci * ci * (rho_l - rhoi), p_r = pb + cb * cb * (rho_r - rhob);
      const riemann::Star star = riemann::acoustic_star(rho_l, ci, p_l, u_l, rho_r, cb, p_r, u_r);
      const double e_gw = -F * r;  // e . grad_a W_ab
      if (kConservative && kFluid) {
        const double u0 = 0.5 * (ua + ub);
        const bool left = star.u >= u0;  // the contact lies ahead of the interface: a's side is sampled
        const double rho_star = left ? rho_l + (star.p - p_l) / (ci * ci) : rho_r + (star.p - p_r) / (cb * cb);
        const Vec<D> across = left ? Vec<D>(vi - ua * e) : Vec<D>(vb - ub * e);
        const Vec<D> v_star = star.u * e + across;
        const double flux = rho_star * (star.u - u0) * e_gw;  // rho* (v* - v0) . grad_a W_ab
        acc -= (2.0 * vol_b / rhoi) * (star.p * gw + flux * (v_star - vi));
        drho += vol_b * (rhoi * (vi - vb).dot(gw) - 2.0 * flux);
        dm -= 2.0 * vol_i * vol_b * flux;
      } else {
        acc -= (2.0 * vol_b * star.p / rhoi) * gw;
        drho += 2.0 * rhoi * vol_b * (ua - star.u) * e_gw;
      }
      mu_i = std::max(mu_i, std::abs(h * (vi - vb).dot(dr) / (r2 + eta2)));
      if constexpr (kFluid) {
        if (xsph) xs -= (set.m[j] * k.w(r) * 2.0 / (rhoi + rhob)) * (vi - vb);
      }
    };

    for (std::uint32_t q = s.fluid_fluid.begin(i), e = s.fluid_fluid.end(i); q < e; ++q)
      pair.template operator()<true>(s.fluid_fluid.at(i, q));
    for (std::uint32_t q = s.fluid_walls.begin(i), e = s.fluid_walls.end(i); q < e; ++q)
      pair.template operator()<false>(s.fluid_walls.at(i, q));

    acc += g;
    f.drhodt[i] = drho;
    f.dvdt[i] = acc;
    if (transport) f.drdt[i] = xsph ? Vec<D>(vi + eps * xs) : vi;
    if (dmdt) dmdt[i] = dm;
    max_mu = std::max(max_mu, mu_i);
    max_acc2 = std::max(max_acc2, acc.squaredNorm());
  }
  s.max_mu = max_mu;
  s.max_accel = std::sqrt(max_acc2);
}

// The fluid part of the right-hand side with a Riemann solver (rs.scheme is not none).
template <int D, class K>
void riemann_rhs(State<D>& s, const K& k, const RiemannSettings& rs, double eps) {
  if (rs.limiter) {
    riemann_gradients<D>(s, k);
    fill_fluid_halo(s.riemann_grad_rho, s);
    fill_fluid_halo(s.riemann_grad_v, s);
  }
  if (rs.scheme == RiemannSettings::Scheme::conservative)
    riemann_pass<D, K, true>(s, k, rs, eps);
  else
    riemann_pass<D, K, false>(s, k, rs, eps);
}

}  // namespace detail

}  // namespace sph
