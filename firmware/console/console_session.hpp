#pragma once
// One technician's console session (on the tty or over the UNIX socket), independent of
// the transport: bytes in, bytes out. It owns a line editor (core/console/line_editor.hpp:
// editing keys, history, Tab completion of the commands and of the config schema's keys),
// the command table and the login state; the commands work against the shared
// ConsoleServices. Output is plain ASCII, CRLF, at most 80 columns, no tabs.
//
// While an epoch is measured (the cycle's progress hook polls the server) a session reads
// and shows but changes nothing: commands that need a login wait; `epoch cancel` stops the
// epoch, and so does Ctrl-C in the session whose `epoch run` is running.
//
// Commands: help [CMD], status, epoch run, epoch cancel, epoch list [N], epoch show N, reference set N*,
// lvdt read, instrument ping, station check, config show [SECTION], config set KEY VALUE*,
// log [N], selftest, login PIN, logout, exit   (* = needs login)
#include <string>
#include <string_view>
#include <vector>

#include "core/console/command_table.hpp"
#include "core/console/line_editor.hpp"
#include "core/console/text_out.hpp"
#include "firmware/console/console_services.hpp"

namespace firmware::console {

class ConsoleSession {
 public:
  explicit ConsoleSession(ConsoleServices& services);

  // The banner and the first prompt.
  void start(std::string& out);
  // Feeds received bytes; appends what to send back (echo, output, prompt) to `out`.
  void feed(std::string_view in, std::string& out);
  // The same while an epoch is measured (from the progress hook): changing commands wait.
  void feed_while_measuring(std::string_view in, std::string& out);
  // Bytes typed into this session while its own command (`epoch run`) runs: Ctrl-C cancels
  // the epoch (the answer goes to `out`), the other keys are kept and fed once it is done.
  void feed_during_command(std::string_view in, std::string& out);
  // A line (progress of the running epoch) shown above the line being typed.
  void notice(std::string_view line, std::string& out) { editor_.interject(line, out); }
  bool closed() const { return closed_; }
  bool logged_in() const { return logged_in_; }

 private:
  using Tokens = core::console::Tokens;
  using TextOut = core::console::TextOut;

  void feed_keys(std::string_view in, std::string& out);
  void execute(std::string_view line);
  void prompt();
  void add_commands();
  void event(const char* level, const std::string& message);

  void status(const Tokens&, TextOut&);
  void epoch_run(const Tokens&, TextOut&);
  void epoch_cancel(const Tokens&, TextOut&);
  void epoch_list(const Tokens&, TextOut&);
  void epoch_show(const Tokens&, TextOut&);
  void reference_set(const Tokens&, TextOut&);
  void lvdt_read(const Tokens&, TextOut&);
  void instrument_ping(const Tokens&, TextOut&);
  void station_check(const Tokens&, TextOut&);
  void config_show(const Tokens&, TextOut&);
  void config_set(const Tokens&, TextOut&);
  void log(const Tokens&, TextOut&);
  void selftest(const Tokens&, TextOut&);
  void login(const Tokens&, TextOut&);
  void logout(const Tokens&, TextOut&);

  ConsoleServices& s_;
  core::console::LineEditor editor_;
  core::console::CommandTable table_;
  TextOut out_;
  bool logged_in_ = false;
  bool closed_ = false;
  bool measuring_ = false;  // an epoch is measured: changing commands wait
  std::string held_, feeding_;  // keys typed during the session's own command (reserved)
  std::vector<storage::EpochRecord> epochs_;
  std::vector<storage::EventRecord> events_;
  std::vector<storage::ResultRow> rows_;
  std::vector<std::string> files_;
};

}  // namespace firmware::console
