#pragma once
// Feeds bytes to a LineEditor and collects its events, completed lines and echo (the
// line editor's tests).
#include <string>
#include <string_view>
#include <vector>

#include "core/console/line_editor.hpp"

namespace console_test {

struct Fed {
  std::vector<core::console::LineEditor::Event> events;
  std::vector<std::string> lines;  // "" for the events that are no Line
  std::string echo;
};

inline Fed feed(core::console::LineEditor& e, std::string_view bytes) {
  using Ev = core::console::LineEditor::Event;
  Fed f;
  for (char c : bytes) {
    const Ev ev = e.feed(c, f.echo);
    if (ev == Ev::None) continue;
    f.events.push_back(ev);
    f.lines.emplace_back(ev == Ev::Line ? e.line() : "");
  }
  return f;
}

}  // namespace console_test
