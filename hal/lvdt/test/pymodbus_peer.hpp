#pragma once
// Starts hal/lvdt/test/pymodbus_peer.py (an independent Modbus RTU slave on a pty,
// published at `link`) and stops it when it goes out of scope. started() is false when
// python3-pymodbus is missing (skip_reason() says so) or the peer did not come up.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

namespace rgbdmon_test {

class PymodbusPeer {
 public:
  static bool available() {
    return std::system("/usr/bin/python3 -c 'import pymodbus, serial_asyncio' >/dev/null 2>&1") == 0;
  }
  static const char* skip_reason() {
    return "python3-pymodbus / python3-serial-asyncio not installed (scripts/setup installs them)";
  }

  PymodbusPeer(const std::string& link, const std::string& slave, const std::string& value,
               const std::string& framing = "8N1") {
    const std::string script = std::string(RGBDMON_SOURCE_DIR) + "/hal/lvdt/test/pymodbus_peer.py";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::execl("/usr/bin/python3", "python3", script.c_str(), link.c_str(), slave.c_str(), value.c_str(),
              framing.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    for (int i = 0; pid_ > 0 && i < 100 && !std::filesystem::exists(link); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    started_ = pid_ > 0 && std::filesystem::exists(link);
  }
  ~PymodbusPeer() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  PymodbusPeer(const PymodbusPeer&) = delete;
  PymodbusPeer& operator=(const PymodbusPeer&) = delete;
  bool started() const { return started_; }

 private:
  pid_t pid_ = -1;
  bool started_ = false;
};

}  // namespace rgbdmon_test
