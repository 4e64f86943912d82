#include "core/config/ini_document.hpp"

#include <fstream>
#include <sstream>

#include "core/common/strings.hpp"

namespace core::config {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool is_name(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// The text before a comment: a line whose first character is '#' or ';' is all comment,
// and '#' after whitespace starts a trailing comment.
std::string_view strip_comment(std::string_view s) {
  const std::string_view t = trim(s);
  if (!t.empty() && (t.front() == '#' || t.front() == ';')) return {};
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i] == '#' && (s[i - 1] == ' ' || s[i - 1] == '\t')) return s.substr(0, i);
  return s;
}

}  // namespace

IniResult<IniDocument> IniDocument::parse(std::string_view text, std::string file_name) {
  IniDocument doc;
  doc.file_ = std::move(file_name);
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    doc.lines_.emplace_back(text.substr(pos, end - pos));
    if (!doc.lines_.back().empty() && doc.lines_.back().back() == '\r') doc.lines_.back().pop_back();
    pos = end + 1;
  }
  if (auto st = doc.reindex(); !st) return st.error();
  return doc;
}

IniResult<IniDocument> IniDocument::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    return fail(IniError::Unreadable, strprintf("%s: cannot open the configuration file", file.c_str()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return fail(IniError::Unreadable, strprintf("%s: read error", file.c_str()));
  return parse(ss.str(), file.string());
}

IniStatus IniDocument::reindex() {
  entries_.clear();
  std::string section;
  for (size_t i = 0; i < lines_.size(); ++i) {
    const int line = int(i) + 1;
    const std::string& raw = lines_[i];
    if (raw.size() > kMaxLine)
      return fail(IniError::Syntax, strprintf("%s:%d: line longer than %zu characters", file_.c_str(), line, kMaxLine));
    const std::string_view s = trim(strip_comment(raw));
    if (s.empty()) continue;
    if (s.front() == '[') {
      if (s.back() != ']' || !is_name(trim(s.substr(1, s.size() - 2))))
        return fail(IniError::Syntax,
                    strprintf("%s:%d: bad section header '%.*s' (expected [name], name of a-z 0-9 _)",
                              file_.c_str(), line, int(s.size()), s.data()));
      section = std::string(trim(s.substr(1, s.size() - 2)));
      continue;
    }
    const size_t eq = s.find('=');
    if (eq == std::string_view::npos)
      return fail(IniError::Syntax, strprintf("%s:%d: expected 'key = value', got '%.*s'", file_.c_str(), line,
                                                 int(s.size()), s.data()));
    const std::string_view key = trim(s.substr(0, eq));
    if (!is_name(key))
      return fail(IniError::Syntax, strprintf("%s:%d: bad key '%.*s' (a-z 0-9 _ only)", file_.c_str(), line,
                                                 int(key.size()), key.data()));
    if (section.empty())
      return fail(IniError::Syntax, strprintf("%s:%d: key '%.*s' before any [section]", file_.c_str(), line,
                                                 int(key.size()), key.data()));
    entries_.push_back(Entry{section, std::string(key), std::string(trim(s.substr(eq + 1))), line});
  }
  return {};
}

const IniDocument::Entry* IniDocument::find(std::string_view section, std::string_view key) const {
  const Entry* hit = nullptr;
  for (const auto& e : entries_)
    if (e.section == section && e.key == key) hit = &e;
  return hit;
}

void IniDocument::set(std::string_view section, std::string_view key, std::string_view value) {
  const std::string line = std::string(key) + " = " + std::string(value);
  if (const Entry* e = find(section, key)) {
    lines_[size_t(e->line - 1)] = line;
  } else {
    // After the last entry of the section, else after its header, else a new section.
    int after = 0;
    for (const auto& en : entries_)
      if (en.section == section) after = en.line;
    if (after == 0)
      for (size_t i = 0; i < lines_.size(); ++i)
        if (trim(strip_comment(lines_[i])) == "[" + std::string(section) + "]") after = int(i) + 1;
    if (after == 0) {
      if (!lines_.empty() && !lines_.back().empty()) lines_.emplace_back();
      lines_.push_back("[" + std::string(section) + "]");
      lines_.push_back(line);
    } else {
      lines_.insert(lines_.begin() + after, line);
    }
  }
  const auto st = reindex();  // the new line is well-formed: key and section were names
  (void)st;
}

std::string IniDocument::text() const {
  std::string out;
  for (const auto& l : lines_) out += l + "\n";
  return out;
}

}  // namespace core::config
