#include "core/sim/simulation_impl.hpp"

namespace sph {
template class Simulation<2>;
}  // namespace sph
