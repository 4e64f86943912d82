#pragma once
// SimSerialDevice: the common part of the simulated serial devices. A thread serves the
// master side of a Pty, handing every received byte to on_byte() (the device's protocol
// state machine); replies go out with send(). power_off() makes the device vanish (the
// master is closed: the driver's slave hangs up, and the link path is removed);
// power_on() brings it back on a fresh pty behind the same link path.
// Derived classes must call stop() in their destructor (the thread calls on_byte()).
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>

#include "hal/serial/sim/pty.hpp"

namespace hal::serial::sim {

class SimSerialDevice {
 public:
  explicit SimSerialDevice(std::string link_path) : link_path_(std::move(link_path)) {}
  virtual ~SimSerialDevice();
  SimSerialDevice(const SimSerialDevice&) = delete;
  SimSerialDevice& operator=(const SimSerialDevice&) = delete;

  // Creates the pty, publishes it at link_path and starts the thread.
  core::Status<DeviceError> start();
  void stop();
  void power_off();
  core::Status<DeviceError> power_on();

  // The path drivers open (a symlink to the current /dev/pts/N).
  const std::string& path() const { return link_path_; }
  std::string slave_path() const;

 protected:
  virtual void on_byte(uint8_t b) = 0;  // device thread
  void send(std::span<const uint8_t> bytes);
  void send(std::string_view text);
  // The line's termios c_cflag as the pty shows it (the driver's settings); false when off.
  bool line_cflag(unsigned& cflag) const;

 private:
  void run();

  std::string link_path_;
  mutable std::mutex mu_;  // guards pty_
  Pty pty_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace hal::serial::sim
