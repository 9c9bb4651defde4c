#pragma once
// No density filter.
#include "core/physics/slots.hpp"

namespace sph {

template <int D>
class NoFilter final : public DensityFilter<D> {
 public:
  long every() const override { return 0; }
  void apply(State<D>&, const Kernel<D>&) override {}
};

}  // namespace sph
