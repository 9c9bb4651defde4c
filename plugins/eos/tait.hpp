#pragma once
// Tait equation of state, SEED-SUMMARY (4.2):
//   P = B ((rho/rho0)^gamma - 1),  B = c0^2 rho0 / gamma,
//   c = c0 (rho/rho0)^((gamma-1)/2)  (the sound speed dP/drho).
// rho0 in kg/m^3, c0 in m/s, P in Pa. No pressure clamp: negative pressures are kept.
#include <cmath>
#include <vector>

#include "core/physics/slots.hpp"

namespace sph {

class TaitEos final : public EquationOfState {
 public:
  TaitEos(double rho0, double c0, double gamma) : rho0_(rho0), c0_(c0), gamma_(gamma), b_(c0 * c0 * rho0 / gamma) {}

  void apply(const std::vector<double>& rho, std::vector<double>& p, std::vector<double>& c) const override {
    const auto n = static_cast<long>(rho.size());
    const double inv_rho0 = 1.0 / rho0_, half_gm1 = 0.5 * (gamma_ - 1.0);
    if (gamma_ == 7.0) {  // the usual case: powers by multiplication, no pow()
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        const double x = rho[i] * inv_rho0, x3 = x * x * x;
        p[i] = b_ * (x3 * x3 * x - 1.0);
        c[i] = c0_ * x3;
      }
    } else {
#pragma omp parallel for schedule(static)
      for (long i = 0; i < n; ++i) {
        const double x = rho[i] * inv_rho0;
        p[i] = b_ * (std::pow(x, gamma_) - 1.0);
        c[i] = c0_ * std::pow(x, half_gm1);
      }
    }
  }
  double pressure(double rho) const override {
    return b_ * (std::pow(rho / rho0_, gamma_) - 1.0);
  }
  double density(double p) const override {
    return rho0_ * std::pow(1.0 + p / b_, 1.0 / gamma_);
  }
  double b() const {
    return b_;
  }

 private:
  double rho0_, c0_, gamma_, b_;
};

}  // namespace sph
