#include "firmware/console/console_server.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/common/strings.hpp"

namespace firmware::console {

using core::fail;
using core::strprintf;

ConsoleServer::ConsoleServer(ConsoleServices& services, size_t max_clients)
    : s_(services), max_clients_(max_clients) {
  clients_.reserve(max_clients + 1);
  out_.reserve(16384);
  nested_out_.reserve(4096);
}

ConsoleServer::~ConsoleServer() {
  raw_.restore();
  for (auto& c : clients_) ::close(c.fd);
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(socket_path_.c_str());
  }
}

void ConsoleServer::start_session(Client& c, std::string& out) {
  c.session = std::make_unique<ConsoleSession>(s_);
  out.clear();
  c.session->start(out);
  send_all(c, out);
}

core::Status<ServerError> ConsoleServer::open_tty(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return fail(ServerError::Open, strprintf("%s: cannot open: %s", path.c_str(), std::strerror(errno)));
  std::string err;
  if (!raw_.enter(fd, path, err)) {
    ::close(fd);
    return fail(ServerError::Open, err);
  }
  tty_path_ = path;
  clients_.push_back(Client{fd, true, nullptr});
  start_session(clients_.back(), scratch());
  return {};
}

core::Status<ServerError> ConsoleServer::listen(const std::string& socket_path) {
  sockaddr_un addr{};
  if (socket_path.size() >= sizeof addr.sun_path)
    return fail(ServerError::Socket, strprintf("%s: socket path longer than %zu characters", socket_path.c_str(),
                                               sizeof addr.sun_path - 1));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(ServerError::Socket, strprintf("socket: %s", std::strerror(errno)));
  ::unlink(socket_path.c_str());  // a stale socket of an earlier run
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 4) != 0) {
    const int e = errno;
    ::close(fd);
    return fail(ServerError::Socket, strprintf("%s: cannot listen: %s", socket_path.c_str(), std::strerror(e)));
  }
  ::chmod(socket_path.c_str(), 0660);  // the service user and its group only
  listen_fd_ = fd;
  socket_path_ = socket_path;
  return {};
}

bool ConsoleServer::send_all(const Client& c, const std::string& bytes) {
  const char* p = bytes.data();
  size_t n = bytes.size();
  while (n > 0) {
    const ssize_t w = c.tty ? ::write(c.fd, p, n) : ::send(c.fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= size_t(w);
  }
  return true;
}

void ConsoleServer::accept_client() {
  const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return;
  if (clients_.size() >= max_clients_) {
    static constexpr char kBusy[] = "error: too many console sessions; try again later\r\n";
    (void)!::send(fd, kBusy, sizeof kBusy - 1, MSG_NOSIGNAL);
    ::close(fd);
    return;
  }
  clients_.push_back(Client{fd, false, nullptr});  // within the reserved capacity: no client moves
  start_session(clients_.back(), scratch());
}

bool ConsoleServer::serve_client(Client& c, bool measuring) {
  char buf[512];
  const ssize_t r = ::read(c.fd, buf, sizeof buf);
  if (r < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (r <= 0) return false;
  std::string& out = scratch();
  const Client* outer = serving_;
  if (!outer) serving_ = &c;  // its command may run an epoch that calls progress()
  out.clear();
  if (measuring) c.session->feed_while_measuring(std::string_view(buf, size_t(r)), out);
  else c.session->feed(std::string_view(buf, size_t(r)), out);
  serving_ = outer;
  const bool sent = send_all(c, out);
  if (c.session->closed()) {
    if (!c.tty) return false;
    start_session(c, out);  // the serial console is always there
  }
  return sent;
}

bool ConsoleServer::serve_running(Client& c) {
  char buf[256];
  const ssize_t r = ::read(c.fd, buf, sizeof buf);
  if (r < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (r <= 0) return false;
  nested_out_.clear();
  c.session->feed_during_command(std::string_view(buf, size_t(r)), nested_out_);
  return send_all(c, nested_out_);
}

void ConsoleServer::close_client(size_t index) {
  Client& c = clients_[index];
  if (c.tty) raw_.restore();
  ::close(c.fd);
  clients_.erase(clients_.begin() + long(index));
}

void ConsoleServer::poll_clients(int timeout_ms, bool measuring) {
  const bool nested = serving_ != nullptr;
  if (!nested)
    for (size_t i = clients_.size(); i-- > 0;)
      if (clients_[i].gone) close_client(i);
  pollfd fds[16];
  size_t index[16];
  size_t n = 0;
  for (size_t i = 0; i < clients_.size() && n < 15; ++i)
    if (!clients_[i].gone) index[n] = i, fds[n++] = pollfd{clients_[i].fd, POLLIN, 0};
  const size_t listen_index = n;
  if (listen_fd_ >= 0) fds[n++] = pollfd{listen_fd_, POLLIN, 0};
  if (::poll(fds, nfds_t(n), timeout_ms) <= 0) return;
  // Serve in reverse so that erasing a client keeps the earlier indices valid.
  for (size_t k = listen_index; k-- > 0;) {
    if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    Client& c = clients_[index[k]];
    const bool input = fds[k].revents & POLLIN;
    const bool alive = !input ? c.tty : &c == serving_ ? serve_running(c) : serve_client(c, measuring);
    if (!alive) {
      if (nested) c.gone = true;  // the outer call may still use it
      else close_client(index[k]);
    } else if (c.tty && !input && !measuring) {
      ::usleep(50000);  // hang-up on the terminal: nobody connected, do not spin
    }
  }
  if (listen_fd_ >= 0 && (fds[listen_index].revents & POLLIN)) accept_client();
}

void ConsoleServer::poll_once(int timeout_ms) { poll_clients(timeout_ms, serving_ != nullptr); }

void ConsoleServer::poll_measuring() { poll_clients(0, true); }

void ConsoleServer::progress(std::string_view line) {
  for (auto& c : clients_) {
    if (c.gone || !c.session) continue;
    std::string& out = nested_out_;  // out_ holds the output of the session that runs `epoch run`
    out.clear();
    if (&c == serving_) {  // its command runs: what it echoed so far (the command line) goes first
      if (!send_all(c, out_)) c.gone = true;
      out_.clear();
      out.append(line).append("\r\n");  // no prompt shown: a plain line
    }
    else c.session->notice(line, out);
    if (!send_all(c, out)) c.gone = true;
  }
  poll_measuring();
}

void ConsoleServer::serve(const std::atomic<bool>& stop, int poll_ms) {
  while (!stop.load()) poll_once(poll_ms);
}

}  // namespace firmware::console
