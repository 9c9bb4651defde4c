#pragma once
// The kernel slot: a closed set of kernel types, visited once per pair loop so that the
// loop body is specialised (inlined W and grad W, no dispatch per pair). A new kernel
// is a new header plus one line in this variant and one registration.
// w(r) and grad_factor(r) must be branch-free (max() and selects of computed values, no
// early return): the pair loops vectorise across neighbours only then (GCC 12 gives up
// on a loop whose inlined callee returns early). The Gaussian's exp() stays scalar.
#include <variant>

#include "plugins/kernels/cubic_spline.hpp"
#include "plugins/kernels/gaussian.hpp"
#include "plugins/kernels/quadratic.hpp"
#include "plugins/kernels/wendland_quintic.hpp"

namespace sph {

template <int D>
using Kernel = std::variant<WendlandQuintic<D>, CubicSplineKernel<D>, QuadraticKernel<D>, GaussianKernel<D>>;

// Support radius (m) of whichever kernel is held.
template <int D>
double kernel_support(const Kernel<D>& k) {
  return std::visit([](const auto& kk) { return kk.support; }, k);
}

}  // namespace sph
