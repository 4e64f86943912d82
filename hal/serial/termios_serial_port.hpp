#pragma once
// TermiosSerialPort: SerialPort on plain POSIX termios (open, raw mode, poll() timeouts).
// Chosen on the sim board, where the devices are pseudo-terminals: Debian's libserialport
// 0.1.1 looks ports up in /sys/class/tty and cannot open a pty (see libserialport_port.hpp).
// It is a real Linux driver and works on any tty (a UART, a USB CDC adapter) as well.
// The path may be a symlink; it is resolved at every (re)open. A hang-up (POLLHUP, EIO,
// ENXIO) closes the port; the next call reopens it with exponential backoff
// (SerialConfig::reopen_backoff_min..max) within that call's timeout, trying at least once
// (at the latest at its deadline) however long the backoff has grown. flush_input() (the
// start of every exchange) also reopens when the path has come to name another device.
// flush_input() builds no error message unless the reopen fails: a power cycle of the
// instrument between two exchanges costs no heap allocation.
#include "hal/clock/clock.hpp"
#include "hal/serial/serial_port.hpp"

namespace hal::serial {

class TermiosSerialPort final : public SerialPort {
 public:
  TermiosSerialPort(SerialConfig config, clock::Clock& clock);
  ~TermiosSerialPort() override;
  TermiosSerialPort(const TermiosSerialPort&) = delete;
  TermiosSerialPort& operator=(const TermiosSerialPort&) = delete;

  core::Status<DeviceError> open() override;
  void close() override;
  bool is_open() const override { return fd_ >= 0; }
  core::Status<DeviceError> reopen() override;
  core::Status<DeviceError> write_all(std::span<const uint8_t> data, Millis timeout) override;
  core::Result<size_t, DeviceError> read(std::span<uint8_t> buf, Millis timeout) override;
  core::Status<DeviceError> flush_input() override;
  const std::string& path() const override { return config_.path; }

  int reconnects() const { return reconnects_; }

 private:
  core::Status<DeviceError> ensure_open(clock::TimePoint deadline);
  void hang_up();                                           // closes, schedules the reopen
  // The path names another device than the open one now: a power-cycled instrument's new
  // pty or a USB adapter re-enumerated behind the same link, whose old device may report
  // its hang-up only later (after our request went to it).
  bool replaced() const;
  core::Error<DeviceError> lost(int err, const char* what);  // hang_up() and its error
  int remaining_ms(clock::TimePoint deadline) const;

  SerialConfig config_;
  clock::Clock& clock_;
  int fd_ = -1;
  bool want_open_ = false;
  bool was_lost_ = false;
  clock::Duration backoff_{0};
  clock::TimePoint next_attempt_{};
  int reconnects_ = 0;
};

}  // namespace hal::serial
