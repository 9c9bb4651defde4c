#pragma once
// Beeman (1976) scheme in its predictor-corrector form, as SPHysics offers it: with the
// rates F^n of this step and F^{n-1} of the previous one,
//   predictor  r^{n+1}   = r^n + dt u^n + dt^2/6 (4 F^n - F^{n-1})   (u: transport velocity, XSPH)
//              v^{n+1}_p = v^n + dt/2 (3 F^n - F^{n-1}),  rho^{n+1}_p = rho^n + dt/2 (3 D^n - D^{n-1})
//   forces     F^{n+1}, D^{n+1} at the predicted state
//   corrector  v^{n+1}   = v^n + dt/6 (2 F^{n+1} + 5 F^n - F^{n-1}),  likewise rho
// for fluid velocity, density and the fields in State::evolved, and wall density. The
// position is the predictor's (Beeman's: it needs no force at n+1). On the first step
// F^{n-1} = F^n. The previous rates are per-particle fields (extra scalars), so they
// follow the particles through the cell sort and removal. Two right-hand sides per step.
// Beeman's velocity has a local error dt^3/12 F'': second order in dt (positions are
// third order where the force depends on position only). SPHysics corrects with the
// Adams-Moulton weights (5, 8, -1)/12 instead, a third-order velocity whose first step
// (no F^{n-1}) then dominates the error: a mixed order (measured 1.7); we keep Beeman's.
#include <string>
#include <vector>

#include "core/physics/slots.hpp"
#include "plugins/integrators/step_start.hpp"

namespace sph {

template <int D>
class Beeman final : public Integrator<D> {
 public:
  int rhs_per_step() const override { return 2; }

  void step(State<D>& s, double dt, Stepper<D>& stepper) override {
    ParticleSet<D>& f = s.fluid;
    ParticleSet<D>& w = s.walls;
    // The first step of the run (s.step, not this object's history: a resumed run has
    // F^{n-1} in its checkpoint) starts with F^{n-1} = F^n.
    const bool first = s.step == 0;
    if (!ready_) setup(s);
    start_.save(s, true);
    stepper.rhs(s);
    // This step's rates F^n (the sets are not re-sorted within a step).
    a_now_ = f.dvdt;
    d_now_ = f.drhodt;
    wall_d_now_ = w.drhodt;
    rate_now_.resize(s.evolved.size());
    for (std::size_t k = 0; k < s.evolved.size(); ++k) rate_now_[k] = f.extra[s.evolved[k][1]];
    if (first) remember(s);  // F^{n-1} = F^n

    const auto n = static_cast<long>(f.size());
    const double dt2_6 = dt * dt / 6.0, half = 0.5 * dt;
    const Vec<D>* drdt = f.transport_rates();  // read before v moves on
    for (int d = 0; d < D; ++d) {
      const std::vector<double>& prev = f.extra[a_prev_[d]];
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        f.r[i][d] = start_.r[i][d] + dt * drdt[i][d] + dt2_6 * (4.0 * a_now_[i][d] - prev[i]);
        f.v[i][d] = start_.v[i][d] + half * (3.0 * a_now_[i][d] - prev[i]);
      }
    }
    predict(f.rho, start_.rho, d_now_, f.extra[d_prev_], half);
    predict(w.rho, start_.wall_rho, wall_d_now_, w.extra[wall_d_prev_], half);
    for (std::size_t k = 0; k < s.evolved.size(); ++k)
      predict(f.extra[s.evolved[k][0]], start_.evolved[k], rate_now_[k], f.extra[evolved_prev_[k]], half);
    stepper.derive(s);

    stepper.rhs(s);
    const double dt6 = dt / 6.0;
    for (int d = 0; d < D; ++d) {
      const std::vector<double>& prev = f.extra[a_prev_[d]];
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i)
        f.v[i][d] = start_.v[i][d] + dt6 * (2.0 * f.dvdt[i][d] + 5.0 * a_now_[i][d] - prev[i]);
    }
    correct(f.rho, start_.rho, f.drhodt, d_now_, f.extra[d_prev_], dt6);
    correct(w.rho, start_.wall_rho, w.drhodt, wall_d_now_, w.extra[wall_d_prev_], dt6);
    for (std::size_t k = 0; k < s.evolved.size(); ++k)
      correct(f.extra[s.evolved[k][0]], start_.evolved[k], f.extra[s.evolved[k][1]], rate_now_[k],
              f.extra[evolved_prev_[k]], dt6);
    remember(s);  // F^n becomes the next step's F^{n-1}
    stepper.derive(s);
  }

 private:
  // value = start + half (3 now - prev)
  static void predict(std::vector<double>& value, const std::vector<double>& start, const std::vector<double>& now,
                      const std::vector<double>& prev, double half) {
    for (std::size_t i = 0; i < value.size(); ++i) value[i] = start[i] + half * (3.0 * now[i] - prev[i]);
  }
  // value = start + dt/6 (2 next + 5 now - prev)
  static void correct(std::vector<double>& value, const std::vector<double>& start, const std::vector<double>& next,
                      const std::vector<double>& now, const std::vector<double>& prev, double dt6) {
    for (std::size_t i = 0; i < value.size(); ++i) value[i] = start[i] + dt6 * (2.0 * next[i] + 5.0 * now[i] - prev[i]);
  }

  void remember(State<D>& s) {
    ParticleSet<D>& f = s.fluid;
    for (std::size_t i = 0; i < f.size(); ++i)
      for (int d = 0; d < D; ++d) f.extra[a_prev_[d]][i] = a_now_[i][d];
    f.extra[d_prev_] = d_now_;
    s.walls.extra[wall_d_prev_] = wall_d_now_;
    for (std::size_t k = 0; k < s.evolved.size(); ++k) f.extra[evolved_prev_[k]] = rate_now_[k];
  }

  void setup(State<D>& s) {
    for (int d = 0; d < D; ++d) a_prev_[d] = s.fluid.add_scalar("beeman_a_prev_" + std::to_string(d));
    d_prev_ = s.fluid.add_scalar("beeman_drho_prev");
    wall_d_prev_ = s.walls.add_scalar("beeman_drho_prev");
    for (std::size_t k = 0; k < s.evolved.size(); ++k)
      evolved_prev_.push_back(s.fluid.add_scalar("beeman_rate_prev_" + std::to_string(k)));
    ready_ = true;
  }

  StepStart<D> start_;
  VecArray<D> a_now_;
  std::vector<double> d_now_, wall_d_now_;
  std::vector<std::vector<double>> rate_now_;
  bool ready_ = false;
  std::size_t a_prev_[D] = {}, d_prev_ = 0, wall_d_prev_ = 0;
  std::vector<std::size_t> evolved_prev_;
};

}  // namespace sph
