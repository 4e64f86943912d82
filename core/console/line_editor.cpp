#include "core/console/line_editor.hpp"

#include <algorithm>
#include <cstdio>

namespace core::console {

namespace {

// "\x1b[<n><final>" appended without a temporary string.
void csi(std::string& out, size_t n, char final) {
  char b[24];
  const int k = n == 1 ? std::snprintf(b, sizeof b, "\x1b[%c", final)
                       : std::snprintf(b, sizeof b, "\x1b[%zu%c", n, final);
  out.append(b, size_t(k));
}

size_t csi_len(size_t n) { return n == 1 ? 3 : n < 10 ? 4 : n < 100 ? 5 : 6; }

}  // namespace

LineEditor::LineEditor(size_t max_len, size_t history_lines, std::string mask_prefix, size_t width)
    : max_len_(max_len), width_(std::max<size_t>(width, 20)), mask_prefix_(std::move(mask_prefix)) {
  prompt_.reserve(64);
  for (std::string* s : {&buf_, &done_, &shown_, &saved_}) s->reserve(max_len + 1);
  hist_.resize(history_lines);
  for (auto& h : hist_) h.reserve(max_len + 1);
}

void LineEditor::set_prompt(std::string_view prompt) { prompt_.assign(prompt.substr(0, 63)); }

void LineEditor::set_completions(std::vector<std::string> phrases) {
  std::sort(phrases.begin(), phrases.end());
  phrases.erase(std::unique(phrases.begin(), phrases.end()), phrases.end());
  phrases_ = std::move(phrases);
}

std::string_view LineEditor::history(size_t k) const {
  if (k >= hist_count_) return {};
  return hist_[(hist_head_ + hist_.size() - 1 - k) % hist_.size()];
}

bool LineEditor::masked() const {
  return mask_sticky_ || (!mask_prefix_.empty() && buf_.size() >= mask_prefix_.size() &&
                          std::string_view(buf_).substr(0, mask_prefix_.size()) == mask_prefix_);
}

// Masked: everything after the first space ("login " + PIN), or the whole line when the
// prefix was edited into one word.
char LineEditor::shown_char(size_t i) const {
  if (!masked()) return buf_[i];
  const size_t space = buf_.find(' ');
  return space == std::string::npos || i > space ? '*' : buf_[i];
}

void LineEditor::reset_line() {
  buf_.clear();
  shown_.clear();
  cur_ = shown_cur_ = 0;
  overlong_ = false;
  mask_sticky_ = false;
  hist_pos_ = 0;
}

// Terminal positions count from the start of the prompt; row = pos / width.
void LineEditor::move(size_t from, size_t to, std::string& echo) const {
  if (from == to) return;
  const size_t a = prompt_.size() + from, b = prompt_.size() + to;
  const size_t ra = a / width_, ca = a % width_, rb = b / width_, cb = b % width_;
  if (rb < ra) csi(echo, ra - rb, 'A');
  if (rb > ra) csi(echo, rb - ra, 'B');
  if (cb < ca) {
    const size_t n = ca - cb;
    if (n <= csi_len(n)) echo.append(n, '\b');
    else csi(echo, n, 'D');
  } else if (cb > ca) {
    const size_t n = cb - ca;
    if (n <= csi_len(n) && to >= n) echo.append(shown_, to - n, n);  // the characters already there
    else csi(echo, n, 'C');
  }
}

void LineEditor::write_shown(size_t from, size_t to, std::string& echo) {
  if (to <= from) return;
  echo.append(shown_, from, to - from);
  // After the last column a VT100 waits to wrap; make the cursor really be on the next row.
  if ((prompt_.size() + to) % width_ == 0) echo += "\r\n";
}

void LineEditor::redraw(std::string& echo) {
  const size_t old_len = shown_.size(), new_len = buf_.size();
  size_t d = 0;
  const size_t common = std::min(old_len, new_len);
  mask_sticky_ = masked();  // once a PIN is on the line, editing the prefix does not show it
  while (d < common && shown_[d] == shown_char(d)) ++d;
  if (d == common && old_len == new_len) {
    move(shown_cur_, cur_, echo);
    shown_cur_ = cur_;
    return;
  }
  move(shown_cur_, d, echo);
  shown_.resize(new_len);  // within the reserved capacity
  for (size_t i = d; i < new_len; ++i) shown_[i] = shown_char(i);
  write_shown(d, new_len, echo);
  if (old_len > new_len) {
    if (old_len - new_len == 1 && (prompt_.size() + new_len + 1) % width_ != 0) echo += " \b";
    else echo += "\x1b[J";  // erase to the end of the screen (the line's old tail)
  }
  move(new_len, cur_, echo);
  shown_cur_ = cur_;
}

void LineEditor::insert(char c, std::string& echo) {
  if (buf_.size() >= max_len_) {
    overlong_ = true;
    echo += '\a';
    return;
  }
  buf_.insert(buf_.begin() + long(cur_), c);
  ++cur_;
  redraw(echo);
}

void LineEditor::erase(size_t from, size_t to) {
  buf_.erase(from, to - from);
  if (cur_ > to) cur_ -= to - from;
  else if (cur_ > from) cur_ = from;
}

void LineEditor::recall(int step) {
  if (step > 0) {
    if (hist_pos_ >= hist_count_) return;
    if (hist_pos_ == 0) saved_.assign(buf_);
    ++hist_pos_;
    buf_.assign(history(hist_pos_ - 1));
  } else {
    if (hist_pos_ == 0) return;
    --hist_pos_;
    if (hist_pos_ == 0) buf_.assign(saved_);
    else buf_.assign(history(hist_pos_ - 1));
  }
  cur_ = buf_.size();
}

void LineEditor::complete(std::string& echo) {
  const std::string_view before = std::string_view(buf_).substr(0, cur_);
  if (cur_ != buf_.size() || masked() || phrases_.empty()) {
    echo += '\a';
    return;
  }
  // Each matching phrase offers the rest of its current word plus a space.
  const auto offer = [&](std::string_view p) {
    const std::string_view rest = p.substr(before.size());
    return rest.substr(0, rest.find(' '));
  };
  const auto begin = std::lower_bound(phrases_.begin(), phrases_.end(), before,
                                      [](const std::string& p, std::string_view b) { return p < b; });
  auto end = begin;
  while (end != phrases_.end() && std::string_view(*end).substr(0, before.size()) == before) ++end;
  if (begin == end) {
    echo += '\a';
    return;
  }
  const std::string_view first = offer(*begin);
  size_t shared = first.size() + 1;  // the word and its space
  for (auto it = begin + 1; it != end; ++it) {
    const std::string_view w = offer(*it);
    size_t n = 0;
    while (n < shared && n <= w.size() && (n < w.size() ? w[n] : ' ') == (n < first.size() ? first[n] : ' ')) ++n;
    shared = n;
  }
  if (shared > 0) {
    for (size_t i = 0; i < shared; ++i) {
      if (buf_.size() >= max_len_) break;
      buf_.insert(buf_.begin() + long(cur_), i < first.size() ? first[i] : ' ');
      ++cur_;
    }
    redraw(echo);
    return;
  }
  // Nothing shared: list the candidates (the whole word being typed), then the line again.
  const std::string_view partial = before.substr(before.rfind(' ') == std::string_view::npos ? 0 : before.rfind(' ') + 1);
  move(shown_cur_, shown_.size(), echo);
  echo += "\r\n";
  size_t col = 0;
  std::string_view last;
  for (auto it = begin; it != end; ++it) {
    const std::string_view w = offer(*it);
    if (w == last) continue;  // sorted: repeats are adjacent
    last = w;
    const size_t len = partial.size() + w.size();
    if (col > 0 && col + 2 + len > width_) {
      echo += "\r\n";
      col = 0;
    }
    if (col > 0) echo += "  ", col += 2;
    echo.append(partial).append(w);
    col += len;
  }
  echo += "\r\n";
  echo += prompt_;
  shown_.clear();
  shown_cur_ = 0;
  redraw(echo);
}

void LineEditor::interject(std::string_view text, std::string& echo) {
  if (prompt_.size() + shown_.size() < width_) {
    echo += "\r\x1b[K";  // one row: overwrite the prompt and the line
  } else {
    move(shown_cur_, shown_.size(), echo);
    echo += "\r\n";
  }
  echo.append(text);
  echo += "\r\n";
  echo += prompt_;
  shown_.clear();
  shown_cur_ = 0;
  redraw(echo);
}

void LineEditor::csi_final(char c, std::string& echo) {
  const unsigned p = esc_param_;
  switch (c) {
    case 'A': recall(+1); break;
    case 'B': recall(-1); break;
    case 'C': cur_ = std::min(cur_ + 1, buf_.size()); break;
    case 'D': cur_ = cur_ > 0 ? cur_ - 1 : 0; break;
    case 'H': cur_ = 0; break;
    case 'F': cur_ = buf_.size(); break;
    case '~':
      if (p == 1 || p == 7) cur_ = 0;
      else if (p == 4 || p == 8) cur_ = buf_.size();
      else if (p == 3 && cur_ < buf_.size()) erase(cur_, cur_ + 1);
      break;
    default: return;  // other sequences are swallowed
  }
  redraw(echo);
}

LineEditor::Event LineEditor::enter(std::string& echo) {
  move(shown_cur_, shown_.size(), echo);
  if (shown_.empty() || (prompt_.size() + shown_.size()) % width_ != 0) echo += "\r\n";
  const bool over = overlong_;
  if (!over && !buf_.empty() && !masked() && !hist_.empty() && history(0) != buf_) {
    hist_[hist_head_].assign(buf_);
    hist_head_ = (hist_head_ + 1) % hist_.size();
    hist_count_ = std::min(hist_count_ + 1, hist_.size());
  }
  done_.assign(buf_);
  reset_line();
  return over ? Event::Overlong : Event::Line;
}

LineEditor::Event LineEditor::feed(char c, std::string& echo) {
  const bool after_cr = last_cr_;
  last_cr_ = false;
  if (esc_ == Esc::Start) {  // ESC [ ... final byte, ESC O + one byte, or ESC + one byte
    esc_ = c == '[' ? Esc::Csi : c == 'O' ? Esc::Ss3 : Esc::None;
    esc_param_ = 0;
    return Event::None;
  }
  if (esc_ == Esc::Csi || esc_ == Esc::Ss3) {
    if (esc_ == Esc::Csi && c >= '0' && c <= '9') {
      esc_param_ = std::min(esc_param_ * 10 + unsigned(c - '0'), 1000u);
      return Event::None;
    }
    if (esc_ == Esc::Csi && (c < 0x40 || c > 0x7e)) return Event::None;  // ';' and other parameter bytes
    esc_ = Esc::None;
    if (!overlong_) csi_final(c, echo);
    return Event::None;
  }
  switch (c) {
    case '\n':
      if (after_cr) return Event::None;  // the LF of a CRLF
      [[fallthrough]];
    case '\r':
      last_cr_ = c == '\r';
      return enter(echo);
    case 0x03:  // Ctrl-C
      move(shown_cur_, shown_.size(), echo);
      echo += "^C\r\n";
      reset_line();
      return Event::Cancel;
    case 0x04:  // Ctrl-D
      if (buf_.empty() && !overlong_) return Event::Eof;
      if (!overlong_ && cur_ < buf_.size()) {  // delete under the cursor, as in a shell
        erase(cur_, cur_ + 1);
        redraw(echo);
      }
      return Event::None;
    case 0x15:  // Ctrl-U
      overlong_ = false;
      buf_.clear();
      cur_ = 0;
      redraw(echo);
      return Event::None;
    case 0x1b:
      esc_ = Esc::Start;
      return Event::None;
    default: break;
  }
  if (overlong_) return Event::None;  // only Enter, Ctrl-C and Ctrl-U end an overlong line
  const auto u = static_cast<unsigned char>(c);
  switch (c) {
    case 0x08:
    case 0x7f:
      if (cur_ > 0) erase(cur_ - 1, cur_);
      break;
    case 0x01: cur_ = 0; break;                                     // Ctrl-A
    case 0x05: cur_ = buf_.size(); break;                           // Ctrl-E
    case 0x02: cur_ = cur_ > 0 ? cur_ - 1 : 0; break;               // Ctrl-B
    case 0x06: cur_ = std::min(cur_ + 1, buf_.size()); break;       // Ctrl-F
    case 0x0b: buf_.resize(cur_); break;                            // Ctrl-K
    case 0x10: recall(+1); break;                                   // Ctrl-P
    case 0x0e: recall(-1); break;                                   // Ctrl-N
    case 0x17: {                                                    // Ctrl-W
      size_t from = cur_;
      while (from > 0 && buf_[from - 1] == ' ') --from;
      while (from > 0 && buf_[from - 1] != ' ') --from;
      erase(from, cur_);
      break;
    }
    case '\t':
      complete(echo);
      return Event::None;
    default:
      if (u >= 0x20 && u <= 0x7e) insert(c, echo);
      return Event::None;  // other control bytes and non-ASCII are dropped
  }
  redraw(echo);
  return Event::None;
}

}  // namespace core::console
