#pragma once
// Serves console sessions: on a terminal (the serial console, raw mode, a new session
// after each exit) and on a UNIX socket, so `rgbdmon console --attach SOCKET` reaches a
// running appliance. Single-threaded: poll_once() waits for input on every descriptor and
// feeds it to the sessions; the appliance calls it from its loop or runs serve() in a
// thread of its own.
// While an epoch is measured the cycle's thread calls progress() (the cycle's progress
// hook, at most once a second) and poll_measuring() (between the steps): both serve the
// sessions in the same thread, without waiting, in the measuring mode (ConsoleSession:
// reading commands run, changing ones wait, `epoch cancel` and Ctrl-C reach
// ApplianceControl::cancel_epoch()). When the epoch was started by a session's `epoch run`
// (poll_once -> the session -> the cycle -> progress()), that session gets the progress
// lines plainly and only its Ctrl-C is looked at; the others see them above their prompt.
// Nothing is accepted or closed inside such a nested call that the outer one still uses.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "firmware/console/console_services.hpp"
#include "firmware/console/console_session.hpp"
#include "firmware/console/raw_terminal.hpp"

namespace firmware::console {

enum class ServerError {
  Open,    // the terminal cannot be opened or set to raw mode
  Socket,  // the UNIX socket cannot be created, bound or listened on
};

class ConsoleServer {
 public:
  ConsoleServer(ConsoleServices& services, size_t max_clients = 4);
  ~ConsoleServer();  // restores the terminal, closes everything, removes the socket file
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;

  core::Status<ServerError> open_tty(const std::string& path);
  core::Status<ServerError> listen(const std::string& socket_path);

  void poll_once(int timeout_ms);
  // Serves what the sessions typed, without waiting, in the measuring mode.
  void poll_measuring();
  // Shows one progress line (no CRLF) in every session, then poll_measuring().
  void progress(std::string_view line);
  void serve(const std::atomic<bool>& stop, int poll_ms = 100);
  size_t clients() const { return clients_.size(); }
  // Something left to serve (a terminal, a socket or a client).
  bool active() const { return listen_fd_ >= 0 || !clients_.empty(); }

 private:
  struct Client {
    int fd;
    bool tty;
    std::unique_ptr<ConsoleSession> session;
    bool gone = false;  // the peer left during a nested call: closed by the outer poll
  };
  void poll_clients(int timeout_ms, bool measuring);
  void drop_gone();
  void accept_client();
  // false when the peer is gone.
  bool serve_client(Client& c, bool measuring);
  bool send_all(const Client& c, const std::string& bytes);
  void start_session(Client& c, std::string& out);
  // The client whose command is running typed something (Ctrl-C cancels the epoch).
  bool serve_running(Client& c);
  void close_client(size_t index);
  // The output buffer free for this call (out_ unless a client's input is being run).
  std::string& scratch() { return serving_ ? nested_out_ : out_; }

  ConsoleServices& s_;
  size_t max_clients_;
  RawTerminal raw_;
  std::string tty_path_, socket_path_;
  int listen_fd_ = -1;
  std::vector<Client> clients_;
  std::string out_;
  std::string nested_out_;     // the output of a nested call (out_ may be in use)
  const Client* serving_ = nullptr;  // the client whose input is being run (its command)
};

}  // namespace firmware::console
