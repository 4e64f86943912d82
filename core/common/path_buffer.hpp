#pragma once
// PathBuffer: a file-system path in a fixed char array (PATH_MAX bytes, on the stack or in
// a member), for the per-epoch code: building "<dir>/<name>" here never touches the heap,
// which std::filesystem::path does on nearly every assignment. A path that does not fit is
// not truncated silently: the buffer becomes empty and ok() is false, for the caller to
// report (naming what it was building).
//
//   core::PathBuffer p;
//   if (!p.join(dir, "epoch.json")) return fail(..., "path too long");
//   int fd = ::open(p.c_str(), O_RDONLY);
#include <limits.h>

#include <array>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace core {

class PathBuffer {
 public:
  static constexpr size_t kCapacity = PATH_MAX;

  PathBuffer() { buf_[0] = '\0'; }
  explicit PathBuffer(std::string_view s) { assign(s); }

  // Replaces the text; false (and empty) if it does not fit.
  bool assign(std::string_view s) {
    len_ = 0;
    buf_[0] = '\0';
    return append_raw(s);
  }
  // "<dir>/<name>" (no doubled '/' when dir ends in one; dir may be empty: just name).
  bool join(std::string_view dir, std::string_view name) { return assign(dir) && append(name); }
  // Appends "/<name>" (or just name when empty or ending in '/').
  bool append(std::string_view name) {
    if (!ok_) return false;
    if (len_ > 0 && buf_[len_ - 1] != '/' && !append_raw("/")) return false;
    return append_raw(name);
  }
  // printf-style replacement of the whole text.
  [[gnu::format(printf, 2, 3)]] bool format(const char* fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(buf_.data(), buf_.size(), fmt, ap);
    va_end(ap);
    return finish(n);
  }
  void clear() {
    len_ = 0;
    buf_[0] = '\0';
    ok_ = true;
  }

  // False after a text that did not fit (until the next successful assign/format/clear).
  bool ok() const { return ok_; }
  bool empty() const { return len_ == 0; }
  size_t size() const { return len_; }
  const char* c_str() const { return buf_.data(); }
  std::string_view view() const { return {buf_.data(), len_}; }
  // The part after the last '/' (the whole text when there is none).
  std::string_view filename() const {
    const std::string_view v = view();
    const size_t slash = v.rfind('/');
    return slash == std::string_view::npos ? v : v.substr(slash + 1);
  }

 private:
  bool append_raw(std::string_view s) {
    if (len_ + s.size() + 1 > buf_.size()) return finish(-1);
    std::memcpy(buf_.data() + len_, s.data(), s.size());
    len_ += s.size();
    buf_[len_] = '\0';
    ok_ = true;
    return true;
  }
  bool finish(int n) {
    ok_ = n >= 0 && size_t(n) < buf_.size();
    len_ = ok_ ? size_t(n) : 0;
    buf_[len_] = '\0';
    return ok_;
  }

  std::array<char, kCapacity> buf_;  // not zeroed: a stack PathBuffer costs nothing
  size_t len_ = 0;
  bool ok_ = true;
};

}  // namespace core
