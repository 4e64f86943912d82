// Test-only: lets the real libserialport (Debian 0.1.1) drive Linux pseudo-terminals.
//
// libserialport refuses ptys in two places (upstream considers ptys out of scope, see
// sigrokproject/libserialport pull request #4, still open):
//  * sp_get_port_by_name() requires a /sys/class/tty/<name> entry (lstat + readlink);
//    /dev/pts/N has none;
//  * sp_open() reads and sets the modem-control lines (TIOCMGET/TIOCMSET/TIOCMBIS/TIOCMBIC),
//    which the pty driver does not implement (ENOTTY).
// Linked into the test executables only, these definitions interpose libc's for the whole
// process: they answer exactly those cases like a port without modem lines (a 3-wire
// RS-232 cable) and forward everything else to the kernel unchanged. Data, termios
// settings, timeouts, hang-ups and errors are the kernel's: the driver under test is the
// real one, over real ptys.
#include <errno.h>
#include <fcntl.h>
#include <cstring>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdarg>

namespace {
constexpr char kPtsSysfs[] = "/sys/class/tty/pts/";
bool is_pts_sysfs(const char* path) { return std::strncmp(path, kPtsSysfs, sizeof kPtsSysfs - 1) == 0; }
}  // namespace

extern "C" {

int ioctl(int fd, unsigned long request, ...) {
  va_list ap;
  va_start(ap, request);
  void* arg = va_arg(ap, void*);
  va_end(ap);
  const int saved = errno;
  const long r = ::syscall(SYS_ioctl, fd, request, arg);
  const bool modem = request == TIOCMGET || request == TIOCMSET || request == TIOCMBIS || request == TIOCMBIC;
  if (r < 0 && errno == ENOTTY && modem && ::isatty(fd)) {
    if (request == TIOCMGET) *static_cast<int*>(arg) = 0;  // no lines asserted
    errno = saved;  // a success leaves errno as it was (else a later error message shows ENOTTY)
    return 0;
  }
  return static_cast<int>(r);
}

// A pty's sysfs entry as a virtual tty would have it.
ssize_t readlink(const char* path, char* buf, size_t n) {
  if (is_pts_sysfs(path)) {
    static constexpr char kTarget[] = "../../devices/virtual/tty/pts";
    const size_t len = std::min(n, sizeof kTarget - 1);
    std::memcpy(buf, kTarget, len);
    return static_cast<ssize_t>(len);
  }
  return ::syscall(SYS_readlinkat, AT_FDCWD, path, buf, n);  // aarch64 has no SYS_readlink
}

ssize_t __readlink_chk(const char* path, char* buf, size_t n, size_t buflen) {
  return readlink(path, buf, std::min(n, buflen));
}

int __lxstat(int /*ver*/, const char* path, struct stat* st) {
  if (is_pts_sysfs(path)) {
    std::memset(st, 0, sizeof *st);
    st->st_mode = S_IFLNK | 0777;
    return 0;
  }
  return ::lstat(path, st);
}

}  // extern "C"
