#pragma once
// The right-hand side of WCSPH, in its fixed order (ARCHITECTURE.md):
//   1. neighbours: the cell grid is sorted and the neighbour lists (support + skin) are
//      built by the time loop before the integrator, kept over steps while the particles'
//      displacements leave the skin unused (Verlet lists), and read by every evaluation;
//   2. equation of state: done by Stepper::derive after every update;
//   3. boundary preparation: dynamic boundary particles need none (they carry their
//      own density, evolved by continuity in pass 6);
//   4. SPS pre-pass (laminar_sps viscosity only): the velocity gradient of every fluid
//      particle from its fluid and wall neighbours, and from it the SPS stress
//      tau_a / rho_a^2 (plugins/viscosity/laminar_sps.hpp);
//   5. fluid pass, for every fluid particle a (gathering over fluid and wall b):
//        density rate  drho_a/dt = sum_b m_b v_ab . grad_a W_ab            (4.4)
//                      + density diffusion D_a over fluid b (plugins/diffusion)
//        momentum      dv_a/dt   = -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab + R_ab f_ab^n) grad_a W_ab
//                                  + sum_b m_b L_ab v_ab + sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W_ab + g
//                      (4.1, 5.1, 5.21; each viscous term only with a viscosity that has it:
//                      Pi_ab artificial, L_ab laminar, tau laminar_sps; the tensile term only
//                      with a tensile correction)
//        XSPH          dr_a/dt   = v_a + eps sum_b (m_b / rho_ab) v_ba W_ab (fluid b)   (5.19)
//   6. wall pass (walls that evolve density): drho_a/dt = sum_b m_b v_ab . grad_a W_ab over fluid b.
// With a Riemann solver (riemann_solver not none) passes 4 and 5 are replaced by its own
// (core/physics/riemann_pass.hpp): an optional gradient pre-pass for the limiter, then a pair
// loop whose pressure and density rate come from the Riemann problem of each pair.
// Every loop is a gather (a writes only to a), so results do not depend on the thread
// count. The kernel and viscosity are template parameters: one std::visit per pass.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/physics/kernel_correction.hpp"
#include "core/physics/riemann_pass.hpp"
#include "core/physics/slots.hpp"
#include "core/sim/state.hpp"
#include "plugins/diffusion/density_diffusion.hpp"
#include "plugins/kernels/kernel.hpp"
#include "plugins/tensile/tensile_correction.hpp"
#include "plugins/viscosity/viscosity.hpp"

namespace sph {

namespace detail {

// Laminar + SPS pre-pass: s.sps_tau[a] = tau_a / rho_a^2 for every fluid particle a with a
// neighbour list, from dv_i/dx_j = -sum_b (m_b / rho_b) (v_ab)_i F (r_ab)_j over its fluid
// and wall neighbours (plugins/viscosity/laminar_sps.hpp). Returns max_a nu_t, m^2/s.
template <int D, class K>
double sps_pass(State<D>& s, const K& k, const LaminarSpsViscosity& visc) {
  const ParticleSet<D>& f = s.fluid;
  const ParticleSet<D>& w = s.walls;
  const double support2 = k.support2;
  const long n = static_cast<long>(s.fluid_fluid.offset.size()) - 1;  // the lists' queries
  s.sps_tau.resize(f.size());  // halo copies at the tail (no list of their own) are filled by the caller
  const Vec<D>* fr = f.r.data();
  const Vec<D>* fv = f.v.data();
  const double* frho = f.rho.data();
  const double* fm = f.m.data();
  const Vec<D>* wr = w.r.data();
  const Vec<D>* wv = w.v.data();
  const double* wrho = w.rho.data();
  const double* wm = w.m.data();
  SymTensor<D>* tau = s.sps_tau.data();
  double max_nu_t = 0;
#pragma omp parallel for schedule(dynamic, 128) reduction(max : max_nu_t)
  for (long i = 0; i < n; ++i) {
    const Vec<D> ri = fr[i], vi = fv[i];
    Eigen::Matrix<double, D, D> grad = Eigen::Matrix<double, D, D>::Zero();  // dv_i/dx_j
    auto add = [&](const Vec<D>& rb, const Vec<D>& vb, double rhob, double mb) {
      const Vec<D> dr = ri - rb;
      const double r2 = dr.squaredNorm();
      if (r2 >= support2 || r2 == 0.0) return;
      const double F = k.grad_factor(std::sqrt(r2));
      grad.noalias() -= ((mb / rhob) * F) * (vi - vb) * dr.transpose();
    };
    for (std::uint32_t q = s.fluid_fluid.begin(i), e = s.fluid_fluid.end(i); q < e; ++q) {
      const std::uint32_t j = s.fluid_fluid.at(i, q);
      add(fr[j], fv[j], frho[j], fm[j]);
    }
    for (std::uint32_t q = s.fluid_walls.begin(i), e = s.fluid_walls.end(i); q < e; ++q) {
      const std::uint32_t j = s.fluid_walls.at(i, q);
      add(wr[j], wv[j], wrho[j], wm[j]);
    }
    double nu_t = 0;
    tau[i] = visc.tau_over_rho2<D>(grad, frho[i], nu_t);
    max_nu_t = std::max(max_nu_t, nu_t);
  }
  return max_nu_t;
}

// The fields of one neighbour set that the fluid pass reads, as flat arrays (vectors are D
// consecutive doubles): the pair loop indexes them directly, with no Eigen temporaries.
template <int D>
struct PairSource {
  const double *r, *v, *rho, *p_rho2, *c, *m;
  const double* tau;  // tau / rho^2, kSymComponents<D> per particle (laminar_sps, fluid), else nullptr
  explicit PairSource(const ParticleSet<D>& set, const SymTensor<D>* tau_b = nullptr)
      : r(flat_data<D>(set.r)),
        v(flat_data<D>(set.v)),
        rho(set.rho.data()),
        p_rho2(set.p_rho2.data()),
        c(set.c.data()),
        m(set.m.data()),
        tau(tau_b ? tau_b->data() : nullptr) {}
};

// Particle a's own values and its sums over neighbours. Vectors are three scalars
// (the components beyond D stay zero and are never touched): inside the vectorised pair
// loop only scalars vectorise, a local array becomes per-lane memory.
template <int D>
struct PairSums {
  double r0 = 0, r1 = 0, r2 = 0, v0 = 0, v1 = 0, v2 = 0;
  double rho = 0, c = 0, p_rho2 = 0;
  double corr[9] = {};             // A_a, row-major in a 3 x 3 layout (kernel correction only)
  double tau[6] = {};              // tau_a / rho_a^2 (laminar_sps only)
  double drho = 0, mu = 0;         // drho_a/dt, max_b |mu_ab|
  double acc[3] = {}, xs[3] = {};  // dv_a/dt without gravity, XSPH sum
};

// Particle i's own values (position, velocity, density, sound speed, p/rho^2), the sums zero.
template <int D>
inline PairSums<D> own_values(const ParticleSet<D>& f, std::size_t i) {
  PairSums<D> a;
  a.r0 = f.r[i][0], a.v0 = f.v[i][0];
  if constexpr (D > 1) a.r1 = f.r[i][1], a.v1 = f.v[i][1];
  if constexpr (D > 2) a.r2 = f.r[i][2], a.v2 = f.v[i][2];
  a.rho = f.rho[i];
  a.c = f.c[i];
  a.p_rho2 = f.p_rho2[i];
  return a;
}

// x . y over the first D components.
template <int D>
inline double dot3(double x0, double x1, double x2, double y0, double y1, double y2) {
  double s = x0 * y0;
  if constexpr (D > 1) s += x1 * y1;
  if constexpr (D > 2) s += x2 * y2;
  return s;
}

// Adds the pairs of particle a (index ia, values in `a`) with the neighbours idx[0, n) of
// `b` to a's sums. The body is branch-free (a pair outside the support contributes zeros
// through masks), so the compiler vectorises it across neighbours: gathers, vector square
// roots and divisions (docs/performance.md). kFluid: b is the fluid (XSPH, density
// diffusion and tau_b act between fluid particles only). kXsph: add the XSPH sum (a
// template parameter: a loop-invariant `if` inside keeps GCC 12 from vectorising).
// Always inlined into the fluid pass: with the mask and kernel forms below, 1.1-1.3x faster
// than a call per particle (docs/performance.md, "The pair loop alone").
template <int D, class K, class V, class Diff, class Tens, bool kCorrected, bool kFluid, bool kXsph>
[[gnu::always_inline]] inline void add_pairs(const K& k_in, const V& visc_in, const Diff& diff_in, const Tens& tens_in,
                                             double inv_wdp, std::uint32_t ia, PairSums<D>& a, const PairSource<D>& b,
                                             const std::uint32_t* idx, std::uint32_t n) {
  static_assert(D >= 1 && D <= 3);
  // Local copies of the plugins' parameters: read through a reference inside the loop,
  // they keep GCC 12 from vectorising it.
  const K k = k_in;
  const V visc = visc_in;
  const Diff diff = diff_in;
  const Tens tens = tens_in;
  const double support2 = k.support2, h = k.h, eta2 = 0.01 * k.h * k.h;
  const double rhoi = a.rho, ci = a.c, pi_term = a.p_rho2;
  const double ri0 = a.r0, ri1 = a.r1, ri2 = a.r2, vi0 = a.v0, vi1 = a.v1, vi2 = a.v2;
  // A_a (kernel correction) and tau_a (SPS) as scalars; unused ones stay zero.
  const double c00 = a.corr[0], c01 = a.corr[1], c02 = a.corr[2], c10 = a.corr[3], c11 = a.corr[4], c12 = a.corr[5],
               c20 = a.corr[6], c21 = a.corr[7], c22 = a.corr[8];
  const double t0 = a.tau[0], t1 = a.tau[1], t2 = a.tau[2], t3 = a.tau[3], t4 = a.tau[4], t5 = a.tau[5];
  const double *br = b.r, *bv = b.v, *brho = b.rho, *bp = b.p_rho2, *bc = b.c, *bm = b.m, *btau = b.tau;
  constexpr int kS = kSymComponents<D>;
  double drho = 0, mu_max = 0;
  double acc0 = 0, acc1 = 0, acc2 = 0, xs0 = 0, xs1 = 0, xs2 = 0;
  // Whole vectors of 8 lanes: the lanes past n read the next list's entries (or the list's
  // padding, NeighbourList::kPadding) and are masked off, so there is no scalar remainder
  // loop, which took half the time for lists of about 40 entries.
  const std::uint32_t n_vec = (n + 7u) & ~7u;
#pragma omp simd simdlen(8) reduction(+ : drho, acc0, acc1, acc2, xs0, xs1, xs2) reduction(max : mu_max)
  for (std::uint32_t q = 0; q < n_vec; ++q) {
    // A signed 32-bit index: what a gather instruction takes (lists stay below 2^31 entries).
    const auto j = static_cast<std::int32_t>(idx[q]);
    const double dr0 = ri0 - br[D * j], dv0 = vi0 - bv[D * j];
    double dr1 = 0, dv1 = 0, dr2 = 0, dv2 = 0;
    if constexpr (D > 1) dr1 = ri1 - br[D * j + 1], dv1 = vi1 - bv[D * j + 1];
    if constexpr (D > 2) dr2 = ri2 - br[D * j + 2], dv2 = vi2 - bv[D * j + 2];
    const double r2 = dot3<D>(dr0, dr1, dr2, dr0, dr1, dr2);
    const double vr = dot3<D>(dv0, dv1, dv2, dr0, dr1, dr2);
    // `&`, not `&&`, and the kernel without its clamp (masked here): GCC 12 vectorises the
    // loop better so, 1.1-1.3x (docs/performance.md, "The pair loop alone").
    const bool in = (q < n) & (r2 < support2) & (r2 > 0.0);
    const double r = std::sqrt(r2);
    const double F = in ? grad_factor_inside(k, r) : 0.0;
    // grad_a W_ab = F r_ab, or A_a F r_ab corrected: `gw` stands for F r_ab in the terms.
    double gw0 = F * dr0, gw1 = F * dr1, gw2 = F * dr2;
    if constexpr (kCorrected) {
      gw0 = F * dot3<D>(c00, c01, c02, dr0, dr1, dr2);
      gw1 = F * dot3<D>(c10, c11, c12, dr0, dr1, dr2);
      gw2 = F * dot3<D>(c20, c21, c22, dr0, dr1, dr2);
    }
    const double rhob = brho[j], pb_rho2 = bp[j], mb = bm[j];
    double drho_pair = mb * dot3<D>(dv0, dv1, dv2, gw0, gw1, gw2);
    const double inv_r2_eta2 = 1.0 / (r2 + eta2);
    const double mu = in ? h * vr * inv_r2_eta2 : 0.0;
    const double inv_rho_mean = 2.0 / (rhoi + rhob);
    double scalar = pi_term + pb_rho2;  // multiplies -m_b gw
    if constexpr (Tens::kActive) scalar += (tens.r_of(pi_term) + tens.r_of(pb_rho2)) * tens.f_n(k.w(r), inv_wdp);
    if constexpr (V::kPi) scalar += visc.pi(vr, mu, 0.5 * (ci + bc[j]), inv_rho_mean);
    const double ms = -(mb * scalar);
    double pa0 = ms * gw0, pa1 = ms * gw1, pa2 = ms * gw2;
    if constexpr (V::kLaminar) {
      const double lam = mb * visc.laminar(F * r2 * inv_r2_eta2, rhoi + rhob);
      pa0 += lam * dv0, pa1 += lam * dv1, pa2 += lam * dv2;
    }
    if constexpr (V::kSps) {
      // m_b (tau_a + tau_b) . gw; walls carry tau = 0. Components (xx, xz, zz) in 2D,
      // (xx, xy, xz, yy, yz, zz) in 3D.
      double u0 = t0, u1 = t1, u2 = t2, u3 = t3, u4 = t4, u5 = t5;
      if constexpr (kFluid) {
        const double* tb = btau + kS * j;
        u0 += tb[0];
        if constexpr (kS > 1) u1 += tb[1], u2 += tb[2];
        if constexpr (kS > 3) u3 += tb[3], u4 += tb[4], u5 += tb[5];
      }
      if constexpr (D == 1) {
        pa0 += mb * u0 * gw0;
      } else if constexpr (D == 2) {
        pa0 += mb * (u0 * gw0 + u1 * gw1);
        pa1 += mb * (u1 * gw0 + u2 * gw1);
      } else {
        pa0 += mb * (u0 * gw0 + u1 * gw1 + u2 * gw2);
        pa1 += mb * (u1 * gw0 + u3 * gw1 + u4 * gw2);
        pa2 += mb * (u2 * gw0 + u4 * gw1 + u5 * gw2);
      }
    }
    if constexpr (kFluid && Diff::kActive)
      drho_pair += diff.template term<D>(ia, static_cast<std::uint32_t>(j), dr0, dr1, dr2, rhoi, rhob, F,
                                         F * r2 * inv_r2_eta2, mb / rhob);
    drho += drho_pair;
    acc0 += pa0;
    if constexpr (D > 1) acc1 += pa1;
    if constexpr (D > 2) acc2 += pa2;
    mu_max = std::max(mu_max, std::abs(mu));
    if constexpr (kXsph) {
      const double wx = in ? -(mb * w_inside(k, r) * inv_rho_mean) : 0.0;
      xs0 += wx * dv0;
      if constexpr (D > 1) xs1 += wx * dv1;
      if constexpr (D > 2) xs2 += wx * dv2;
    }
  }
  a.drho += drho;
  a.mu = std::max(a.mu, mu_max);
  a.acc[0] += acc0, a.acc[1] += acc1, a.acc[2] += acc2;
  a.xs[0] += xs0, a.xs[1] += xs1, a.xs[2] += xs2;
}

// kCorrected: the kernel gradient is A_a grad_a W_ab (s.gradient_correction) in the
// continuity, pressure, artificial-viscosity, tensile and SPS terms.
template <int D, class K, class V, class Diff, class Tens, bool kCorrected>
void fluid_pass(State<D>& s, const K& k, const V& visc, const Diff& diff, const Tens& tens, double eps) {
  ParticleSet<D>& f = s.fluid;
  const Vec<D> g = s.gravity;
  const auto n = static_cast<long>(s.fluid_owned());  // halo copies are neighbours only
  const SymTensor<D>* ftau = nullptr;                 // tau / rho^2 of the fluid (laminar_sps only)
  if constexpr (V::kSps) ftau = s.sps_tau.data();
  const PairSource<D> fluid(f, ftau), walls(s.walls);
  const Mat<D>* corr = nullptr;
  if constexpr (kCorrected) corr = s.gradient_correction.data();
  const bool xsph = eps != 0.0;
  const bool transport = f.transport_velocity;
  if (xsph && !transport) throw RuntimeFailure("XSPH without a transport-velocity array (internal error)");
  double inv_wdp = 0;
  if constexpr (Tens::kActive) inv_wdp = 1.0 / k.w(tens.dp);
  const std::uint32_t* ff = s.fluid_fluid.index.data();
  const std::int16_t* ffd = s.fluid_fluid.delta.data();
  const bool relative = s.fluid_fluid.relative;
  const std::uint32_t* fw = s.fluid_walls.index.data();
  double max_mu = 0, max_acc2 = 0;

  // Static: each thread takes the same contiguous share of the particles as in the
  // integrator's and the equation of state's static loops, so the values it writes here
  // stay in its own core's caches; dynamic chunks scattered them across the two cores and
  // were up to 1.2x slower on 2 threads (1.02-1.21x, docs/performance.md), though they balance the
  // free surface's shorter lists better. Each particle is computed alone and the
  // reductions are maxima: same bits for any schedule.
#pragma omp parallel reduction(max : max_mu, max_acc2)
  {
    std::vector<std::uint32_t> absolute;  // this thread's relative list as indices
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      PairSums<D> a = own_values(f, static_cast<std::size_t>(i));
      if constexpr (kCorrected)
        for (int d = 0; d < D; ++d)
          for (int e = 0; e < D; ++e) a.corr[3 * d + e] = corr[i](d, e);  // 3 x 3 layout
      if constexpr (V::kSps)
        for (int c = 0; c < kSymComponents<D>; ++c) a.tau[c] = ftau[i][c];
      const auto ui = static_cast<std::uint32_t>(i);
      const std::uint32_t fb = s.fluid_fluid.begin(i), wb = s.fluid_walls.begin(i);
      const std::uint32_t nf = s.fluid_fluid.end(i) - fb, nw = s.fluid_walls.end(i) - wb;
      const std::uint32_t* list = relative ? absolute_list(ffd + fb, nf, ui, absolute) : ff + fb;
      if (xsph)
        add_pairs<D, K, V, Diff, Tens, kCorrected, true, true>(k, visc, diff, tens, inv_wdp, ui, a, fluid, list, nf);
      else
        add_pairs<D, K, V, Diff, Tens, kCorrected, true, false>(k, visc, diff, tens, inv_wdp, ui, a, fluid, list, nf);
      add_pairs<D, K, V, Diff, Tens, kCorrected, false, false>(k, visc, diff, tens, inv_wdp, ui, a, walls, fw + wb, nw);
      Vec<D> acc;
      for (int d = 0; d < D; ++d) acc[d] = a.acc[d] + g[d];
      f.drhodt[i] = a.drho;
      f.dvdt[i] = acc;
      if (transport)
        for (int d = 0; d < D; ++d) f.drdt[i][d] = xsph ? f.v[i][d] + eps * a.xs[d] : f.v[i][d];
      max_mu = std::max(max_mu, a.mu);
      max_acc2 = std::max(max_acc2, acc.squaredNorm());
    }
  }
  s.max_mu = max_mu;
  s.max_accel = std::sqrt(max_acc2);
}

// Branch free and vectorised across each wall particle's fluid neighbours like the fluid
// pass (whole 8-lane vectors, the lanes past the list masked off).
template <int D, class K>
void wall_pass(State<D>& s, const K& k_in) {
  ParticleSet<D>& w = s.walls;
  const ParticleSet<D>& f = s.fluid;
  const K k = k_in;  // a local copy: read through a reference, GCC 12 does not vectorise
  const double support2 = k.support2;
  const double *fr = flat_data<D>(f.r), *fv = flat_data<D>(f.v), *fm = f.m.data();
  const double *wr = flat_data<D>(w.r), *wv = flat_data<D>(w.v);
  const auto binned = static_cast<long>(s.wall_cells.binned);
  const auto total = static_cast<long>(w.size());
#pragma omp parallel
  {
    std::vector<std::uint32_t> scratch;  // a relative list as indices (lists between two sets are absolute)
#pragma omp for schedule(static)
    for (long i = 0; i < binned; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const std::uint32_t n = s.wall_fluid.end(ui) - s.wall_fluid.begin(ui), n_vec = (n + 7u) & ~7u;
      const std::uint32_t* idx = padded_indices(s.wall_fluid, ui, scratch);
      const double *ri = wr + D * ui, *vi = wv + D * ui;
      const double ri0 = ri[0], vi0 = vi[0];
      const double ri1 = D > 1 ? ri[1] : 0.0, vi1 = D > 1 ? vi[1] : 0.0;
      const double ri2 = D > 2 ? ri[2] : 0.0, vi2 = D > 2 ? vi[2] : 0.0;
      double drho = 0;
#pragma omp simd simdlen(8) reduction(+ : drho)
      for (std::uint32_t q = 0; q < n_vec; ++q) {
        const auto j = static_cast<std::int32_t>(idx[q]);
        const double dr0 = ri0 - fr[D * j], dv0 = vi0 - fv[D * j];
        double dr1 = 0, dv1 = 0, dr2 = 0, dv2 = 0;
        if constexpr (D > 1) dr1 = ri1 - fr[D * j + 1], dv1 = vi1 - fv[D * j + 1];
        if constexpr (D > 2) dr2 = ri2 - fr[D * j + 2], dv2 = vi2 - fv[D * j + 2];
        const double r2 = dot3<D>(dr0, dr1, dr2, dr0, dr1, dr2);
        const bool in = (q < n) & (r2 < support2) & (r2 > 0.0);
        const double F = in ? grad_factor_inside(k, std::sqrt(r2)) : 0.0;
        drho += fm[j] * dot3<D>(dv0, dv1, dv2, dr0, dr1, dr2) * F;
      }
      w.drhodt[ui] = drho;
    }
  }
  // Walls outside the grid have no fluid within reach.
  for (long i = binned; i < total; ++i) w.drhodt[i] = 0.0;
}

// The wall density rate: by continuity over fluid neighbours, or zero for the whole step.
template <int D, class K>
void wall_rates(State<D>& s, const K& k, bool evolve) {
  if (evolve)
    wall_pass<D>(s, k);
  else
    std::fill(s.walls.drhodt.begin(), s.walls.drhodt.end(), 0.0);
}

}  // namespace detail

// Evaluates the right-hand side into s.fluid.{dvdt, drdt, drhodt} and s.walls.drhodt, and
// the diagnostics s.max_accel, s.max_mu, s.max_nu (and s.sps_tau with laminar_sps). The
// pre-passes (SPS stress, delta-SPH gradients, kernel correction) run only for the
// options that need them, and their results are copied onto the periodic halo.
template <int D>
void compute_rhs(State<D>& s, const Kernel<D>& kernel, const Viscosity& viscosity, const DensityDiffusion& diffusion,
                 const TensileCorrection& tensile, const XsphSettings& xsph, bool walls_evolve_density,
                 const KernelCorrection& correction = {}, const RiemannSettings& riemann = {}) {
  if (riemann.scheme != RiemannSettings::Scheme::none) {
    // The scene check (PluginEntry::needs) has ruled out viscosity, diffusion, tensile and
    // kernel corrections: only the kernel is dispatched.
    std::visit(
        [&](const auto& k) {
          detail::riemann_rhs<D>(s, k, riemann, xsph.eps);
          detail::wall_rates<D>(s, k, walls_evolve_density);
        },
        kernel);
    s.max_nu = 0.0;
    return;
  }
  std::visit(
      [&](const auto& k, const auto& visc, const auto& diff_in, const auto& tens) {
        using K = std::decay_t<decltype(k)>;
        using V = std::decay_t<decltype(visc)>;
        using Df = std::decay_t<decltype(diff_in)>;
        using Tn = std::decay_t<decltype(tens)>;
        double max_nu_t = 0;
        if constexpr (V::kSps) {
          max_nu_t = detail::sps_pass<D>(s, k, visc);
          fill_fluid_halo(s.sps_tau, s);
        }
        Df diff = diff_in;
        if constexpr (Df::kGradient) {  // delta-SPH: L_a over fluid, then <grad rho>^L
          s.correction_fallbacks += correction_matrices<D>(s, k, false, diff.min_rcond, s.delta_l);
          renormalised_density_gradient<D>(s, k, s.delta_l, s.density_gradient);
          fill_fluid_halo(s.density_gradient, s);
          if (!s.density_gradient.empty()) diff.gradient = flat_data<D>(s.density_gradient);
        }
        using Mode = KernelCorrection::Mode;
        if (correction.mode == Mode::none) {
          detail::fluid_pass<D, K, V, Df, Tn, false>(s, k, visc, diff, tens, xsph.eps);
        } else {
          if (correction.mode == Mode::kgc)
            s.correction_fallbacks +=
                correction_matrices<D>(s, k, correction.walls, correction.min_rcond, s.gradient_correction);
          else
            shepard_matrices<D>(s, k, correction.walls, s.gradient_correction);
          detail::fluid_pass<D, K, V, Df, Tn, true>(s, k, visc, diff, tens, xsph.eps);
        }
        if constexpr (V::kLaminar)
          s.max_nu = visc.nu + max_nu_t;
        else
          s.max_nu = 0.0;
        detail::wall_rates<D>(s, k, walls_evolve_density);
      },
      kernel, viscosity, diffusion, tensile);
}

}  // namespace sph
