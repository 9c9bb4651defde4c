#pragma once
// Verlet scheme of SPHysics (Verlet 1967; Monaghan 1989), one right-hand side per step:
//   r^{n+1}   = r^n + dt u^n + dt^2/2 F^n          (u: transport velocity, XSPH)
//   v^{n+1}   = v^{n-1} + 2 dt F^n,  rho^{n+1} = rho^{n-1} + 2 dt D^n
// and, every `euler_every` steps (and on the first), an Euler step that decouples the
// two interleaved solutions: v^{n+1} = v^n + dt F^n, rho^{n+1} = rho^n + dt D^n. Fields
// in State::evolved and wall density are advanced like rho. The previous step's values
// are per-particle fields of the particle sets (extra scalars), so they follow the
// particles through the cell sort and removal. Second order between Euler steps; with
// an Euler step every fixed N steps the global error is first order in dt.
#include <string>

#include "core/physics/slots.hpp"

namespace sph {

template <int D>
class Verlet final : public Integrator<D> {
 public:
  explicit Verlet(long euler_every) : euler_every_(euler_every) {}
  int rhs_per_step() const override { return 1; }
  // The leapfrog step does not damp a diffusive term: between Euler steps the mode that
  // flips sign every step grows at the rate the term should damp it (configs/sweeps/
  // diffusion_stability.yaml: Fourtakas' delta = 0.15 fails within 0.006 s at 40).
  std::string failure_hint(const std::string& diffusive_terms) const override {
    if (diffusive_terms.empty()) return {};
    return "; with verlet, diffusive terms (here " + diffusive_terms +
           ") grow between its Euler steps where they should damp: a smaller integrator.euler_every (it is " +
           std::to_string(euler_every_) + ") or integrator: symplectic";
  }

  void step(State<D>& s, double dt, Stepper<D>& stepper) override {
    ParticleSet<D>& f = s.fluid;
    ParticleSet<D>& w = s.walls;
    if (!ready_) setup(s);
    // From the state's step count, not a counter of its own: a run resumed from a
    // checkpoint takes its Euler steps where the uninterrupted run did.
    const bool euler = s.step % euler_every_ == 0;
    stepper.rhs(s);
    const auto n = static_cast<long>(f.size());
    const auto nw = static_cast<long>(w.size());
    const double half_dt2 = 0.5 * dt * dt;
    const double tau = euler ? dt : 2.0 * dt;  // rate factor from the base value
    // Positions first: dr/dt may be v as the rates were evaluated.
    const Vec<D>* drdt = f.transport_rates();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) f.r[i] += dt * drdt[i] + half_dt2 * f.dvdt[i];
    for (int d = 0; d < D; ++d) {
      std::vector<double>& prev = f.extra[v_prev_[d]];
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        const double now = f.v[i][d];
        const double base = euler ? now : prev[i];
        prev[i] = now;
        f.v[i][d] = base + tau * f.dvdt[i][d];
      }
    }
    advance(f.rho, f.drhodt, f.extra[rho_prev_], n, euler, tau);
    advance(w.rho, w.drhodt, w.extra[wall_rho_prev_], nw, euler, tau);
    for (std::size_t k = 0; k < s.evolved.size(); ++k)
      advance(f.extra[s.evolved[k][0]], f.extra[s.evolved[k][1]], f.extra[evolved_prev_[k]], n, euler, tau);
    stepper.derive(s);
  }

 private:
  // phi^{n+1} = base + tau rate, base = phi^n (Euler) or phi^{n-1}; prev <- phi^n.
  static void advance(std::vector<double>& value, const std::vector<double>& rate, std::vector<double>& prev, long n,
                      bool euler, double tau) {
    for (long i = 0; i < n; ++i) {
      const double now = value[i];
      const double base = euler ? now : prev[i];
      prev[i] = now;
      value[i] = base + tau * rate[i];
    }
  }

  void setup(State<D>& s) {
    for (int d = 0; d < D; ++d) v_prev_[d] = s.fluid.add_scalar("verlet_v_prev_" + std::to_string(d));
    rho_prev_ = s.fluid.add_scalar("verlet_rho_prev");
    wall_rho_prev_ = s.walls.add_scalar("verlet_rho_prev");
    for (std::size_t k = 0; k < s.evolved.size(); ++k)
      evolved_prev_.push_back(s.fluid.add_scalar("verlet_prev_" + std::to_string(k)));
    ready_ = true;
  }

  long euler_every_;
  bool ready_ = false;
  std::size_t v_prev_[D] = {}, rho_prev_ = 0, wall_rho_prev_ = 0;
  std::vector<std::size_t> evolved_prev_;
};

}  // namespace sph
