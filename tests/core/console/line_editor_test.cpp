#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/console/line_editor.hpp"
#include "fed_keys.hpp"
#include "core/console/text_out.hpp"
#include "core/console/tokens.hpp"

using core::console::LineEditor;
using core::console::TextOut;
using core::console::Tokens;
using Ev = LineEditor::Event;
using console_test::Fed;
using console_test::feed;

TEST(LineEditor, EchoAndCrLfLineEnds) {
  LineEditor e(40);
  auto f = feed(e, "status\r");
  ASSERT_EQ(f.events, std::vector<Ev>{Ev::Line});
  EXPECT_EQ(f.lines[0], "status");
  EXPECT_EQ(f.echo, "status\r\n");
  // CRLF is one line end, LF alone is one too.
  f = feed(e, "a\r\nb\n\r");
  ASSERT_EQ(f.events.size(), 3u);
  EXPECT_EQ(f.lines[0], "a");
  EXPECT_EQ(f.lines[1], "b");
  EXPECT_EQ(f.lines[2], "");
}

TEST(LineEditor, BackspaceAndDelete) {
  LineEditor e(40);
  auto f = feed(e, "stat\x7ftus\b\bus\r");
  EXPECT_EQ(f.lines.at(0), "status");
  EXPECT_EQ(f.echo, "stat\b \btus\b \b\b \bus\r\n");
  f = feed(e, "\x7f\x7fok\r");  // backspace on an empty line does nothing
  EXPECT_EQ(f.lines.at(0), "ok");
  EXPECT_EQ(f.echo, "ok\r\n");
  f = feed(e, "abc\x15xy\r");  // Ctrl-U erases the line
  EXPECT_EQ(f.lines.at(0), "xy");
}

TEST(LineEditor, OverlongLineIsReportedNotRun) {
  LineEditor e(10);
  auto f = feed(e, "0123456789");
  EXPECT_TRUE(f.events.empty());
  f = feed(e, "ABCDEF\x7f\r");
  ASSERT_EQ(f.events, std::vector<Ev>{Ev::Overlong});
  EXPECT_EQ(f.echo, "\a\r\n");  // one bell, nothing beyond the limit echoed
  f = feed(e, "help\r");  // the next line is fine again
  EXPECT_EQ(f.lines.at(0), "help");
}

TEST(LineEditor, ControlKeysEscapesAndNonAscii) {
  LineEditor e(40);
  // Sequences that are no editing key (clear screen, Page Up, F1) and bytes that are no key
  // are swallowed; the cursor keys edit (LineEditor.CursorKeys...).
  auto f = feed(e, "ep\x1b[2Joch\x1b[5~\x1bOP l\xc3\xa4ist\x07\r");
  EXPECT_EQ(f.lines.at(0), "epoch list");
  f = feed(e, "junk\x03");
  EXPECT_EQ(f.events, std::vector<Ev>{Ev::Cancel});
  EXPECT_EQ(f.echo, "junk^C\r\n");
  f = feed(e, "x\x04");  // Ctrl-D inside a line is ignored
  EXPECT_TRUE(f.events.empty());
  f = feed(e, "\x15\x04");
  EXPECT_EQ(f.events, std::vector<Ev>{Ev::Eof});
}

TEST(LineEditor, MasksThePinAfterLogin) {
  LineEditor e(40);
  auto f = feed(e, "login 12\x7f" "34\r");
  EXPECT_EQ(f.lines.at(0), "login 134");
  EXPECT_EQ(f.echo, "login **\b \b**\r\n");
}

TEST(Tokens, SplitQuotesAndLimits) {
  auto t = Tokens::split("  config   set station.point \"CP1 1 2 3\" ");
  ASSERT_TRUE(t) << t.message();
  ASSERT_EQ(t->size(), 4u);
  EXPECT_EQ((*t)[0], "config");
  EXPECT_EQ((*t)[3], "CP1 1 2 3");
  EXPECT_EQ(t->tail(2)[0], "station.point");
  EXPECT_TRUE(Tokens::split("")->empty());
  EXPECT_EQ(Tokens::split("a \"\"")->size(), 2u);
  auto unterminated = Tokens::split("config set x \"abc");
  ASSERT_FALSE(unterminated);
  EXPECT_EQ(unterminated.message(), "unterminated quote at column 14");
  EXPECT_FALSE(Tokens::split("a\"b"));
  EXPECT_FALSE(Tokens::split("\"a\"b"));
  auto many = Tokens::split("1 2 3 4 5 6 7 8 9");
  ASSERT_FALSE(many);
  EXPECT_EQ(many.message(), "more than 8 words");
  // Shell syntax is just text: nothing is expanded.
  t = Tokens::split("log $(reboot);`id`|sh");
  ASSERT_TRUE(t);
  EXPECT_EQ((*t)[1], "$(reboot);`id`|sh");
}

TEST(TextOut, WrapsAt80NoTabsCrLf) {
  TextOut o;
  std::string long_line;
  for (int i = 0; i < 30; ++i) long_line += "word" + std::to_string(i) + "\t";
  o.line(long_line);
  o.field("key", "value");
  o.error("bad \x1b[31mthing\x07");
  const std::string& s = o.text();
  EXPECT_EQ(s.find('\t'), std::string::npos);
  EXPECT_EQ(s.find('\x1b'), std::string::npos);
  size_t start = 0, lines = 0;
  while (start < s.size()) {
    const size_t end = s.find("\r\n", start);
    ASSERT_NE(end, std::string::npos);
    EXPECT_LE(end - start, 80u) << s.substr(start, end - start);
    EXPECT_EQ(s.substr(start, end - start).find('\n'), std::string::npos);
    start = end + 2;
    ++lines;
  }
  EXPECT_GE(lines, 5u);  // 3 for the words, the field, the error (the long word: NeverSplitsAWord)
  EXPECT_NE(s.find("\r\n  word"), std::string::npos);  // continuation indented
  EXPECT_NE(s.find("  key                 value\r\n"), std::string::npos);
  EXPECT_NE(s.find("error: bad [31mthing\r\n"), std::string::npos);
}

// A path or value is never cut, wherever the project is checked out: a word longer than
// the width goes whole on a line of its own (issue 15, item 6).
TEST(TextOut, NeverSplitsAWord) {
  const std::string path = "/home/technician/" + std::string(120, 'd') + "/build-asan/test-tmp/rgbdmon.conf";
  TextOut o;
  o.line("saved to " + path + " (devices and capacities take effect at the next start)");
  o.line(std::string(200, 'x'));
  const std::string& s = o.text();
  EXPECT_NE(s.find("saved to\r\n  " + path + "\r\n  (devices"), std::string::npos) << s;
  EXPECT_NE(s.find("\r\n" + std::string(200, 'x') + "\r\n"), std::string::npos) << s;
  TextOut short_path;
  short_path.line("saved to /etc/rgbdmon/site.conf (devices and capacities take effect at the next start)");
  EXPECT_EQ(short_path.text(),
            "saved to /etc/rgbdmon/site.conf (devices and capacities take effect at the next\r\n  start)\r\n");
}
