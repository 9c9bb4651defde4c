#pragma once
// Density diffusion terms added to the continuity equation (4.4), the modern
// alternative to periodic density filters (DualSPHysics' default). Per fluid pair:
//   D_a = delta h c0 sum_b psi_ab . grad_a W_ab V_b,  V_b = m_b / rho_b,
//   Molteni & Colagrossi (2009):  psi_ab = 2 (rho_a - rho_b) r_ab / (r_ab^2 + eta^2)
//   Fourtakas et al. (2019):      psi_ab = 2 ((rho_a - rho_b) - (rho_a^H - rho_b^H)) r_ab / (r_ab^2 + eta^2)
// with r_ab = r_a - r_b, grad_a W_ab = F r_ab (F < 0), eta^2 = 0.01 h^2; so D_a grows
// where the neighbours are denser. Fourtakas subtracts the hydrostatic density
// difference, rho_b^H - rho_a^H = rho0 g (z_a - z_b) / c0^2 (the first-order form of
// Tait's; exact for Morris), so a hydrostatic column is not diffused. Applied between
// fluid particles only, as DualSPHysics does with dynamic boundaries. The sum
// sum_a V_a D_a vanishes pair by pair: mass is conserved. delta dimensionless (0.1).
// Antuono et al. (2010) delta-SPH:   psi_ab = 2 (rho_a - rho_b) r_ab / (r_ab^2 + eta^2)
//                                             - (<grad rho>_a^L + <grad rho>_b^L)
// with the renormalised density gradients of core/physics/kernel_correction.hpp (fluid
// neighbours, computed by a pre-pass of each right-hand side): for a linear density field
// the two parts cancel, so only the noise is diffused, hydrostatics included.
#include <cstdint>

#include <Eigen/Core>

namespace sph {

// term<D>(i, j, r_ab (three components, those beyond D zero), rho_a, rho_b, F,
// F r^2 / (r^2 + eta^2), V_b) -> contribution to drho_a/dt. Called inside the vectorised
// pair loop (core/physics/rhs.hpp): scalars in, scalar out, no branches.
struct NoDiffusion {
  static constexpr bool kActive = false, kGradient = false;
  template <int D>
  double term(std::uint32_t, std::uint32_t, double, double, double, double, double, double, double, double) const {
    return 0.0;
  }
};

struct MolteniDiffusion {
  static constexpr bool kActive = true, kGradient = false;
  double coef = 0;  // 2 delta h c0, m^2/s
  template <int D>
  double term(std::uint32_t, std::uint32_t, double, double, double, double rho_a, double rho_b, double, double f_r2,
              double vol_b) const {
    return coef * (rho_a - rho_b) * f_r2 * vol_b;
  }
};

struct FourtakasDiffusion {
  static constexpr bool kActive = true, kGradient = false;
  double coef = 0;        // 2 delta h c0, m^2/s
  double rho0_g_c02 = 0;  // rho0 g / c0^2, kg/m^4
  template <int D>
  double term(std::uint32_t, std::uint32_t, double dr0, double dr1, double dr2, double rho_a, double rho_b, double,
              double f_r2, double vol_b) const {
    // (rho_a - rho_b) - (rho_a^H - rho_b^H), rho_b^H - rho_a^H = rho0 g (z_a - z_b) / c0^2.
    const double dz = D == 1 ? dr0 : (D == 2 ? dr1 : dr2);
    return coef * ((rho_a - rho_b) + rho0_g_c02 * dz) * f_r2 * vol_b;
  }
};

struct AntuonoDiffusion {
  static constexpr bool kActive = true, kGradient = true;
  double coef = 0;                   // 2 delta h c0, m^2/s
  double min_rcond = 1e-3;           // L_a = I below this LDLT pivot ratio
  const double* gradient = nullptr;  // <grad rho>^L per fluid particle (D values), set by the pass
  template <int D>
  double term(std::uint32_t i, std::uint32_t j, double dr0, double dr1, double dr2, double rho_a, double rho_b,
              double F, double f_r2, double vol_b) const {
    const double* gi = gradient + D * i;
    const double* gj = gradient + D * j;
    double gsum_dr = (gi[0] + gj[0]) * dr0;
    if constexpr (D > 1) gsum_dr += (gi[1] + gj[1]) * dr1;
    if constexpr (D > 2) gsum_dr += (gi[2] + gj[2]) * dr2;
    return coef * vol_b * ((rho_a - rho_b) * f_r2 - 0.5 * F * gsum_dr);
  }
};

}  // namespace sph

#include <variant>

namespace sph {

// The density-diffusion slot, visited once per pair loop with the kernel and viscosity.
using DensityDiffusion = std::variant<NoDiffusion, MolteniDiffusion, FourtakasDiffusion, AntuonoDiffusion>;

}  // namespace sph
