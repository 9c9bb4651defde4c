#pragma once
// Particle shifting (slot `shifting`), applied after every step (Simulation::advance).
//
// `fickian`: Lind et al. (2012), J. Comput. Phys. 231:1499, eqs. 9-13, with the
// velocity-scaled diffusion coefficient of Skillen et al. (2013) in the form DualSPHysics
// uses (Mokos et al. 2017; DualSPHysics wiki 3.6). For every fluid particle a, with fluid
// and wall neighbours b, V_b = m_b / rho_b, grad_a W_ab = F(r) r_ab:
//   grad C_a  = sum_b (1 + R (W_ab / W(dp))^n) V_b grad_a W_ab     concentration gradient, 1/m
//               (R = 0.2, n = 4: Lind's tensile term, `tensile_term`; else the weight is 1)
//   div r_a   = -sum_b V_b r_ab . grad_a W_ab                      divergence of position (D in the bulk)
//   delta r_a = -A h |v_a| dt grad C_a                             (A = `coefficient`, dt the step just taken)
// Free surface (Lind's treatment): where div r_a < `free_surface_threshold` the particle
// is on the surface and is not shifted; a particle within the support of such a particle
// is near the surface and keeps only the part of delta r_a tangent to it,
// delta r_a - (delta r_a . n_a) n_a, n_a the direction of sum_s W_as V_s grad C_s over its
// free-surface neighbours s: the normal of the surface it is near. (Its own grad C cannot
// serve: delta r_a is parallel to it, so nothing would remain; and a near-surface particle's
// grad C is mostly its own disorder, not the surface's deficiency.)
// Walls (`walls`): `ignore` (default; DualSPHysics' mode 1, "ignore bound") does not shift
// a particle with a wall particle within the support; `full` (its mode 3) shifts every fluid
// particle, walls completing the support. Dynamic boundary walls hold the fluid about one
// spacing off, a gap that `full` closes by pushing particles toward the wall (measured on the
// coarse dam break: nearest bulk particle 0.14 dp from a wall with `full`, 0.35 dp without
// shifting; docs/physics.md).
// Bound: |delta r_a| <= min(`max_shift` dp, skin / 6), scaled down with its direction kept,
// so that a shift cannot break a run and the step's neighbour lists (support + skin; a
// particle moves at most a third of the skin in the step) still hold every pair within the
// support afterwards.
// Positions only: no field is corrected for the move (no first-order Taylor correction of v
// or rho). Gather loops: each particle writes only to itself, so results do not depend on
// the thread count. Units: A, the threshold dimensionless; max_shift a fraction of dp.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/physics/slots.hpp"

namespace sph {

// What a shifting plugin did, summed over its applications (particle-steps).
struct ShiftStats {
  long applications = 0;
  long shifted = 0;       // moved (bulk and near surface)
  long near_surface = 0;  // of those, tangential only
  long free_surface = 0;  // on the free surface: not moved
  long near_wall = 0;     // a wall particle within the support, walls: ignore: not moved
  long capped = 0;        // shift scaled down to the bound
  double max_shift = 0;   // largest |delta r|, m
};

template <int D>
class NoShifting final : public ParticleShifting<D> {
 public:
  bool active() const override { return false; }
  void apply(State<D>&, const Kernel<D>&, double) override {}
};

template <int D>
class FickianShifting final : public ParticleShifting<D> {
 public:
  static constexpr double kTensileR = 0.2;  // Lind et al. (2012): R = 0.2, n = 4
  // DualSPHysics' recommended free-surface thresholds of div r (ShiftTFS).
  static constexpr double kDefaultThreshold = D == 2 ? 1.5 : 2.75;

  // threshold <= 0: kDefaultThreshold.
  FickianShifting(double coefficient, double threshold, bool tensile, double max_shift, double dp, bool ignore_walls)
      : a_(coefficient),
        threshold_(threshold > 0 ? threshold : kDefaultThreshold),
        tensile_(tensile),
        ignore_walls_(ignore_walls),
        max_shift_(max_shift * dp),
        dp_(dp) {}

  bool active() const override { return true; }
  double threshold() const { return threshold_; }
  const ShiftStats& stats() const { return stats_; }
  // Of the last application, per fluid particle (indexed like s.fluid then): the
  // concentration gradient, 1/m, and the divergence of position.
  const VecArray<D>& grad_c() const { return grad_; }
  const std::vector<double>& div_r() const { return div_; }

  void apply(State<D>& s, const Kernel<D>& kernel, double dt) override {
    std::visit(
        [&](const auto& k) {
          if (tensile_)
            run<true>(s, k, dt);
          else
            run<false>(s, k, dt);
        },
        kernel);
  }

  std::string report() const override {
    const double n = static_cast<double>(std::max(stats_.applications, 1L));
    return fmt::format(
        "fickian: per step on average {:.1f} particles shifted ({:.1f} of them near the free surface, tangentially), "
        "{:.1f} on the free surface and {:.1f} near walls not shifted, {:.2f} capped; largest shift {:.3g} m ({:.3g} "
        "dp)",
        static_cast<double>(stats_.shifted) / n, static_cast<double>(stats_.near_surface) / n,
        static_cast<double>(stats_.free_surface) / n, static_cast<double>(stats_.near_wall) / n,
        static_cast<double>(stats_.capped) / n, stats_.max_shift, stats_.max_shift / dp_);
  }

 private:
  template <bool kTensile, class K>
  void run(State<D>& s, const K& k, double dt) {
    ParticleSet<D>& f = s.fluid;
    const ParticleSet<D>& w = s.walls;
    const auto n = static_cast<long>(s.fluid_owned());  // halo copies follow their sources
    const double support2 = k.support2;
    const double inv_wdp = kTensile ? 1.0 / k.w(dp_) : 0.0;
    grad_.assign(f.size(), Vec<D>::Zero());
    div_.assign(f.size(), 0.0);
    wall_near_.assign(static_cast<std::size_t>(n), 0);
    delta_.assign(static_cast<std::size_t>(n), Vec<D>::Zero());

    // Pass 1: grad C_a and div r_a.
#pragma omp parallel for schedule(dynamic, 128)
    for (long i = 0; i < n; ++i) {
      const Vec<D> ri = f.r[i];
      Vec<D> g = Vec<D>::Zero();
      double div = 0;
      bool wall_near = false;
      auto add = [&](const ParticleSet<D>& set, const NeighbourList& list, bool walls) {
        for (std::uint32_t q = list.begin(i), e = list.end(i); q < e; ++q) {
          const std::uint32_t j = list.at(i, q);
          const Vec<D> dr = ri - set.r[j];
          const double r2 = dr.squaredNorm();
          if (r2 >= support2 || r2 == 0.0) continue;
          wall_near = wall_near || walls;
          const double r = std::sqrt(r2);
          const double vf = set.m[j] / set.rho[j] * k.grad_factor(r);  // V_b F
          double weight = 1.0;
          if constexpr (kTensile) {
            const double fw = k.w(r) * inv_wdp;
            weight += kTensileR * (fw * fw) * (fw * fw);
          }
          g += (weight * vf) * dr;
          div -= vf * r2;
        }
      };
      add(f, s.fluid_fluid, false);
      add(w, s.fluid_walls, true);
      grad_[i] = g;
      div_[i] = div;
      wall_near_[i] = wall_near ? 1 : 0;
    }
    fill_fluid_halo(grad_, s);
    fill_fluid_halo(div_, s);

    // Pass 2: the shift, with the free-surface treatment and the bound.
    const double bound = std::min(max_shift_, s.skin / 6.0);
    const double factor = -a_ * k.h * dt;
    long shifted = 0, near = 0, surface = 0, walled = 0, capped = 0;
    double largest = 0;
#pragma omp parallel for schedule(dynamic, 128) reduction(+ : shifted, near, surface, walled, capped) \
    reduction(max : largest)
    for (long i = 0; i < n; ++i) {
      if (div_[i] < threshold_) {
        ++surface;
        continue;
      }
      if (ignore_walls_ && wall_near_[i]) {
        ++walled;
        continue;
      }
      const Vec<D> ri = f.r[i];
      Vec<D> normal = Vec<D>::Zero();
      bool near_surface = false;
      const NeighbourList& list = s.fluid_fluid;
      for (std::uint32_t q = list.begin(i), e = list.end(i); q < e; ++q) {
        const std::uint32_t j = list.at(i, q);
        const double r2 = (ri - f.r[j]).squaredNorm();
        if (r2 >= support2 || r2 == 0.0) continue;
        if (div_[j] >= threshold_) continue;
        near_surface = true;
        normal += (f.m[j] / f.rho[j] * k.w(std::sqrt(r2))) * grad_[j];
      }
      Vec<D> d = (factor * f.v[i].norm()) * grad_[i];
      if (near_surface) {
        const double nn = normal.norm();
        if (!(nn > 0)) {  // the surface neighbours' gradients cancel: no normal, treated as surface
          ++surface;
          continue;
        }
        normal /= nn;
        d -= d.dot(normal) * normal;
        ++near;
      }
      const double len = d.norm();
      if (len > bound) {
        d *= bound / len;
        ++capped;
      }
      largest = std::max(largest, std::min(len, bound));
      delta_[i] = d;
      ++shifted;
    }
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) f.r[i] += delta_[i];

    ++stats_.applications;
    stats_.shifted += shifted;
    stats_.near_surface += near;
    stats_.free_surface += surface;
    stats_.near_wall += walled;
    stats_.capped += capped;
    stats_.max_shift = std::max(stats_.max_shift, largest);
  }

  double a_, threshold_;
  bool tensile_, ignore_walls_;
  double max_shift_, dp_;  // m
  VecArray<D> grad_;
  std::vector<double> div_;
  std::vector<char> wall_near_;
  VecArray<D> delta_;
  ShiftStats stats_;
};

}  // namespace sph
