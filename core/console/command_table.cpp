#include "core/console/command_table.hpp"

#include <string>

namespace core::console {

namespace {

std::string_view first_word(std::string_view words) { return words.substr(0, words.find(' ')); }

}  // namespace

std::vector<std::string> CommandTable::phrases() const {
  std::vector<std::string> p{"help"};
  for (const auto& c : commands_) {
    p.emplace_back(c.words);
    p.push_back("help " + std::string(c.words));
  }
  return p;
}

void CommandTable::add(CommandSpec spec) { commands_.push_back(std::move(spec)); }

size_t CommandTable::match(const CommandSpec& c, const Tokens& t) {
  std::string_view w = c.words;
  size_t n = 0;
  while (!w.empty()) {
    const size_t sp = w.find(' ');
    if (n >= t.size() || t[n] != w.substr(0, sp)) return 0;
    ++n;
    w = sp == std::string_view::npos ? std::string_view{} : w.substr(sp + 1);
  }
  return n;
}

void CommandTable::usage(const CommandSpec& c, TextOut& out) const {
  std::string s = "usage: ";
  s += c.words;
  if (!c.args.empty()) s += " " + std::string(c.args);
  out.line(s);
}

const CommandSpec* CommandTable::find(const Tokens& t) const {
  const CommandSpec* best = nullptr;
  size_t best_n = 0;
  for (const auto& c : commands_)
    if (const size_t n = match(c, t); n > best_n) best = &c, best_n = n;
  return best;
}

CommandTable::Outcome CommandTable::dispatch(const Tokens& t, bool logged_in, TextOut& out) const {
  if (t.empty()) return Outcome::Empty;
  if (t[0] == "help") {
    help(t.tail(1), out);
    return Outcome::Help;
  }
  const CommandSpec* best = find(t);
  if (!best) {
    std::string subs;  // a group word: list its subcommands
    for (const auto& c : commands_)
      if (first_word(c.words) == t[0] && c.words.find(' ') != std::string_view::npos)
        subs += (subs.empty() ? "" : ", ") + std::string(c.words);
    if (!subs.empty()) {
      if (t.size() == 1)
        out.error(std::string(t[0]) + " needs a subcommand: " + subs);
      else
        out.error("unknown subcommand '" + std::string(t[1]) + "' of " + std::string(t[0]) + " (try: " + subs + ")");
    } else {
      out.error("unknown command '" + std::string(t[0]) + "' (type 'help' for the list)");
    }
    return Outcome::Unknown;
  }
  const size_t best_n = match(*best, t);
  const size_t nargs = t.size() - best_n;
  if (nargs < best->min_args || nargs > best->max_args) {
    out.error(std::string(best->words) + (nargs < best->min_args ? ": missing argument" : ": too many arguments"));
    usage(*best, out);
    return Outcome::BadArgs;
  }
  if (best->needs_login && !logged_in) {
    out.error(std::string(best->words) + " changes the appliance: log in first with 'login PIN'");
    return Outcome::NeedsLogin;
  }
  best->run(t.tail(best_n), out);
  return Outcome::Ran;
}

void CommandTable::help(const Tokens& topic, TextOut& out) const {
  if (topic.empty()) {
    // "  words args" in 26 columns, "*" for login, then the summary (fits 80 columns).
    const auto entry = [&out](std::string left, bool login, std::string_view summary) {
      left.resize(std::max<size_t>(left.size() + 1, 26), ' ');
      out.line(left + (login ? "* " : "  ") + std::string(summary));
    };
    out.line("commands (help CMD for details; * = needs login):");
    for (const auto& c : commands_)
      entry("  " + std::string(c.words) + (c.args.empty() ? "" : " " + std::string(c.args)), c.needs_login,
            c.summary);
    entry("  help [CMD]", false, "this list, or the details of one command");
    return;
  }
  bool any = false;
  for (const auto& c : commands_) {
    // "help epoch" shows the whole group, "help epoch show" one command.
    if (match(c, topic) == 0 && !(topic.size() == 1 && first_word(c.words) == topic[0])) continue;
    if (any) out.line();
    any = true;
    usage(c, out);
    out.line("  " + std::string(c.summary) + (c.needs_login ? " (needs login)" : ""));
    if (!c.detail.empty()) out.line("  " + std::string(c.detail));
  }
  if (!any) out.error("no command '" + std::string(topic[0]) + "' (type 'help' for the list)");
}

}  // namespace core::console
