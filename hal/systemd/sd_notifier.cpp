#include "hal/systemd/sd_notifier.hpp"

#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "core/common/strings.hpp"

namespace hal::systemd {

using core::fail;
using core::strprintf;

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

core::Status<DeviceError> SdNotifier::open_from_environment() {
  const char* sock = std::getenv("NOTIFY_SOCKET");
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  std::uint64_t wd = 0;
  if (usec && *usec) {
    char* end = nullptr;
    errno = 0;
    wd = std::strtoull(usec, &end, 10);
    if (errno != 0 || *end != '\0')
      return fail(DeviceError::BadConfig, strprintf("WATCHDOG_USEC='%s': not a number of microseconds", usec));
  }
  if (pid && *pid && std::strtoll(pid, nullptr, 10) != ::getpid()) wd = 0;  // meant for another process
  return open(sock ? sock : "", wd);
}

core::Status<DeviceError> SdNotifier::open(std::string socket, std::uint64_t watchdog_usec) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  socket_ = std::move(socket);
  watchdog_usec_ = watchdog_usec;
  if (socket_.empty()) return {};
  sockaddr_un addr{};
  if (socket_.size() >= sizeof addr.sun_path || (socket_[0] != '/' && socket_[0] != '@'))
    return fail(DeviceError::BadConfig, strprintf("NOTIFY_SOCKET=%s: not an absolute path or @abstract name of at "
                                                  "most %zu bytes", socket_.c_str(), sizeof addr.sun_path - 1));
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return fail(device::device_error_from_errno(errno), strprintf("NOTIFY_SOCKET=%s: socket: %s",
                                                                           socket_.c_str(), std::strerror(errno)));
  // A full queue (systemd busy) waits at most this long, then the message is an error.
  const timeval limit{kSendTimeoutMs / 1000, (kSendTimeoutMs % 1000) * 1000};
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
  return {};
}

core::Status<DeviceError> SdNotifier::send(std::string_view message) {
  if (fd_ < 0) return {};
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_.data(), socket_.size());
  if (socket_[0] == '@') addr.sun_path[0] = '\0';  // abstract: no terminating NUL counts
  const socklen_t len = socklen_t(offsetof(sockaddr_un, sun_path) + socket_.size() + (socket_[0] == '@' ? 0 : 1));
  const size_t n = message.size() < kMaxMessage ? message.size() : kMaxMessage;
  ssize_t w;
  do w = ::sendto(fd_, message.data(), n, MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&addr), len);
  while (w < 0 && errno == EINTR);
  if (w < 0)
    return fail(device::device_error_from_errno(errno),
                strprintf("NOTIFY_SOCKET=%s: %s", socket_.c_str(), std::strerror(errno)));
  ++sent_;
  return {};
}

core::Status<DeviceError> SdNotifier::ready() { return send("READY=1"); }

core::Status<DeviceError> SdNotifier::status(std::string_view text) {
  char buf[kMaxMessage];
  static constexpr char kKey[] = "STATUS=";
  size_t n = sizeof kKey - 1;
  std::memcpy(buf, kKey, n);
  for (char c : text) {  // one line: systemd reads a newline as the next assignment
    if (n == sizeof buf) break;
    buf[n++] = c == '\n' || c == '\r' ? ' ' : c;
  }
  return send(std::string_view(buf, n));
}

core::Status<DeviceError> SdNotifier::start(std::chrono::seconds) { return {}; }

core::Status<DeviceError> SdNotifier::kick() { return watchdog_enabled() ? send("WATCHDOG=1") : core::Status<DeviceError>{}; }

core::Status<DeviceError> SdNotifier::stop() { return send("STOPPING=1"); }

std::chrono::seconds SdNotifier::timeout() const {
  return std::chrono::seconds(watchdog_enabled() ? std::max<std::uint64_t>(watchdog_usec_ / 1000000, 1) : 0);
}

}  // namespace hal::systemd
