#include "firmware/console/version_text.hpp"

#include "core/common/strings.hpp"
#include "firmware/build_commit.hpp"
#include "firmware/version.hpp"

namespace firmware::console {

std::string version_text() { return core::strprintf("%s %s (%s)", kVersion, kCommit, kBuild); }

const char* build_commit() { return kCommit; }

}  // namespace firmware::console
