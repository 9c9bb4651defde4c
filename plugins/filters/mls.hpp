#pragma once
// First-order moving-least-squares density filter, SEED-SUMMARY (5.6-5.11), after Dilts
// (1999) and Colagrossi & Landrini (2003). Every `every` steps, for each fluid particle a:
//   A_a = sum_b W_ab (m_b/rho_b) [1, d^T; d, d d^T],  d = (r_a - r_b)/h  (scaled by h so
//   A is O(1)), beta = A_a^-1 (1, 0, ..., 0)^T,
//   rho_a <- sum_b m_b (beta_0 + beta_1 . d) W_ab,
// summing over fluid neighbours, self included, as SPHysics does (the density of
// dynamic boundary particles is a wall-pressure device, not the fluid's density field);
// `include_walls` adds wall neighbours to the sums. A linear density field is
// reproduced exactly. Where A_a is ill-conditioned (too few neighbours, e.g. a droplet:
// smallest/largest LDLT pivot below `min_rcond`) the particle falls back to Shepard,
// rho_a <- sum_b m_b W_ab / sum_b (m_b/rho_b) W_ab, and the fallbacks are counted.
#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/physics/slots.hpp"

namespace sph {

template <int D>
class MlsFilter final : public DensityFilter<D> {
 public:
  MlsFilter(long every, double min_rcond, bool include_walls)
      : every_(every), min_rcond_(min_rcond), include_walls_(include_walls) {}
  long every() const override { return every_; }

  void apply(State<D>& s, const Kernel<D>& kernel) override {
    std::visit([&](const auto& k) { run(s, k); }, kernel);
  }

  std::string report() const override {
    return fmt::format("MLS filter: {} applications, {} particle updates, {} Shepard fallbacks", applications_,
                       updates_, fallbacks_);
  }
  long fallbacks() const { return fallbacks_; }

 private:
  template <class K>
  void run(State<D>& s, const K& k) {
    using Mat = Eigen::Matrix<double, D + 1, D + 1>;
    using Col = Eigen::Matrix<double, D + 1, 1>;
    ParticleSet<D>& f = s.fluid;
    const ParticleSet<D>& w = s.walls;
    // Own particles only (halo copies follow their sources); the neighbour lists of
    // the step hold every pair within the support at its end, self included.
    const auto n = static_cast<long>(s.fluid_owned());
    out_.resize(static_cast<std::size_t>(n));
    const double inv_h = 1.0 / k.h;
    long fallbacks = 0;
#pragma omp parallel for schedule(static) reduction(+ : fallbacks)
    for (long i = 0; i < n; ++i) {
      const Vec<D> ri = f.r[i];
      Mat A = Mat::Zero();
      double shep_num = 0, shep_den = 0;
      auto accumulate = [&](const ParticleSet<D>& set, const NeighbourList& list) {
        for (std::uint32_t q = list.begin(i), q_end = list.end(i); q < q_end; ++q) {
          const std::uint32_t j = list.at(i, q);
          const Vec<D> d = (ri - set.r[j]) * inv_h;
          const double r = d.norm() * k.h;
          if (r >= k.support) continue;
          const double W = k.w(r), vol = set.m[j] / set.rho[j];
          Col e;
          e << 1.0, d;
          A.noalias() += (W * vol) * (e * e.transpose());
          shep_num += set.m[j] * W;
          shep_den += vol * W;
        }
      };
      accumulate(f, s.fluid_fluid);
      if (include_walls_) accumulate(w, s.fluid_walls);
      const Eigen::LDLT<Mat> ldlt(A);
      const Col piv = ldlt.vectorD();  // pivots of A = P^T L D L^T P: ratio estimates conditioning
      if (ldlt.info() == Eigen::Success && piv.minCoeff() > min_rcond_ * piv.maxCoeff()) {
        const Col beta = ldlt.solve(Col::Unit(0));
        double rho = 0;
        auto correct = [&](const ParticleSet<D>& set, const NeighbourList& list) {
          for (std::uint32_t q = list.begin(i), q_end = list.end(i); q < q_end; ++q) {
            const std::uint32_t j = list.at(i, q);
            const Vec<D> d = (ri - set.r[j]) * inv_h;
            const double r = d.norm() * k.h;
            if (r >= k.support) continue;
            rho += set.m[j] * (beta(0) + beta.template tail<D>().dot(d)) * k.w(r);
          }
        };
        correct(f, s.fluid_fluid);
        if (include_walls_) correct(w, s.fluid_walls);
        out_[i] = rho;
      } else {
        out_[i] = shep_num / shep_den;  // self term keeps shep_den > 0
        ++fallbacks;
      }
    }
    for (long i = 0; i < n; ++i) f.rho[i] = out_[i];
    fallbacks_ += fallbacks;
    updates_ += n;
    ++applications_;
  }

  long every_;
  double min_rcond_;
  bool include_walls_;
  std::vector<double> out_;
  long applications_ = 0, updates_ = 0, fallbacks_ = 0;
};

}  // namespace sph
