#pragma once
// The console's line editor, fed one received byte at a time (a 9600-baud serial line
// delivers escape sequences split across reads: the state is kept between bytes). It
// echoes into a caller's buffer and redraws with as few bytes as it can (only the part of
// the line that changed, cursor moves by backspaces or a short CSI, whichever is shorter),
// for a VT100-compatible terminal `width` columns wide (lines longer than a row wrap;
// the editor moves across rows).
//
// Keys: printable ASCII inserts at the cursor; Left/Right (ESC [ D / C, also ESC O x),
// Home/End (ESC [ H / F, ESC [ 1~ / 4~, Ctrl-A / Ctrl-E), Delete (ESC [ 3~), Backspace/DEL,
// Ctrl-U (erase the line), Ctrl-K (erase to its end), Ctrl-W (erase the word before the
// cursor), Up/Down and Ctrl-P/Ctrl-N (history), Tab (completion), Ctrl-C (discard the
// line), Ctrl-D on an empty line (end of session), Enter (CR, LF or CRLF).
//
// History: a fixed ring of `history_lines` lines, each `max_len` long, reserved at
// construction: no allocation per key. Empty lines, a repeat of the newest line and
// masked lines (the PIN after "login ") are not kept.
// Completion: against the phrases given to set_completions() ("epoch run", "config set
// alarm.dh_limit_mm", "help epoch run" ...): Tab inserts what all matching phrases share,
// up to the end of the word (and a space when the word is complete); when nothing is
// shared it lists the candidate words and redraws the prompt and the line.
// The line never holds more than `max_len` characters: an overlong line is reported as
// such on Enter, not cut and run. Characters after the masking prefix echo as '*'; once
// masked, a line stays masked until it ends (editing the prefix away masks it whole).
#include <string>
#include <string_view>
#include <vector>

namespace core::console {

class LineEditor {
 public:
  enum class Event {
    None,      // keep feeding
    Line,      // line() holds a complete line
    Overlong,  // the line exceeded max_len; it was discarded
    Cancel,    // Ctrl-C: the line was discarded
    Eof,       // Ctrl-D on an empty line
  };
  static constexpr size_t kHistoryLines = 32;
  static constexpr size_t kWidth = 80;

  explicit LineEditor(size_t max_len, size_t history_lines = kHistoryLines, std::string mask_prefix = "login ",
                      size_t width = kWidth);

  // Appends the echo for c to `echo`.
  Event feed(char c, std::string& echo);
  // The completed line (valid after Event::Line until the next feed()).
  std::string_view line() const { return done_; }
  size_t max_len() const { return max_len_; }

  // The prompt the caller printed before the line (for the column arithmetic and the
  // redraw after a completion list). Call it each time the prompt is printed.
  void set_prompt(std::string_view prompt);
  // Shows `text` (one line, no CRLF) above the line being typed, e.g. a progress line of a
  // running epoch: a line that fits its row is rewritten in place, a longer one is left
  // and the prompt and the line follow below the text. The line and the cursor are kept.
  void interject(std::string_view text, std::string& echo);
  // The phrases Tab completes against (start-up; sorted and de-duplicated here).
  void set_completions(std::vector<std::string> phrases);
  // The history, newest first (for tests and a future `history` command).
  size_t history_size() const { return hist_count_; }
  std::string_view history(size_t newest_first) const;

 private:
  enum class Esc { None, Start, Csi, Ss3 };

  Event enter(std::string& echo);
  void csi_final(char c, std::string& echo);
  void insert(char c, std::string& echo);
  void erase(size_t from, size_t to);  // buf_[from, to)
  void recall(int step);               // +1 = older, -1 = newer
  void complete(std::string& echo);
  // Brings the terminal in line with buf_ and cur_, with few bytes.
  void redraw(std::string& echo);
  void move(size_t from, size_t to, std::string& echo) const;
  void write_shown(size_t from, size_t to, std::string& echo);
  void reset_line();
  bool masked() const;
  char shown_char(size_t i) const;

  size_t max_len_, width_;
  std::string mask_prefix_;
  std::string prompt_;
  std::string buf_, done_, shown_, saved_;
  size_t cur_ = 0;        // cursor in buf_
  size_t shown_cur_ = 0;  // where the terminal's cursor is, in shown_
  bool overlong_ = false;
  bool mask_sticky_ = false;  // the line was masked once: it stays masked until it ends
  bool last_cr_ = false;
  Esc esc_ = Esc::None;
  unsigned esc_param_ = 0;
  std::vector<std::string> hist_;
  size_t hist_head_ = 0, hist_count_ = 0;  // head = next slot to write
  size_t hist_pos_ = 0;                    // 0 = the line being typed, k = k-th newest
  std::vector<std::string> phrases_;
};

}  // namespace core::console
