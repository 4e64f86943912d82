#pragma once
// LibSerialPort: SerialPort on libserialport (sigrok; Debian libserialport-dev 0.1.1).
// The path may be a symlink (/dev/serial/by-id/...): it is resolved at every (re)open.
// libserialport 0.1.1 cannot open pseudo-terminals by itself (no sysfs entry, no modem
// lines); the pty tests link tests/support/pty_serial_shim.cpp for that.
// Reconnects by itself: an I/O error or hang-up closes the port; the next read/write then
// tries to reopen it with exponential backoff (SerialConfig::reopen_backoff_min..max),
// blocking at most for that call's timeout and trying at least once (at the latest at its
// deadline) however long the backoff has grown. While it cannot reopen, calls fail with
// Disconnected / NotFound naming the path. libserialport's SP_ERR_FAIL carries errno, which
// goes through hal::device::device_error_from_errno (the one errno translation).
#include <string>

#include "hal/clock/clock.hpp"
#include "hal/serial/serial_port.hpp"

struct sp_port;

namespace hal::serial {

class LibSerialPort final : public SerialPort {
 public:
  LibSerialPort(SerialConfig config, clock::Clock& clock);
  ~LibSerialPort() override;
  LibSerialPort(const LibSerialPort&) = delete;
  LibSerialPort& operator=(const LibSerialPort&) = delete;

  core::Status<DeviceError> open() override;
  void close() override;
  bool is_open() const override { return port_ != nullptr; }
  core::Status<DeviceError> reopen() override;
  core::Status<DeviceError> write_all(std::span<const uint8_t> data, Millis timeout) override;
  core::Result<size_t, DeviceError> read(std::span<uint8_t> buf, Millis timeout) override;
  core::Status<DeviceError> flush_input() override;
  const std::string& path() const override { return config_.path; }

  int reconnects() const { return reconnects_; }  // successful reopens after a loss

 private:
  core::Status<DeviceError> ensure_open(clock::TimePoint deadline);
  core::Error<DeviceError> lost(int sp_result, const char* what);  // closes, schedules reopen
  core::Error<DeviceError> sp_error(int sp_result, const char* what) const;
  bool hung_up() const;
  unsigned remaining_ms(clock::TimePoint deadline) const;

  SerialConfig config_;
  clock::Clock& clock_;
  sp_port* port_ = nullptr;
  bool want_open_ = false;  // open() was called and close() was not
  bool was_lost_ = false;
  clock::Duration backoff_{0};
  clock::TimePoint next_attempt_{};
  int reconnects_ = 0;
};

}  // namespace hal::serial
