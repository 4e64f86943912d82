#pragma once
// The appliance (`rgbdmon run ...`) as a child process for the power-loss trials: started
// with RGBDMON_TRACE=1 in a working directory, its stdout and stderr merged into one pipe
// read line by line (the trace marks "rgbdmon trace: <step>" and "committed <id>"), and
// killed with SIGKILL at a chosen moment, as a power cut would stop it.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace powerloss_test {

class ApplianceProcess {
 public:
  ~ApplianceProcess() { kill_now(); }
  bool start(const std::vector<std::string>& argv, const std::string& cwd);
  // Reads what is there until `deadline`; false when the process closed its output (exited).
  // Complete lines are appended to lines().
  bool read_until(std::chrono::steady_clock::time_point deadline);
  // SIGKILL (if still running), then the rest of its output, then waits for it.
  void kill_now();
  // Waits for a normal exit (up to timeout); the exit status, or -1 on timeout (then killed).
  int wait_exit(std::chrono::milliseconds timeout);
  const std::vector<std::string>& lines() const { return lines_; }
  std::string output() const;

 private:
  void drain();  // reads to EOF
  void take(const char* p, size_t n);

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string partial_;
  std::vector<std::string> lines_;
};

}  // namespace powerloss_test
