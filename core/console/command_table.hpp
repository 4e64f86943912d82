#pragma once
// The console's command table and dispatcher. A command is one or two words ("status",
// "epoch show") followed by arguments; dispatch() picks the longest matching command,
// checks the argument count and the login, and runs its handler. Unknown commands, a group
// word without its subcommand ("epoch"), wrong argument counts and commands that need a
// login get a one-line error that says what to type instead. `help` and `help CMD` are
// built in and generated from the table, so they always list everything.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/console/text_out.hpp"
#include "core/console/tokens.hpp"

namespace core::console {

struct CommandSpec {
  std::string_view words;    // "epoch show"
  std::string_view args;     // synopsis of the arguments: "N", "[N]", "KEY VALUE"
  std::string_view summary;  // one line for `help`
  std::string_view detail;   // a paragraph for `help CMD`
  size_t min_args = 0, max_args = 0;
  bool needs_login = false;
  std::function<void(const Tokens& args, TextOut& out)> run;
};

class CommandTable {
 public:
  enum class Outcome { Ran, Empty, Unknown, BadArgs, NeedsLogin, Help };

  void add(CommandSpec spec);
  Outcome dispatch(const Tokens& words, bool logged_in, TextOut& out) const;
  void help(const Tokens& topic, TextOut& out) const;
  // The command dispatch() would run for `words` (nullptr: none, or `help`).
  const CommandSpec* find(const Tokens& words) const;
  // What Tab completes: every command's words, "help" and "help" + every command's words.
  std::vector<std::string> phrases() const;

 private:
  // How many leading words of `t` the command's words match (0 = not this command).
  static size_t match(const CommandSpec& c, const Tokens& t);
  void usage(const CommandSpec& c, TextOut& out) const;

  std::vector<CommandSpec> commands_;
};

}  // namespace core::console
