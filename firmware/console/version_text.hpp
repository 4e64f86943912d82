#pragma once
// The version of `rgbdmon --version` (after the program's name) and of the console's
// `status`: "0.1.0 3594035-dirty (RelWithDebInfo, GNU 12.2.0, x86_64)": the project's version, the
// commit it was built from (cmake/BuildCommit.cmake: short hash, "-dirty", or "unknown"
// without git) and how it was built. Only version_text.cpp sees the generated commit, so
// a new commit recompiles that one file.
#include <string>

namespace firmware::console {

std::string version_text();
// The commit alone ("3594035", "3594035-dirty", "unknown").
const char* build_commit();

}  // namespace firmware::console
