#include "hal/serial/pty_parity.hpp"

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>

namespace hal::serial {

namespace {

// UNIX98 ptys: slaves have majors 136..143, the multiplexer /dev/ptmx is 5:2 and masters
// opened through it are major 128..135 (Documentation/admin-guide/devices.txt).
bool is_pty(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned m = major(st.st_rdev);
  return (m >= 136 && m <= 143) || (m >= 128 && m <= 135) || (m == 5 && minor(st.st_rdev) == 2);
}

}  // namespace

bool parity_dropped_by_pty(int fd, Parity asked) {
  if (asked == Parity::None || !is_pty(fd)) return false;
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return false;
  const bool odd = t.c_cflag & PARODD;
  return !(t.c_cflag & PARENB) && odd == (asked == Parity::Odd);
}

}  // namespace hal::serial
