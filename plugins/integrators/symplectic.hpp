#pragma once
// Symplectic position-Verlet scheme, as SPHysics and DualSPHysics offer it (Leimkuhler
// et al. 1996; DualSPHysics wiki 3.5.2):
//   half step   r^{n+1/2} = r^n + dt/2 u^n,  v^{n+1/2} = v^n + dt/2 F^n,  rho^{n+1/2} = rho^n + dt/2 D^n
//   forces      F^{n+1/2}, D^{n+1/2}, u^{n+1/2} (transport velocity, XSPH) at the half step
//   full step   v^{n+1} = v^n + dt F^{n+1/2},
//               r^{n+1} = r^{n+1/2} + dt/2 (v^{n+1} + u^{n+1/2} - v^{n+1/2}),
//               rho^{n+1} = rho^n (2 - eps) / (2 + eps),  eps = -dt D^{n+1/2} / rho^{n+1/2},
// for fluid position, velocity, density and the fields in State::evolved (advanced like
// v), and wall density (like fluid density). The XSPH correction u - v of the half step
// joins the last half position step (with eps = 0: the transport velocity is v). Two
// right-hand sides per step, second order in dt, time-reversible for r and v.
#include "core/physics/slots.hpp"
#include "plugins/integrators/step_start.hpp"

namespace sph {

template <int D>
class Symplectic final : public Integrator<D> {
 public:
  int rhs_per_step() const override { return 2; }

  void step(State<D>& s, double dt, Stepper<D>& stepper) override {
    ParticleSet<D>& f = s.fluid;
    ParticleSet<D>& w = s.walls;
    const auto n = static_cast<long>(f.size());
    const auto nw = static_cast<long>(w.size());
    start_.save(s, false);

    stepper.rhs(s);
    const double half = 0.5 * dt;
    const Vec<D>* drdt = f.transport_rates();  // read before v moves on
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      f.r[i] += half * drdt[i];
      f.v[i] = start_.v[i] + half * f.dvdt[i];
      f.rho[i] = start_.rho[i] + half * f.drhodt[i];
    }
    for (long i = 0; i < nw; ++i) w.rho[i] = start_.wall_rho[i] + half * w.drhodt[i];
    start_.advance_evolved(s, half);
    stepper.derive(s);

    stepper.rhs(s);
    // The XSPH part of dr/dt (drdt - v at the half step, none without it) rides on the new velocity.
    const bool xsph = f.transport_velocity;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      const Vec<D> v_half = f.v[i];
      f.v[i] = start_.v[i] + dt * f.dvdt[i];
      f.r[i] += half * (f.v[i] + (xsph ? Vec<D>(f.drdt[i] - v_half) : Vec<D>::Zero()));
      const double eps = -dt * f.drhodt[i] / f.rho[i];
      f.rho[i] = start_.rho[i] * (2.0 - eps) / (2.0 + eps);
    }
    for (long i = 0; i < nw; ++i) {
      const double eps = -dt * w.drhodt[i] / w.rho[i];
      w.rho[i] = start_.wall_rho[i] * (2.0 - eps) / (2.0 + eps);
    }
    start_.advance_evolved(s, dt);
    stepper.derive(s);
  }

 private:
  StepStart<D> start_;
};

}  // namespace sph
