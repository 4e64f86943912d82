#include "hal/serial/sim/pty.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <utility>

namespace hal::serial::sim {

core::Result<Pty, DeviceError> Pty::open() {
  Pty p;
  p.master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.master_ < 0) return device::errno_error(errno, "/dev/ptmx", "posix_openpt");
  char name[128];
  if (::grantpt(p.master_) != 0 || ::unlockpt(p.master_) != 0 || ::ptsname_r(p.master_, name, sizeof name) != 0)
    return device::errno_error(errno, "/dev/ptmx", "grantpt/unlockpt/ptsname");
  p.slave_path_ = name;
  p.slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.slave_ < 0) return device::errno_error(errno, p.slave_path_, "open slave");
  termios t{};
  if (::tcgetattr(p.slave_, &t) != 0) return device::errno_error(errno, p.slave_path_, "tcgetattr");
  ::cfmakeraw(&t);
  if (::tcsetattr(p.slave_, TCSANOW, &t) != 0) return device::errno_error(errno, p.slave_path_, "tcsetattr");
  const int fl = ::fcntl(p.master_, F_GETFL);
  ::fcntl(p.master_, F_SETFL, fl | O_NONBLOCK);
  return p;
}

Pty::Pty(Pty&& o) noexcept { *this = std::move(o); }

Pty& Pty::operator=(Pty&& o) noexcept {
  if (this != &o) {
    close();
    master_ = std::exchange(o.master_, -1);
    slave_ = std::exchange(o.slave_, -1);
    slave_path_ = std::move(o.slave_path_);
  }
  return *this;
}

Pty::~Pty() { close(); }

void Pty::close() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
  slave_ = master_ = -1;
}

core::Status<DeviceError> Pty::link(const std::string& path) const {
  const std::string tmp = path + ".new";
  ::unlink(tmp.c_str());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0) return device::errno_error(errno, tmp, "symlink");
  if (::rename(tmp.c_str(), path.c_str()) != 0) return device::errno_error(errno, path, "rename");
  return {};
}

}  // namespace hal::serial::sim
