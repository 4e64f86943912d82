#pragma once
// The service manager's end of the sd_notify protocol for tests: a datagram socket bound
// to an abstract name ("@rgbdmon-notify-<pid>-<n>") or to a path in /tmp (a UNIX socket's
// path has at most 107 bytes: not in the build tree), what NOTIFY_SOCKET names.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace rgbdmon_test {

class NotifyListener {
 public:
  explicit NotifyListener(bool abstract_name) {
    static std::atomic<int> counter{0};
    const std::string id = std::to_string(::getpid()) + "-" + std::to_string(counter++);
    name_ = abstract_name ? "@rgbdmon-notify-" + id : "/tmp/rgbdmon-notify-" + id + ".sock";
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(addr.sun_path, name_.data(), name_.size());
    if (abstract_name) addr.sun_path[0] = '\0';
    else ::unlink(name_.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const socklen_t len = socklen_t(offsetof(sockaddr_un, sun_path) + name_.size() + (abstract_name ? 0 : 1));
    if (fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~NotifyListener() {
    collected();
    if (fd_ >= 0) ::close(fd_);
    if (name_[0] == '/') ::unlink(name_.c_str());
  }
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& name() const { return name_; }

  // Every datagram waiting now (after up to wait_ms for the first one).
  std::vector<std::string> drain(int wait_ms = 0) {
    std::vector<std::string> got;
    pollfd p{fd_, POLLIN, 0};
    if (fd_ < 0 || ::poll(&p, 1, wait_ms) <= 0) return got;
    char buf[4096];
    ssize_t r;
    while ((r = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT)) >= 0) got.emplace_back(buf, size_t(r));
    return got;
  }

  // A UNIX datagram queue holds about 10 messages, then the sender gets EAGAIN: systemd
  // reads them as they come, and so does collect() in a thread until collected().
  void collect() {
    done_ = false;
    reader_ = std::thread([this] {
      while (!done_)
        for (auto& m : drain(20)) messages_.push_back(std::move(m));
    });
  }
  std::vector<std::string> collected() {
    if (!reader_.joinable()) return messages_;
    done_ = true;
    reader_.join();
    for (auto& m : drain(0)) messages_.push_back(std::move(m));
    return messages_;
  }

 private:
  std::atomic<bool> done_{false};
  std::thread reader_;
  std::vector<std::string> messages_;
  std::string name_;
  int fd_ = -1;
};

}  // namespace rgbdmon_test
