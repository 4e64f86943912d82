#include "hal/serial/libserialport_port.hpp"

#include <libserialport.h>
#include <limits.h>
#include <poll.h>
#include <stdlib.h>

#include <algorithm>
#include <cerrno>

#include "core/common/strings.hpp"
#include "hal/serial/pty_parity.hpp"

namespace hal::serial {

using core::fail;
using core::strprintf;
using device::DeviceError;

LibSerialPort::LibSerialPort(SerialConfig config, clock::Clock& clock) : config_(std::move(config)), clock_(clock) {}

LibSerialPort::~LibSerialPort() { close(); }

core::Error<DeviceError> LibSerialPort::sp_error(int r, const char* what) const {
  switch (r) {
    case SP_ERR_FAIL: return device::errno_error(sp_last_error_code(), config_.path, what);
    case SP_ERR_ARG: return fail(DeviceError::BadConfig, strprintf("%s: %s: invalid argument", config_.path.c_str(), what));
    case SP_ERR_SUPP: return fail(DeviceError::BadConfig, strprintf("%s: %s: not supported", config_.path.c_str(), what));
    default: return fail(DeviceError::Io, strprintf("%s: %s: libserialport error %d", config_.path.c_str(), what, r));
  }
}

core::Status<DeviceError> LibSerialPort::open() {
  want_open_ = true;
  if (port_) return {};
  // libserialport identifies ports by their /dev name (it looks them up in sysfs), so
  // symlinks such as /dev/serial/by-id/... are resolved first.
  char real[PATH_MAX];
  if (!::realpath(config_.path.c_str(), real)) return device::errno_error(errno, config_.path, "open");
  sp_port* p = nullptr;
  int r = sp_get_port_by_name(real, &p);
  if (r != SP_OK) return sp_error(r, "lookup");
  r = sp_open(p, SP_MODE_READ_WRITE);
  if (r != SP_OK) {
    auto e = sp_error(r, "open");
    sp_free_port(p);
    return e;
  }
  const sp_parity parity = config_.parity == Parity::Odd    ? SP_PARITY_ODD
                           : config_.parity == Parity::Even ? SP_PARITY_EVEN
                                                            : SP_PARITY_NONE;
  // One setting after the other, each checked at once: errno belongs to the call that
  // failed (sp_last_error_code() reads errno). Parity last: every sp_set_* writes back the
  // whole configuration it reads, and on a pty that reads as no parity (below).
  const auto failed = [&](int code, const char* what) {
    auto e = sp_error(code, what);
    sp_close(p);
    sp_free_port(p);
    return e;
  };
  if (r = sp_set_baudrate(p, config_.baud); r != SP_OK) return failed(r, "set baud rate");
  if (r = sp_set_bits(p, config_.data_bits); r != SP_OK) return failed(r, "set data bits");
  if (r = sp_set_stopbits(p, config_.stop_bits); r != SP_OK) return failed(r, "set stop bits");
  if (r = sp_set_flowcontrol(p, SP_FLOWCONTROL_NONE); r != SP_OK) return failed(r, "set flow control");
  if (r = sp_set_parity(p, parity); r != SP_OK) {
    // glibc's tcsetattr() says EINVAL when a pty drops PARENB (hal/serial/pty_parity.hpp).
    int fd = -1;
    const bool pty = r == SP_ERR_FAIL && sp_last_error_code() == EINVAL && sp_get_port_handle(p, &fd) == SP_OK &&
                     parity_dropped_by_pty(fd, config_.parity);
    if (!pty) return failed(r, "set parity");
  }
  port_ = p;
  backoff_ = clock::Duration(0);
  if (was_lost_) {
    ++reconnects_;
    was_lost_ = false;
  }
  return {};
}

void LibSerialPort::close() {
  want_open_ = false;
  if (!port_) return;
  sp_close(port_);
  sp_free_port(port_);
  port_ = nullptr;
}

core::Status<DeviceError> LibSerialPort::reopen() {
  close();
  return open();
}

core::Error<DeviceError> LibSerialPort::lost(int r, const char* what) {
  auto e = r == SP_OK ? fail(DeviceError::Disconnected, strprintf("%s: %s: device hung up", config_.path.c_str(), what))
                      : sp_error(r, what);
  close();
  want_open_ = true;
  was_lost_ = true;
  backoff_ = clock::Duration(0);
  next_attempt_ = clock_.now();
  return e;
}

unsigned LibSerialPort::remaining_ms(clock::TimePoint deadline) const {
  const auto left = std::chrono::duration_cast<Millis>(deadline - clock_.now()).count();
  return static_cast<unsigned>(std::max<long long>(left, 1));  // 0 would mean "no timeout"
}

bool LibSerialPort::hung_up() const {
  int fd = -1;  // on Unix the handle is the file descriptor
  if (!port_ || sp_get_port_handle(port_, &fd) != SP_OK) return false;
  pollfd pfd{fd, POLLIN, 0};
  return ::poll(&pfd, 1, 0) > 0 && (pfd.revents & (POLLHUP | POLLERR | POLLNVAL));
}

core::Status<DeviceError> LibSerialPort::ensure_open(clock::TimePoint deadline) {
  if (port_) return {};
  if (!want_open_) return fail(DeviceError::Closed, strprintf("%s: port is not open", config_.path.c_str()));
  core::Status<DeviceError> last = fail(DeviceError::Disconnected, strprintf("%s: disconnected", config_.path.c_str()));
  for (;;) {
    // Every call tries at least once, at the latest at its deadline, however long the
    // backoff has grown: a device that came back is found by the first call after it did.
    const auto at = std::min(next_attempt_, deadline);
    if (clock_.now() < at) clock_.sleep_for(at - clock_.now());
    const auto now = clock_.now();
    last = open();
    if (last.ok()) return last;
    const clock::Duration lo = config_.reopen_backoff_min, hi = config_.reopen_backoff_max;
    backoff_ = std::clamp<clock::Duration>(backoff_ * 2, lo, hi);
    next_attempt_ = now + backoff_;
    want_open_ = true;
    if (next_attempt_ >= deadline) break;
  }
  return fail(last.code(), last.message() + " (reopen failed, retrying with backoff)");
}

core::Status<DeviceError> LibSerialPort::write_all(std::span<const uint8_t> data, Millis timeout) {
  const auto deadline = clock_.now() + timeout;
  if (auto s = ensure_open(deadline); !s.ok()) return s;
  const int r = sp_blocking_write(port_, data.data(), data.size(), remaining_ms(deadline));
  if (r < 0) return lost(r, "write");
  if (static_cast<size_t>(r) < data.size()) {
    if (hung_up()) return lost(SP_OK, "write");
    return fail(DeviceError::Timeout, strprintf("%s: write: %d of %zu bytes sent in %lld ms", config_.path.c_str(), r,
                                                data.size(), static_cast<long long>(timeout.count())));
  }
  return {};
}

core::Result<size_t, DeviceError> LibSerialPort::read(std::span<uint8_t> buf, Millis timeout) {
  const auto deadline = clock_.now() + timeout;
  if (auto s = ensure_open(deadline); !s.ok()) return s.error();
  const int r = sp_blocking_read_next(port_, buf.data(), buf.size(), remaining_ms(deadline));
  if (r < 0) return lost(r, "read");
  if (r == 0) {
    if (hung_up()) return lost(SP_OK, "read");
    return fail(DeviceError::Timeout, strprintf("%s: no data within %lld ms", config_.path.c_str(),
                                                static_cast<long long>(timeout.count())));
  }
  return static_cast<size_t>(r);
}

core::Status<DeviceError> LibSerialPort::flush_input() {
  if (!port_) return {};
  const int r = sp_flush(port_, SP_BUF_INPUT);
  if (r != SP_OK) return lost(r, "flush");
  return {};
}

}  // namespace hal::serial
