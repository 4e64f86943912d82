#pragma once
// A per-test temporary directory (for the simulated devices' link paths), removed with
// its contents at the end of the test.
#include <stdlib.h>

#include <filesystem>
#include <string>

namespace rgbdmon_test {

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/rgbdmon-hal-XXXXXX";
    path_ = ::mkdtemp(tmpl) ? tmpl : "";
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  bool ok() const { return !path_.empty(); }

 private:
  std::string path_;
};

}  // namespace rgbdmon_test
