// Compiled with -U_FILE_OFFSET_BITS -U_TIME_BITS (tests/arm/CMakeLists.txt): the sizes as a
// library built without them sees the types.
#include "tests/arm/abi_sizes.hpp"

namespace rgbdmon_test {

AbiSizes abi_sizes_plain() { return measure_abi_sizes(); }

}  // namespace rgbdmon_test
