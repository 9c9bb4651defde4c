#pragma once
// Monaghan (1989) predictor-corrector, SEED-SUMMARY (5.23-5.38), as in SPHysics:
//   predictor  phi^{n+1/2} = phi^n + dt/2 F(phi^n)
//   corrector  phi^{n+1/2} = phi^n + dt/2 F(phi^{n+1/2}_predicted)
//   final      phi^{n+1}   = 2 phi^{n+1/2} - phi^n
// for fluid position (with the XSPH transport velocity), velocity, density and the fields
// in State::evolved (thermal energy), and wall density; pressure follows from the equation of state after each update.
// Two right-hand-side evaluations per step. Second order in dt.
#include "core/physics/slots.hpp"
#include "plugins/integrators/step_start.hpp"

namespace sph {

template <int D>
class PredictorCorrector final : public Integrator<D> {
 public:
  int rhs_per_step() const override { return 2; }

  void step(State<D>& s, double dt, Stepper<D>& stepper) override {
    start_.save(s, true);
    stepper.rhs(s);
    advance(s, 0.5 * dt);
    stepper.derive(s);
    stepper.rhs(s);
    // 2 (phi^n + dt/2 F) - phi^n = phi^n + dt F
    advance(s, dt);
    stepper.derive(s);
  }

 private:
  void advance(State<D>& s, double tau) {
    ParticleSet<D>& f = s.fluid;
    ParticleSet<D>& w = s.walls;
    const auto n = static_cast<long>(f.size());
    const Vec<D>* drdt = f.transport_rates();  // read before v moves on
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      f.r[i] = start_.r[i] + tau * drdt[i];
      f.v[i] = start_.v[i] + tau * f.dvdt[i];
      f.rho[i] = start_.rho[i] + tau * f.drhodt[i];
    }
    start_.advance_evolved(s, tau);
    const auto nw = static_cast<long>(w.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < nw; ++i) w.rho[i] = start_.wall_rho[i] + tau * w.drhodt[i];
  }

  StepStart<D> start_;
};

}  // namespace sph
