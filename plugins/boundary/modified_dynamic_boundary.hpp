#pragma once
// Modified dynamic boundary particles (mDBC), English et al. (2022), as DualSPHysics has
// it: wall particles stay in the pair loops like DBC's, but their density is not evolved
// by continuity. After every update, each wall particle a takes the density of its ghost
// node g = r_a + 2 s_a, the mirror image of a across the wall surface (s_a: the vector to
// the surface, State::wall_surface), extrapolated back along the normal:
//   [rho_g, grad rho_g] = M^-1 sum_b m_b [W_gb, grad_g W_gb],
//   M = sum_b V_b [[W_gb, (r_b - g)^T W_gb], [grad_g W_gb, grad_g W_gb (r_b - g)^T]]
//   (first-order corrected SPH, Liu & Liu 2006; V_b = m_b / rho_b; fluid b within the support of g),
//   rho_a = rho_g + (r_a - g) . grad rho_g.
// Where |det M| < min_determinant (few fluid neighbours) the ghost density is the Shepard
// sum sum_b m_b W_gb / sum_b V_b W_gb, with no gradient; with no fluid near the ghost,
// rho0. The wall density then sits on the fluid's own profile, so the pressure that holds
// the fluid off the wall acts at the wall surface: DBC's gap of about h closes.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/physics/slots.hpp"

namespace sph {

template <int D>
class ModifiedDynamicBoundary final : public BoundaryModel<D> {
 public:
  ModifiedDynamicBoundary(bool clamp, double min_determinant, bool no_slip)
      : clamp_(clamp), min_det_(min_determinant), no_slip_(no_slip) {}
  bool walls_evolve_density(const State<D>&) const override { return false; }
  bool uses_wall_geometry() const override { return true; }

  void after_update(State<D>& s, const Kernel<D>& kernel) const override {
    std::visit([&](const auto& k) { extrapolate(s, k); }, kernel);
  }

 private:
  template <class K>
  void extrapolate(State<D>& s, const K& k) const {
    using Mat1 = Eigen::Matrix<double, D + 1, D + 1>;
    using Vec1 = Eigen::Matrix<double, D + 1, 1>;
    const ParticleSet<D>& f = s.fluid;
    ParticleSet<D>& w = s.walls;
    const auto n = static_cast<long>(s.walls_owned());
    const double rho0 = s.rho0;
    const bool moving = s.has_wall_motion();
#pragma omp parallel for schedule(dynamic, 64)
    for (long a = 0; a < n; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const Vec<D> ra = w.r[ua];
      const Vec<D> g = ra + 2.0 * s.wall_surface(ua);
      Mat1 m = Mat1::Zero();
      Vec1 rhs = Vec1::Zero();
      Vec<D> vg = Vec<D>::Zero();  // sum_b V_b v_b W_gb
      s.for_fluid_near(g, [&](std::uint32_t b) {
        const Vec<D> rbg = f.r[b] - g;
        const double r2 = rbg.squaredNorm();
        if (r2 >= k.support2) return;
        const double r = std::sqrt(r2);
        const double wgt = k.w(r);
        const Vec<D> grad = -k.grad_factor(r) * rbg;  // grad_g W_gb = F (g - r_b)
        const double vol = f.m[b] / f.rho[b];
        Vec1 row;
        row[0] = wgt;
        row.template tail<D>() = grad;
        Vec1 col;
        col[0] = 1.0;
        col.template tail<D>() = rbg;
        m.noalias() += vol * row * col.transpose();
        rhs += f.m[b] * row;
        if (no_slip_) vg += (vol * wgt) * f.v[b];
      });
      double rho = rho0;
      if (m(0, 0) > 0) {
        if (std::abs(m.determinant()) >= min_det_) {
          const Vec1 sol = m.partialPivLu().solve(rhs);
          rho = sol[0] + (ra - g).dot(sol.template tail<D>());
        } else {
          rho = rhs[0] / m(0, 0);
        }
      }
      w.rho[ua] = clamp_ ? std::max(rho, rho0) : rho;
      // No slip: the wall particle moves opposite to the fluid at its ghost node (Shepard
      // mean), relative to the wall's own motion, so that the fluid's velocity at the wall
      // surface between them is the wall's: v_a = 2 v_wall - v_g.
      if (no_slip_) {
        const Vec<D> vw = moving ? s.wall_motion(ua) : Vec<D>::Zero();
        w.v[ua] = m(0, 0) > 0 ? Vec<D>(2.0 * vw - vg / m(0, 0)) : vw;
      }
    }
  }

  bool clamp_;
  double min_det_;
  bool no_slip_;
};

}  // namespace sph
