#include "hal/serial/sim/sim_serial_device.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

#include "hal/sim/simulation_scope.hpp"

namespace hal::serial::sim {

SimSerialDevice::~SimSerialDevice() { stop(); }

core::Status<DeviceError> SimSerialDevice::start() {
  if (auto s = power_on(); !s.ok()) return s;
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

void SimSerialDevice::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  power_off();
}

void SimSerialDevice::power_off() {
  std::lock_guard lock(mu_);
  if (!pty_.valid()) return;
  ::unlink(link_path_.c_str());
  pty_.close();
}

core::Status<DeviceError> SimSerialDevice::power_on() {
  auto p = Pty::open();
  if (!p.ok()) return p.error();
  if (auto s = p->link(link_path_); !s.ok()) return s;
  std::lock_guard lock(mu_);
  pty_ = std::move(p.value());
  return {};
}

bool SimSerialDevice::line_cflag(unsigned& cflag) const {
  std::lock_guard lock(mu_);
  termios t{};
  if (!pty_.valid() || ::tcgetattr(pty_.master_fd(), &t) != 0) return false;
  cflag = t.c_cflag;
  return true;
}

std::string SimSerialDevice::slave_path() const {
  std::lock_guard lock(mu_);
  return pty_.slave_path();
}

void SimSerialDevice::send(std::span<const uint8_t> bytes) {
  std::lock_guard lock(mu_);
  size_t off = 0;
  while (pty_.valid() && off < bytes.size()) {
    const ssize_t n = ::write(pty_.master_fd(), bytes.data() + off, bytes.size() - off);
    if (n > 0) {
      off += static_cast<size_t>(n);
    } else if (n < 0 && errno == EAGAIN) {
      pollfd pfd{pty_.master_fd(), POLLOUT, 0};
      ::poll(&pfd, 1, 10);
    } else {
      return;  // the driver side is gone; a real device would not notice either
    }
  }
}

void SimSerialDevice::send(std::string_view text) {
  send(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void SimSerialDevice::run() {
  const hal::sim::SimulationScope sim_scope;  // the device's thread
  uint8_t buf[256];
  while (running_) {
    int fd;
    {
      std::lock_guard lock(mu_);
      fd = pty_.valid() ? pty_.master_fd() : -1;
    }
    if (fd < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, 5) <= 0 || !(pfd.revents & POLLIN)) continue;
    ssize_t n;
    {
      std::lock_guard lock(mu_);
      if (!pty_.valid() || pty_.master_fd() != fd) continue;  // powered off meanwhile
      n = ::read(fd, buf, sizeof buf);
    }
    for (ssize_t i = 0; i < n; ++i) on_byte(buf[i]);
  }
}

}  // namespace hal::serial::sim
