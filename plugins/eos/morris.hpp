#pragma once
// Morris et al. (1997) linear equation of state, SPHysics' third option:
//   P = c0^2 (rho - rho0),  c = c0.
// rho0 in kg/m^3, c0 in m/s, P in Pa. No clamp: negative pressures are kept.
#include <vector>

#include "core/physics/slots.hpp"

namespace sph {

class MorrisEos final : public EquationOfState {
 public:
  MorrisEos(double rho0, double c0) : rho0_(rho0), c0_(c0), c02_(c0 * c0) {}
  void apply(const std::vector<double>& rho, std::vector<double>& p, std::vector<double>& c) const override {
    const auto n = static_cast<long>(rho.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {
      p[i] = c02_ * (rho[i] - rho0_);
      c[i] = c0_;
    }
  }
  double pressure(double rho) const override {
    return c02_ * (rho - rho0_);
  }
  double density(double p) const override {
    return rho0_ + p / c02_;
  }

 private:
  double rho0_, c0_, c02_;
};

}  // namespace sph
