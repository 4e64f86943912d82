#include "firmware/console/attach_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/common/fd_write.hpp"
#include "firmware/console/raw_terminal.hpp"

namespace firmware::console {

int attach_console(const std::string& socket_path, int in_fd, int out_fd) {
  sockaddr_un addr{};
  if (socket_path.size() >= sizeof addr.sun_path) {
    std::fprintf(stderr, "rgbdmon console: %s: socket path too long\n", socket_path.c_str());
    return 2;
  }
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const int s = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s < 0 || ::connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "rgbdmon console: cannot attach to %s: %s (is the appliance running?)\n",
                 socket_path.c_str(), std::strerror(errno));
    if (s >= 0) ::close(s);
    return 1;
  }
  RawTerminal raw;
  std::string ignored;
  if (::isatty(in_fd)) raw.enter(in_fd, "stdin", ignored);
  char buf[1024];
  bool input_open = true;
  while (true) {
    pollfd fds[2] = {{s, POLLIN, 0}, {in_fd, short(input_open ? POLLIN : 0), 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t r = ::read(s, buf, sizeof buf);
      if (r <= 0 || !core::write_all(out_fd, buf, size_t(r))) break;  // the session ended
    }
    if (fds[1].revents & (POLLIN | POLLHUP)) {
      const ssize_t r = ::read(in_fd, buf, sizeof buf);
      if (r <= 0) {
        input_open = false;  // end of input: tell the session, then read its goodbye
        ::shutdown(s, SHUT_WR);
      } else if (::send(s, buf, size_t(r), MSG_NOSIGNAL) != r) {
        break;
      }
    }
  }
  ::close(s);
  return 0;
}

}  // namespace firmware::console
