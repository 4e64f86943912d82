#include "firmware/console/console_session.hpp"

#include "core/common/strings.hpp"
#include "firmware/config/config_schema.hpp"

namespace firmware::console {

using core::console::CommandSpec;
using core::console::LineEditor;

ConsoleSession::ConsoleSession(ConsoleServices& services)
    : s_(services), editor_(size_t(services.config.config().console.line_max)) {
  epochs_.reserve(200);
  events_.reserve(200);
  rows_.reserve(16);
  held_.reserve(256);
  feeding_.reserve(256);
  add_commands();
  // Tab completes the commands, `help CMD`, the keys of `config set` and the sections of
  // `config show`, all from their tables (the command table, the config schema).
  std::vector<std::string> phrases = table_.phrases();
  for (const auto& f : firmware::config::schema()) {
    phrases.push_back(std::string("config set ") + f.section + "." + f.key);
    phrases.push_back(std::string("config show ") + f.section);
  }
  editor_.set_completions(std::move(phrases));
}

void ConsoleSession::start(std::string& out) {
  out_.linef("rgbdmon console on %s - type 'help' for the commands",
             s_.config.config().appliance_id.c_str());
  prompt();
  out += out_.text();
  out_.clear();
}

void ConsoleSession::prompt() {
  const char* p = logged_in_ ? "rgbdmon# " : "rgbdmon> ";
  out_.raw(p);
  editor_.set_prompt(p);
}

void ConsoleSession::feed(std::string_view in, std::string& out) {
  feed_keys(in, out);
  while (!held_.empty() && !closed_) {  // what was typed while `epoch run` ran
    feeding_.swap(held_);
    held_.clear();
    feed_keys(feeding_, out);
  }
}

void ConsoleSession::feed_while_measuring(std::string_view in, std::string& out) {
  measuring_ = true;
  feed(in, out);
  measuring_ = false;
}

void ConsoleSession::feed_during_command(std::string_view in, std::string& out) {
  for (char c : in) {
    if (c != '\x03') {
      if (held_.size() < held_.capacity()) held_.push_back(c);  // beyond that: dropped
      continue;
    }
    auto r = s_.control.cancel_epoch();
    if (r) out += core::strprintf("^C cancelling the epoch in step %s\r\n", r->c_str());
    else out += "^C " + r.message() + "\r\n";
  }
}

void ConsoleSession::feed_keys(std::string_view in, std::string& out) {
  for (char c : in) {
    if (closed_) return;
    switch (editor_.feed(c, out)) {
      case LineEditor::Event::None: continue;
      case LineEditor::Event::Line: execute(editor_.line()); break;
      case LineEditor::Event::Overlong:
        out_.error(core::strprintf("line longer than %zu characters; discarded", editor_.max_len()));
        break;
      case LineEditor::Event::Cancel: break;
      case LineEditor::Event::Eof:
        closed_ = true;
        out += "\r\nbye\r\n";
        return;
    }
    if (!closed_) prompt();
    out += out_.text();
    out_.clear();
  }
}

void ConsoleSession::execute(std::string_view line) {
  auto t = Tokens::split(line);
  if (!t) {
    out_.error(t.message());
    return;
  }
  if (measuring_)
    if (const auto* c = table_.find(t.value()); c && c->needs_login) {
      out_.error(std::string(c->words) + " waits until the epoch being measured is done ('epoch cancel' stops it)");
      return;
    }
  table_.dispatch(t.value(), logged_in_, out_);
}

void ConsoleSession::event(const char* level, const std::string& message) {
  storage::EventRecord e;
  e.time = s_.now_iso();
  e.level = level;
  e.source = "console";
  e.message = message;
  if (auto st = s_.storage.add_event(e); !st) out_.error("could not log the event: " + st.message());
}

void ConsoleSession::add_commands() {
  // Binds a member handler into the table's std::function.
  const auto bind = [this](void (ConsoleSession::*f)(const Tokens&, TextOut&)) {
    return [this, f](const Tokens& a, TextOut& o) { (this->*f)(a, o); };
  };
  const CommandSpec specs[] = {
      {"status", "", "state, last and next epoch, reference, storage",
       "Shows the appliance id, the epoch cycle's state, the last and next epoch, the reference epoch, how "
       "much of the raw quota is used and whether this session is logged in.",
       0, 0, false, bind(&ConsoleSession::status)},
      {"epoch run", "", "measure one epoch now (outside the schedule)",
       "Runs the whole epoch cycle once: power, station check, image and scan, LVDT, processing against the "
       "reference, alarms, storage. Shows the progress of the scan and the processing, at most a line a "
       "second; Ctrl-C cancels it. Waits until it is done.",
       0, 0, false, bind(&ConsoleSession::epoch_run)},
      {"epoch cancel", "", "stop the running epoch (stored as cancelled)",
       "The running step stops at its next check (the scan import, the processing's stages and loops); "
       "the epoch is stored as cancelled and the next one runs as scheduled. Works from any session while "
       "an epoch runs, on its schedule or from 'epoch run'.",
       0, 0, false, bind(&ConsoleSession::epoch_cancel)},
      {"epoch list", "[N]", "the last N epochs (default 10, at most 200)",
       "One line per epoch, newest first: id, time, status, features, mean and max dh, LVDT, alarm. "
       "R marks the reference epoch.",
       0, 1, false, bind(&ConsoleSession::epoch_list)},
      {"epoch show", "N", "one epoch: result, reason, largest dh, files",
       "N is an epoch id from 'epoch list'.", 1, 1, false, bind(&ConsoleSession::epoch_show)},
      {"reference set", "N", "make epoch N the reference for all later results",
       "The epoch must exist, must not have failed and must still have its raw files. Later epochs are "
       "processed against it; it is never evicted from the raw ring.",
       1, 1, true, bind(&ConsoleSession::reference_set)},
      {"lvdt read", "", "read the contact sensors (LVDT) now",
       "Powers the sensors if needed and reads every configured LVDT once. No probe and out-of-range are "
       "reported as such.",
       0, 0, false, bind(&ConsoleSession::lvdt_read)},
      {"instrument ping", "", "check that the multi-station answers",
       "Sends one harmless request to the instrument and shows its model, firmware and the round trip.", 0, 0,
       false, bind(&ConsoleSession::instrument_ping)},
      {"station check", "", "compare control points with their coordinates",
       "Measures every control point of [station] point and shows the 3D deviation from its known position "
       "against [station] tolerance_mm.",
       0, 0, false, bind(&ConsoleSession::station_check)},
      {"config show", "[SECTION]", "the configuration in effect (all, or one section)",
       "Prints section.key = value for every setting, e.g. 'config show alarm'.", 0, 1, false,
       bind(&ConsoleSession::config_show)},
      {"config set", "KEY VALUE", "change one setting and save it to the site file",
       "KEY is section.key as printed by 'config show'; quote a VALUE with spaces: \"a b\". The whole "
       "configuration is checked before anything is saved.",
       2, 2, true, bind(&ConsoleSession::config_set)},
      {"log", "[N]", "the last N events (default 20, at most 200)",
       "Events of the epoch cycle, the storage and the console, newest first.", 0, 1, false,
       bind(&ConsoleSession::log)},
      {"selftest", "", "check storage, files and devices",
       "Checks the database, the data directory, the raw ring, the PIN file and asks the appliance to test "
       "its devices. Prints PASS or FAIL per item.",
       0, 0, false, bind(&ConsoleSession::selftest)},
      {"login", "PIN", "unlock the commands that change the appliance",
       "The PIN was set at installation (rgbdmon console --set-pin). Wrong PINs are counted; too many lock "
       "the login for a while.",
       1, 1, false, bind(&ConsoleSession::login)},
      {"logout", "", "lock the changing commands again", "", 0, 0, false, bind(&ConsoleSession::logout)},
      {"exit", "", "end this session (also Ctrl-D)", "", 0, 0, false,
       [this](const Tokens&, TextOut& o) {
         o.line("bye");
         closed_ = true;
       }},
  };
  for (const auto& s : specs) table_.add(s);
}

}  // namespace firmware::console
