#pragma once
// What a two-stage integrator keeps of the state at the start of a step (phi^n), and
// the update phi = phi^n + tau rate it applies to the fields in State::evolved.
#include <vector>

#include "core/sim/state.hpp"

namespace sph {

template <int D>
struct StepStart {
  VecArray<D> r, v;
  std::vector<double> rho, wall_rho;
  std::vector<std::vector<double>> evolved;  // State::evolved values

  void save(const State<D>& s, bool positions) {
    if (positions) copy(s.fluid.r, r);
    copy(s.fluid.v, v);
    copy(s.fluid.rho, rho);
    copy(s.walls.rho, wall_rho);
    evolved.resize(s.evolved.size());
    for (std::size_t k = 0; k < s.evolved.size(); ++k) copy(s.fluid.extra[s.evolved[k][0]], evolved[k]);
  }

  // A parallel copy (a step's copies are as large as a pass over the particles).
  template <class T>
  static void copy(const std::vector<T>& from, std::vector<T>& to) {
    to.resize(from.size());
    const auto n = static_cast<long>(from.size());
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) to[i] = from[i];
  }

  // value = start + tau rate for every field in State::evolved (e.g. the thermal energy).
  void advance_evolved(State<D>& s, double tau) const {
    const std::size_t n = s.fluid.size();
    for (std::size_t k = 0; k < s.evolved.size(); ++k) {
      std::vector<double>& value = s.fluid.extra[s.evolved[k][0]];
      const std::vector<double>& rate = s.fluid.extra[s.evolved[k][1]];
      for (std::size_t i = 0; i < n; ++i) value[i] = evolved[k][i] + tau * rate[i];
    }
  }
};

}  // namespace sph
