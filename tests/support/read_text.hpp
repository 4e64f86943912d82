#pragma once
// The whole content of a text file (empty when it cannot be read): for tests that look at
// logs, configuration files and reports.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rgbdmon_test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace rgbdmon_test
