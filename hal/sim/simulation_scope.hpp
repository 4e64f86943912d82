#pragma once
// SimulationScope marks code that exists only on the sim board and stands in for hardware:
// the simulated beam rendering and scanning an epoch, the simulated instrument, LVDT and
// GPIO chip serving their pseudo-terminals. Allocation counters report what it allocates
// as the simulation's figure, apart from the appliance's own code (which on a real board
// talks to real devices). See core/common/thread_scope.hpp.
#include "core/common/thread_scope.hpp"

namespace hal::sim {

using SimulationScope = core::ThreadScope<struct SimulationTag>;

}  // namespace hal::sim
