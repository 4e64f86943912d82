#include "tests/firmware/powerloss/appliance_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <thread>

namespace powerloss_test {

bool ApplianceProcess::start(const std::vector<std::string>& argv, const std::string& cwd) {
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) return false;
  pid_ = ::fork();
  if (pid_ < 0) return false;
  if (pid_ == 0) {
    ::dup2(p[1], 1);
    ::dup2(p[1], 2);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::setenv("RGBDMON_TRACE", "1", 1);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  ::close(p[1]);
  fd_ = p[0];
  lines_.clear();
  partial_.clear();
  return true;
}

void ApplianceProcess::take(const char* p, size_t n) {
  partial_.append(p, n);
  for (size_t nl; (nl = partial_.find('\n')) != std::string::npos;) {
    lines_.push_back(partial_.substr(0, nl));
    partial_.erase(0, nl + 1);
  }
}

bool ApplianceProcess::read_until(std::chrono::steady_clock::time_point deadline) {
  if (fd_ < 0) return false;
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd pf{fd_, POLLIN, 0};
    const int rc = ::poll(&pf, 1, int(std::max<long long>(0, left.count())));
    if (rc == 0) return true;  // deadline
    if (rc < 0) continue;
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return false;  // EOF: the process is gone
    take(buf, size_t(n));
    if (std::chrono::steady_clock::now() >= deadline) return true;
  }
}

void ApplianceProcess::drain() {
  if (fd_ < 0) return;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) != 0;)
    if (n > 0) take(buf, size_t(n));
    else if (errno != EINTR) break;
  if (!partial_.empty()) lines_.push_back(partial_ + " [cut]");
  partial_.clear();
  ::close(fd_);
  fd_ = -1;
}

void ApplianceProcess::kill_now() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  drain();
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

int ApplianceProcess::wait_exit(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (read_until(std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)))) {
    if (std::chrono::steady_clock::now() >= end) {
      kill_now();
      return -1;
    }
  }
  drain();
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string ApplianceProcess::output() const {
  std::string s;
  for (const auto& l : lines_) s += l + "\n";
  return s;
}

}  // namespace powerloss_test
