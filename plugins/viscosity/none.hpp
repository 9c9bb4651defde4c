#pragma once
// No viscosity at all (inviscid); the pair loop compiles the term away.
namespace sph {

struct NoViscosity {
  static constexpr const char* kName = "none";
  double pi(double, double, double, double) const { return 0.0; }  // (vr, mu, c_mean, 1/rho_mean)
};

}  // namespace sph
