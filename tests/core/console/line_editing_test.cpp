// The line editor's editing keys, history and completion, byte by byte: what it sends
// back for each key is checked exactly (a 9600-baud line has no bytes to spare).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "core/console/line_editor.hpp"
#include "fed_keys.hpp"

using core::console::LineEditor;
using Ev = LineEditor::Event;
using console_test::Fed;
using console_test::feed;

namespace {

// Counts the allocations while `counting` is set (the editor must make none per key).
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

LineEditor with_prompt(size_t max_len = 60, size_t history = 4, size_t width = 80) {
  LineEditor e(max_len, history, "login ", width);
  e.set_prompt("rgbdmon> ");
  e.set_completions({"status", "epoch run", "epoch list", "epoch show", "config set", "config show",
                     "config set alarm.dh_limit_mm", "config set alarm.significance", "config set appliance.id",
                     "config show alarm", "config show alarm", "help", "help epoch run", "login"});
  return e;
}

constexpr const char* kLeft = "\x1b[D";
constexpr const char* kRight = "\x1b[C";
constexpr const char* kUp = "\x1b[A";
constexpr const char* kDown = "\x1b[B";

}  // namespace

// The counting replacements are never inlined: g++ 12 inlines them otherwise and then sees
// malloc's pointer reach operator delete (or operator new's reach free) in the callers, a
// false -Wmismatched-new-delete. Out of line, callers pair new with delete only.
__attribute__((noinline)) void* operator new(size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, size_t) noexcept { std::free(p); }

TEST(LineEditing, CursorKeysInsertInTheMiddleWithFewBytes) {
  auto e = with_prompt();
  auto f = feed(e, std::string("sttus") + kLeft + kLeft + kLeft + "a");
  // Left is one backspace; the insertion rewrites the tail and steps back over it.
  EXPECT_EQ(f.echo, "sttus\b\b\batus\b\b\b");
  f = feed(e, std::string(kRight) + kRight + kRight + kRight + kRight + "\r");
  EXPECT_EQ(f.echo, "tus\r\n");  // right over known characters: the characters themselves; no move past the end
  EXPECT_EQ(f.lines.at(0), "status");
  // A long jump is a CSI when that is shorter than the backspaces.
  f = feed(e, "epoch list 10\x01");
  EXPECT_EQ(f.echo, "epoch list 10\x1b[13D");
  f = feed(e, "\x05\r");
  EXPECT_EQ(f.echo, "\x1b[13C\r\n");
  EXPECT_EQ(f.lines.at(0), "epoch list 10");
}

TEST(LineEditing, EscapeSequencesSplitAcrossReadsAndApplicationMode) {
  // A serial line hands over one byte per read: the same bytes, fed one call per byte,
  // give the same line and the same echo as fed at once.
  const std::string keys = std::string("tatus") + "\x1b[H" + "s" + "\x1bOF" + "!" + "\x1b[1~" + "\x1b[3~" + "\x1b[4~" +
                           "\x7f" + "\r";
  auto whole = with_prompt();
  const Fed a = feed(whole, keys);
  auto split = with_prompt();
  Fed b;
  for (char c : keys) {
    const Fed one = feed(split, std::string_view(&c, 1));
    b.echo += one.echo;
    b.lines.insert(b.lines.end(), one.lines.begin(), one.lines.end());
  }
  ASSERT_EQ(a.lines.size(), 1u);
  EXPECT_EQ(a.lines[0], "tatus");  // Home, s, End, !, Home, Delete (the s), End, Backspace (the !)
  EXPECT_EQ(b.lines, a.lines);
  EXPECT_EQ(b.echo, a.echo);
}

TEST(LineEditing, ControlKeys) {
  auto e = with_prompt();
  auto f = feed(e, "config set alarm.x\x17");  // Ctrl-W: the word before the cursor
  EXPECT_EQ(f.echo, "config set alarm.x\x1b[7D\x1b[J");
  f = feed(e, "\x17\x17" "epoch\x01\x0b" "status\r");  // two words more, then Ctrl-A, Ctrl-K
  EXPECT_EQ(f.lines.at(0), "status");
  f = feed(e, "abc\x01\x15");  // Ctrl-U from anywhere
  EXPECT_EQ(f.echo, "abc\b\b\b\x1b[J");
  f = feed(e, "junk\x01\x03");  // Ctrl-C clears the line; the cursor first goes to its end
  EXPECT_EQ(f.echo, "junk\b\b\b\bjunk^C\r\n");
  EXPECT_EQ(f.events, std::vector<Ev>{Ev::Cancel});
  f = feed(e, "ab\x02\x04\r");  // Ctrl-B back, Ctrl-D deletes under the cursor inside a line
  EXPECT_EQ(f.lines.at(0), "a");
  f = feed(e, "\x04");
  EXPECT_EQ(f.events, std::vector<Ev>{Ev::Eof});
}

TEST(LineEditing, HistoryRingUpDownAndWhatItSkips) {
  auto e = with_prompt(60, 3);
  feed(e, "epoch list\repoch show 3\r\rstatus\rstatus\rlogin 2468\r");
  ASSERT_EQ(e.history_size(), 3u);  // no empty line, no repeat, no PIN
  EXPECT_EQ(e.history(0), "status");
  EXPECT_EQ(e.history(1), "epoch show 3");
  EXPECT_EQ(e.history(2), "epoch list");
  auto f = feed(e, std::string("typ") + kUp);
  EXPECT_EQ(f.echo, "typ\b\b\bstatus");
  f = feed(e, kUp);  // a CSI where it is shorter than six backspaces
  EXPECT_EQ(f.echo, "\x1b[6Depoch show 3");
  f = feed(e, std::string(kUp) + kUp);  // the oldest; nothing beyond it
  EXPECT_EQ(f.echo, "\x1b[6Dlist\x1b[J");
  f = feed(e, std::string(kDown) + kDown + kDown);  // back to what was being typed
  // only the differing tail is redrawn; four backspaces are as short as a CSI
  EXPECT_EQ(f.echo, "\b\b\b\bshow 3\x1b[12Dstatus\x1b[J\x1b[6Dtyp\x1b[J");
  f = feed(e, std::string(kDown) + "e\r");
  EXPECT_EQ(f.lines.at(0), "type");
  // The ring keeps the newest 3: "epoch list" fell out; an edited recall is a new line.
  f = feed(e, std::string("\x10\x10") + "\x7f" + "s4\r");  // Ctrl-P twice, edit
  EXPECT_EQ(f.lines.at(0), "status4");
  EXPECT_EQ(e.history(0), "status4");
  EXPECT_EQ(e.history(1), "type");
  EXPECT_EQ(e.history(2), "status");
  // Ctrl-C leaves the history as it was and the next Up starts at the newest again.
  f = feed(e, std::string(kUp) + kUp + "\x03" + kUp + "\r");
  EXPECT_EQ(f.events, (std::vector<Ev>{Ev::Cancel, Ev::Line}));
  EXPECT_EQ(f.lines.back(), "status4");
}

TEST(LineEditing, TabCompletesCommandsAndConfigKeys) {
  auto e = with_prompt();
  auto f = feed(e, "st\t");
  EXPECT_EQ(f.echo, "status ");  // unique: the word and a space
  f = feed(e, "\x15" "ep\t");
  EXPECT_EQ(f.echo, "\x1b[7D\x1b[Jepoch ");  // what all "epoch ..." share
  f = feed(e, "\t");  // nothing shared: the candidates, then the prompt and the line again
  EXPECT_EQ(f.echo, "\r\nlist  run  show\r\nrgbdmon> epoch ");
  f = feed(e, "s\t\r");
  EXPECT_EQ(f.echo, "show \r\n");
  EXPECT_EQ(f.lines.at(0), "epoch show ");
  f = feed(e, "co\tset al\t");
  EXPECT_EQ(f.echo, "config set alarm.");
  f = feed(e, "\t");
  EXPECT_EQ(f.echo, "\r\nalarm.dh_limit_mm  alarm.significance\r\nrgbdmon> config set alarm.");
  f = feed(e, "d\t7.5\r");
  EXPECT_EQ(f.lines.at(0), "config set alarm.dh_limit_mm 7.5");
  f = feed(e, "help epoch r\t\r");
  EXPECT_EQ(f.lines.at(0), "help epoch run ");
  // No match, the cursor inside the line, or a PIN being typed: a bell only.
  f = feed(e, "frob\t\x01\t\x15login 12\t");
  EXPECT_EQ(f.echo, "frob\a\b\b\b\b\a\x1b[Jlogin **\a");
}

TEST(LineEditing, APinStaysMaskedWhenThePrefixIsEdited) {
  auto e = with_prompt();
  // Ctrl-A, Right x6 (after "login "), Backspace: "login1234", shown as stars, all of it.
  auto f = feed(e, std::string("login 1234\x01") + kRight + kRight + kRight + kRight + kRight + kRight + "\x7f");
  EXPECT_EQ(f.echo, "login ****\x1b[10Dlogin \x1b[6D********* \b\b\b\b\b");
  f = feed(e, "\r");
  EXPECT_EQ(f.lines.at(0), "login1234");
  EXPECT_EQ(e.history_size(), 0u);  // nor kept in the history
  f = feed(e, "login1234\r");      // a line that never had the prefix is shown as typed
  EXPECT_EQ(f.echo, "login1234\r\n");
}

TEST(LineEditing, LinesLongerThanARowMoveAcrossRows) {
  auto e = with_prompt(60, 4, 20);  // prompt 9 columns + 15 characters on a 20-column terminal
  auto f = feed(e, "abcdefghijklmno");
  // The 11th character fills the row; the cursor is then put on the next row for real.
  EXPECT_EQ(f.echo, "abcdefghijk\r\nlmno");
  f = feed(e, "\x01");  // to column 9 of the row above
  EXPECT_EQ(f.echo, "\x1b[A\x1b[5C");
  f = feed(e, "\x05");
  EXPECT_EQ(f.echo, "\x1b[B\x1b[5D");
  f = feed(e, "\r");
  EXPECT_EQ(f.echo, "\r\n");
  EXPECT_EQ(f.lines.at(0), "abcdefghijklmno");
  f = feed(e, "abcdefghijk\r");  // ends at the row's end: the wrap already made the new line
  EXPECT_EQ(f.echo, "abcdefghijk\r\n");
}

TEST(LineEditing, NoAllocationPerKey) {
  auto e = with_prompt(200, 8);
  std::string echo;
  echo.reserve(1 << 16);
  const std::string keys = std::string("epoch list 10\r") + kUp + kLeft + kRight + "\x7f" + "2\r" + "co\tset al\t\t" +
                           "\x17\x15" + kUp + kUp + kDown + "\x01\x05\x0b\x03" + std::string(250, 'x') + "\r";
  counting = true;
  for (int round = 0; round < 20; ++round)
    for (char c : keys) e.feed(c, echo);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(e.history(0), "epoch list 12");
}

// A progress line of a running epoch shown above the line being typed (#15 item 1): the
// row is rewritten in place, the half-typed line and its cursor come back; a line longer
// than its row is left and the text goes below it.
TEST(LineEditing, InterjectKeepsTheHalfTypedLine) {
  LineEditor e = with_prompt(60, 4, 20);
  auto f = feed(e, std::string("stus") + kLeft + kLeft);
  std::string echo;
  e.interject("process: 3 s elapsed", echo);
  EXPECT_EQ(echo, "\r\x1b[Kprocess: 3 s elapsed\r\nrgbdmon> stus\b\b");
  f = feed(e, "at\r");
  ASSERT_EQ(f.lines.size(), 1u);
  EXPECT_EQ(f.lines[0], "status");
  feed(e, "epoch list 10 20");  // 9 + 16 columns: two rows of 20
  echo.clear();
  e.interject("x", echo);
  EXPECT_EQ(echo, "\r\nx\r\nrgbdmon> epoch list 10 20");
}
