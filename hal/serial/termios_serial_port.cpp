#include "hal/serial/termios_serial_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "hal/serial/pty_parity.hpp"

namespace hal::serial {

namespace {

speed_t baud_constant(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return 0;
  }
}

bool is_hangup(int err) { return err == EIO || err == ENXIO || err == ENODEV || err == EBADF; }

}  // namespace

TermiosSerialPort::TermiosSerialPort(SerialConfig config, clock::Clock& clock)
    : config_(std::move(config)), clock_(clock) {}

TermiosSerialPort::~TermiosSerialPort() { close(); }

core::Status<DeviceError> TermiosSerialPort::open() {
  want_open_ = true;
  if (fd_ >= 0) return {};
  const speed_t speed = baud_constant(config_.baud);
  if (speed == 0 || config_.data_bits < 5 || config_.data_bits > 8 || config_.stop_bits < 1 || config_.stop_bits > 2)
    return core::fail(DeviceError::BadConfig, config_.path + ": unsupported line settings (baud " +
                                                  std::to_string(config_.baud) + ")");
  const int fd = ::open(config_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    return core::fail(device::device_error_from_errno(err), config_.path + ": cannot open: " + std::strerror(err));
  }
  termios t{};
  if (::tcgetattr(fd, &t) != 0) {
    const int err = errno;
    ::close(fd);
    return core::fail(device::device_error_from_errno(err), config_.path + ": not a terminal: " + std::strerror(err));
  }
  ::cfmakeraw(&t);
  t.c_cflag &= ~tcflag_t(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag |= config_.data_bits == 5 ? CS5 : config_.data_bits == 6 ? CS6 : config_.data_bits == 7 ? CS7 : CS8;
  if (config_.parity != Parity::None) {
    t.c_cflag |= PARENB | (config_.parity == Parity::Odd ? PARODD : 0);
    // A character with a parity error reads as 0x00 (no IGNPAR, no PARMRK): the frame's
    // CRC then fails and the driver above retries, instead of a byte silently missing.
    t.c_iflag |= INPCK;
  }
  if (config_.stop_bits == 2) t.c_cflag |= CSTOPB;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0 && !(errno == EINVAL && parity_dropped_by_pty(fd, config_.parity))) {
    const int err = errno;
    ::close(fd);
    return core::fail(DeviceError::BadConfig, config_.path + ": cannot set raw mode: " + std::strerror(err));
  }
  fd_ = fd;
  if (was_lost_) ++reconnects_;
  was_lost_ = false;
  backoff_ = clock::Duration(0);
  return {};
}

void TermiosSerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  want_open_ = false;
}

core::Status<DeviceError> TermiosSerialPort::reopen() {
  close();
  return open();
}

int TermiosSerialPort::remaining_ms(clock::TimePoint deadline) const {
  const auto left = std::chrono::duration_cast<Millis>(deadline - clock_.now()).count();
  return int(std::clamp<long long>(left, 0, 1 << 30));
}

void TermiosSerialPort::hang_up() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  was_lost_ = true;
  backoff_ = config_.reopen_backoff_min;
  next_attempt_ = clock_.now() + backoff_;
}

core::Error<DeviceError> TermiosSerialPort::lost(int err, const char* what) {
  hang_up();
  return core::fail(DeviceError::Disconnected,
                    config_.path + ": " + what + ": " + (err ? std::strerror(err) : "hang-up"));
}

// Reopens a lost port, retrying with backoff until the deadline.
core::Status<DeviceError> TermiosSerialPort::ensure_open(clock::TimePoint deadline) {
  if (fd_ >= 0) return {};
  if (!want_open_ && !was_lost_) return core::fail(DeviceError::Closed, config_.path + ": port is not open");
  for (;;) {
    // Every call tries at least once, at the latest at its deadline, however long the
    // backoff has grown: a device that came back is found by the first call after it did.
    const auto at = std::min(next_attempt_, deadline);
    if (clock_.now() < at) clock_.sleep_for(at - clock_.now());
    auto st = open();
    if (st) return st;
    const auto max = clock::Duration(config_.reopen_backoff_max);
    backoff_ = std::min(max, std::max(clock::Duration(config_.reopen_backoff_min), backoff_ * 2));
    next_attempt_ = clock_.now() + backoff_;
    if (next_attempt_ > deadline) return core::fail(DeviceError::Disconnected, st.message() + " (reopening)");
  }
}

core::Status<DeviceError> TermiosSerialPort::write_all(std::span<const uint8_t> data, Millis timeout) {
  const auto deadline = clock_.now() + timeout;
  if (auto st = ensure_open(deadline); !st) return st;
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += size_t(n);
      continue;
    }
    const int err = errno;
    if (n < 0 && err != EAGAIN && err != EINTR) return is_hangup(err) ? lost(err, "write") : core::fail(device::device_error_from_errno(err), config_.path + ": write: " + std::strerror(err));
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, remaining_ms(deadline));
    if (r == 0) return core::fail(DeviceError::Timeout, config_.path + ": write timed out");
    if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) return lost(0, "write");
  }
  return {};
}

core::Result<size_t, DeviceError> TermiosSerialPort::read(std::span<uint8_t> buf, Millis timeout) {
  const auto deadline = clock_.now() + timeout;
  if (auto st = ensure_open(deadline); !st) return st.error();
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, remaining_ms(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) return core::fail(DeviceError::Timeout, config_.path + ": no reply within " + std::to_string(timeout.count()) + " ms");
    if (r > 0 && (p.revents & POLLIN)) {
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      if (n > 0) return size_t(n);
      const int err = n == 0 ? EIO : errno;
      if (err == EAGAIN || err == EINTR) continue;
      if (is_hangup(err)) return lost(err, "read");
      return core::fail(device::device_error_from_errno(err), config_.path + ": read: " + std::strerror(err));
    }
    return lost(0, "read");  // POLLHUP / POLLERR without data
  }
}

bool TermiosSerialPort::replaced() const {
  struct stat named {}, held {};
  return ::stat(config_.path.c_str(), &named) == 0 && ::fstat(fd_, &held) == 0 && named.st_rdev != held.st_rdev;
}

core::Status<DeviceError> TermiosSerialPort::flush_input() {
  if (fd_ < 0) return {};
  pollfd p{fd_, 0, 0};
  const bool hung = (::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) || replaced();
  if (!hung && ::tcflush(fd_, TCIFLUSH) == 0) return {};
  // The device went away (e.g. power-cycled onto a new pty): reopen at once if it is back
  // (the message is built only when it is not: this happens after every power cycle).
  const int err = hung ? 0 : errno;
  hang_up();
  if (open()) return {};
  return lost(err, "flush");
}

}  // namespace hal::serial
