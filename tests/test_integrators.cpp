// Every integrator of the registry against problems with exact solutions, through a
// stand-in Stepper (no SPH: the right-hand side is given):
// - free fall (constant acceleration, transport velocity v): exact to round-off;
// - a harmonic oscillator dv/dt = -omega^2 r with a decaying density drho/dt = -lambda rho
//   (fluid and wall density): the global error at t = 1 s falls at second order in dt
//   (slope of log error over dt = 1/40 ... 1/320 s; Beeman: second order in velocity);
//   first order for Verlet, whose Euler step every fixed number of steps (here 3) makes it so. (With an even number the
//   Euler errors of the two interleaved leapfrog solutions cancel: measured 1.93 at 10.)
#include <cmath>
#include <vector>

#include <doctest/doctest.h>

#include "core/physics/slots.hpp"
#include "core/registry/registry.hpp"

using namespace sph;

namespace {

struct Problem final : Stepper<2> {
  double omega2 = 0, lambda = 0;
  Vec<2> g = Vec<2>::Zero();
  void rhs(State<2>& s) override {
    for (std::size_t i = 0; i < s.fluid.size(); ++i) {
      s.fluid.dvdt[i] = g - omega2 * s.fluid.r[i];
      s.fluid.drdt[i] = s.fluid.v[i];
      s.fluid.drhodt[i] = -lambda * s.fluid.rho[i];
    }
    for (std::size_t i = 0; i < s.walls.size(); ++i) s.walls.drhodt[i] = -lambda * s.walls.rho[i];
  }
  void derive(State<2>&) override {}
};

State<2> one_particle(const Vec<2>& r, const Vec<2>& v) {
  State<2> s;
  s.fluid.resize(1);
  s.walls.resize(1);
  s.fluid.r[0] = r;
  s.fluid.v[0] = v;
  s.fluid.rho[0] = s.walls.rho[0] = 1000.0;
  return s;
}

std::shared_ptr<Integrator<2>> make(const std::string& name) {
  BuildContext c;
  c.dimension = 2;
  const YAML::Node params = YAML::Load(name == "verlet" ? "{euler_every: 3}" : "{}");
  return std::any_cast<std::shared_ptr<Integrator<2>>>(
      builtin_registry().get("integrator", name).make(Params(params), c));
}

}  // namespace

TEST_CASE("every integrator: free fall is exact") {
  for (const auto& name : builtin_registry().names("integrator")) {
    CAPTURE(name);
    auto integ = make(name);
    Problem p;
    p.g = Vec<2>(0.5, -9.81);
    State<2> s = one_particle(Vec<2>(1.0, 2.0), Vec<2>(3.0, 4.0));
    const double dt = 1e-3;
    for (int k = 0; k < 1000; ++k, ++s.step) integ->step(s, dt, p);  // s.step: as the run loop counts
    const double t = 1.0;
    const Vec<2> r = Vec<2>(1.0, 2.0) + Vec<2>(3.0, 4.0) * t + 0.5 * p.g * t * t;
    const Vec<2> v = Vec<2>(3.0, 4.0) + p.g * t;
    CHECK((s.fluid.r[0] - r).norm() < 1e-11 * r.norm());
    CHECK((s.fluid.v[0] - v).norm() < 1e-11 * v.norm());
  }
}

TEST_CASE("every integrator: its order on a harmonic oscillator with a decaying density") {
  for (const auto& name : builtin_registry().names("integrator")) {
    CAPTURE(name);
    std::vector<double> dts, err_r, err_v, err_rho;
    for (const int n : {40, 80, 160, 320}) {
      auto integ = make(name);
      Problem p;
      p.omega2 = 4.0 * M_PI * M_PI;  // one period per second
      p.lambda = 0.7;
      State<2> s = one_particle(Vec<2>(1.0, 0.0), Vec<2>(0.0, 2.0 * M_PI));
      const double dt = 1.0 / n;
      for (int k = 0; k < n; ++k, ++s.step) integ->step(s, dt, p);
      dts.push_back(dt);
      err_r.push_back((s.fluid.r[0] - Vec<2>(1.0, 0.0)).norm());  // back where it started
      err_v.push_back((s.fluid.v[0] - Vec<2>(0.0, 2.0 * M_PI)).norm());
      err_rho.push_back(std::abs(s.walls.rho[0] / (1000.0 * std::exp(-0.7)) - 1.0) +
                        std::abs(s.fluid.rho[0] / (1000.0 * std::exp(-0.7)) - 1.0));
    }
    auto order = [&](const std::vector<double>& e) {
      return std::log(e.front() / e.back()) / std::log(dts.front() / dts.back());
    };
    MESSAGE(name, ": order in r ", order(err_r), ", v ", order(err_v), ", rho ", order(err_rho));
    const double expected = name == "verlet" ? 1.0 : 2.0;
    CHECK(std::abs(order(err_r) - expected) < 0.1);
    CHECK(std::abs(order(err_v) - expected) < 0.1);
    CHECK(std::abs(order(err_rho) - expected) < 0.1);
  }
}
