#include "core/sim/simulation_impl.hpp"

namespace sph {
template class Simulation<3>;
}  // namespace sph
