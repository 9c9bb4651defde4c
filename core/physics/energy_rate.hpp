#pragma once
// The thermal energy equation, SEED-SUMMARY (4.7), a pass of its own that runs only
// with `energy: thermal` (a scene without it pays nothing):
//   de_a/dt = 1/2 sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) v_ab . grad_a W_ab
// over fluid and wall neighbours, plus the heating of the laminar and SPS viscous terms
// (which have no Pi_ab): in all, -1/2 sum_b a_ab . v_ab with a_ab the pair's pressure and
// viscous acceleration of a, so that with the momentum equation the total
// sum_a m_a (v_a^2 / 2 + e_a) is conserved pair by pair (walls aside). The wall friction
// (plugins/friction) runs after this pass and adds the heat of its drag.
#include <cmath>
#include <variant>

#include "core/particles/sym_tensor.hpp"
#include "core/sim/state.hpp"
#include "plugins/kernels/kernel.hpp"
#include "plugins/viscosity/viscosity.hpp"

namespace sph {

namespace detail {

template <int D, class K, class V>
void energy_pass(State<D>& s, const K& k, const V& visc) {
  ParticleSet<D>& f = s.fluid;
  const ParticleSet<D>& w = s.walls;
  std::vector<double>& dedt = f.extra[s.dedt_field];
  const double support2 = k.support2, h = k.h, eta2 = 0.01 * h * h;
  const auto n = static_cast<long>(s.fluid_owned());
#pragma omp parallel for schedule(dynamic, 128)
  for (long i = 0; i < n; ++i) {
    const Vec<D> ri = f.r[i], vi = f.v[i];
    const double rhoi = f.rho[i], ci = f.c[i], pi_term = f.p_rho2[i];
    double rate = 0;
    auto add = [&](const ParticleSet<D>& set, const NeighbourList& list) {
      for (std::uint32_t q = list.begin(i), q_end = list.end(i); q < q_end; ++q) {
        const std::uint32_t j = list.at(i, q);
        const Vec<D> dr = ri - set.r[j];
        const double r2 = dr.squaredNorm();
        if (r2 >= support2 || r2 == 0.0) continue;
        const double F = k.grad_factor(std::sqrt(r2));
        const Vec<D> dv = vi - set.v[j];
        const double vr = dv.dot(dr);
        double pib = 0;
        if constexpr (V::kPi) {
          const double mu = h * vr / (r2 + eta2);
          pib = visc.pi(vr, mu, 0.5 * (ci + set.c[j]), 2.0 / (rhoi + set.rho[j]));
        }
        rate += set.m[j] * (pi_term + set.p_rho2[j] + pib) * vr * F;
        // -a_ab . v_ab of the laminar and SPS terms (a_ab = m_b L_ab v_ab, m_b tau_ab F r_ab).
        if constexpr (V::kLaminar)
          rate -= set.m[j] * visc.laminar(F * r2 / (r2 + eta2), rhoi + set.rho[j]) * dv.squaredNorm();
        if constexpr (V::kSps) {
          const SymTensor<D> tau = (&set == &f) ? SymTensor<D>(s.sps_tau[i] + s.sps_tau[j]) : s.sps_tau[i];
          rate -= set.m[j] * sym_mul<D>(tau, F * dr).dot(dv);
        }
      }
    };
    add(f, s.fluid_fluid);
    add(w, s.fluid_walls);
    dedt[i] = 0.5 * rate;
  }
}

}  // namespace detail

// Fills fluid.extra[s.dedt_field] for the own fluid particles.
template <int D>
void compute_energy_rate(State<D>& s, const Kernel<D>& kernel, const Viscosity& viscosity) {
  std::visit([&](const auto& k, const auto& visc) { detail::energy_pass<D>(s, k, visc); }, kernel, viscosity);
}

}  // namespace sph
