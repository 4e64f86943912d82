#include "core/io/xml_reader.hpp"

#include <charconv>

namespace core::io {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool name_start(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || c == '_' || c == ':' || u >= 0x80;
}
bool name_char(char c) { return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

// UTF-8 of a code point into out (1..4 bytes); 0 if it is not a character XML allows.
int utf8(std::uint32_t cp, char out[4]) {
  if (cp == 0 || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF || cp == 0xFFFE || cp == 0xFFFF) return 0;
  if (cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r') return 0;
  if (cp < 0x80) {
    out[0] = char(cp);
    return 1;
  }
  if (cp < 0x800) {
    out[0] = char(0xC0 | (cp >> 6));
    out[1] = char(0x80 | (cp & 0x3F));
    return 2;
  }
  if (cp < 0x10000) {
    out[0] = char(0xE0 | (cp >> 12));
    out[1] = char(0x80 | ((cp >> 6) & 0x3F));
    out[2] = char(0x80 | (cp & 0x3F));
    return 3;
  }
  out[0] = char(0xF0 | (cp >> 18));
  out[1] = char(0x80 | ((cp >> 12) & 0x3F));
  out[2] = char(0x80 | ((cp >> 6) & 0x3F));
  out[3] = char(0x80 | (cp & 0x3F));
  return 4;
}

constexpr std::string_view kComment = "--", kCData = "[CDATA[", kDoctype = "DOCTYPE";

}  // namespace

XmlReader::XmlReader(XmlHandler& handler, std::string source, XmlLimits limits)
    : h_(handler), source_(std::move(source)), lim_(limits) {
  name_.reserve(lim_.max_name + 1);
  text_.reserve(lim_.max_text + 1);
  ref_.reserve(16);
  tail_.reserve(16);
  attr_names_.reserve(lim_.max_attributes * (lim_.max_name + 1));
  attr_values_.reserve(lim_.max_text + 1);
  attr_ends_.reserve(lim_.max_attributes);
  attrs_.reserve(lim_.max_attributes);
  open_.resize(lim_.max_depth);
  for (auto& s : open_) s.reserve(lim_.max_name + 1);
}

core::Error<IoError> XmlReader::error(IoError code, const std::string& what) const {
  std::string path;
  for (size_t i = 0; i < depth_; ++i) path += (i ? "/" : "") + open_[i];
  return core::fail(code, source_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " + what +
                              (path.empty() ? "" : " (in " + path + ")"));
}

IoStatus XmlReader::fail(const std::string& what) {
  failed_ = true;
  auto e = error(IoError::Parse, what);
  failure_ = e.message;
  return e;
}

IoStatus XmlReader::feed(std::string_view bytes) {
  if (failed_) return core::fail(IoError::Parse, failure_);
  for (const char c : bytes) {
    if (c == '\n') {
      ++line_;
      column_ = 0;
    } else {
      ++column_;
    }
    // a UTF-8 byte-order mark before anything else
    if (offset_ < 3 && !root_seen_ && state_ == State::Text && c == "\xEF\xBB\xBF"[offset_]) {
      ++offset_;
      continue;
    }
    offset_ = 3;
    if (auto st = step(c); !st) return st;
  }
  return {};
}

IoStatus XmlReader::finish() {
  if (failed_) return core::fail(IoError::Parse, failure_);
  if (state_ != State::Text || depth_ != 0) return fail("the document ends inside markup or an open element");
  if (!root_seen_) return fail("no root element");
  return {};
}

bool XmlReader::append(std::string& to, char c, size_t limit) {
  if (to.size() >= limit) return false;
  to.push_back(c);
  return true;
}

IoStatus XmlReader::text_byte(char c) {
  if (depth_ == 0) {
    if (!is_space(c)) return fail(std::string("text outside the root element"));
    return {};
  }
  text_.push_back(c);
  if (text_.size() >= lim_.max_text) return flush_text();
  return {};
}

IoStatus XmlReader::handler_stopped() { return fail("stopped by the handler"); }

IoStatus XmlReader::flush_text() {
  const bool go_on = text_.empty() || h_.text(text_);
  text_.clear();
  return go_on ? IoStatus() : handler_stopped();
}

IoStatus XmlReader::emit_start() {
  if (root_seen_ && depth_ == 0) return fail("a second root element <" + name_ + ">");
  if (depth_ >= lim_.max_depth) return fail("elements nested deeper than " + std::to_string(lim_.max_depth));
  attrs_.clear();
  size_t name_begin = 0, value_begin = 0;
  for (const auto& [name_end, value_end] : attr_ends_) {
    attrs_.push_back({std::string_view(attr_names_).substr(name_begin, name_end - name_begin),
                      std::string_view(attr_values_).substr(value_begin, value_end - value_begin)});
    name_begin = name_end;
    value_begin = value_end;
  }
  open_[depth_++] = name_;
  root_seen_ = true;
  state_ = State::Text;
  return h_.start_element(name_, attrs_) ? IoStatus() : handler_stopped();
}

IoStatus XmlReader::emit_end() {
  if (depth_ == 0) return fail("end tag </" + name_ + "> without a start tag");
  if (name_ != open_[depth_ - 1]) return fail("end tag </" + name_ + "> does not close <" + open_[depth_ - 1] + ">");
  const bool go_on = h_.end_element(name_);
  --depth_;
  state_ = State::Text;
  return go_on ? IoStatus() : handler_stopped();
}

IoStatus XmlReader::resolve_reference() {
  char out[4];
  int n = 0;
  if (ref_ == "lt") out[n++] = '<';
  else if (ref_ == "gt") out[n++] = '>';
  else if (ref_ == "amp") out[n++] = '&';
  else if (ref_ == "quot") out[n++] = '"';
  else if (ref_ == "apos") out[n++] = '\'';
  else if (ref_.size() > 1 && ref_[0] == '#') {
    const bool hex = ref_[1] == 'x';
    const char* first = ref_.data() + (hex ? 2 : 1);
    const char* last = ref_.data() + ref_.size();
    std::uint32_t cp = 0;
    const auto r = std::from_chars(first, last, cp, hex ? 16 : 10);
    if (first == last || r.ec != std::errc() || r.ptr != last || (n = utf8(cp, out)) == 0)
      return fail("bad character reference &" + ref_ + ";");
  } else {
    return fail("unknown entity &" + ref_ + "; (DTD entities are not expanded)");
  }
  for (int i = 0; i < n; ++i) {
    if (ref_return_ == State::AttrValue) {
      if (!append(attr_values_, out[i], lim_.max_text)) return fail("attribute value longer than " + std::to_string(lim_.max_text));
    } else if (auto st = text_byte(out[i]); !st) {
      return st;
    }
  }
  state_ = ref_return_;
  return {};
}

IoStatus XmlReader::step(char c) {
  switch (state_) {
    case State::Text:
      if (c == '<') {
        state_ = State::TagOpen;
        return flush_text();
      } else if (c == '&') {
        if (depth_ == 0) return fail("reference outside the root element");
        ref_.clear();
        ref_return_ = State::Text;
        state_ = State::Reference;
      } else {
        return text_byte(c);
      }
      return {};
    case State::TagOpen:
      tail_.clear();
      if (c == '/') {
        name_.clear();
        state_ = State::EndName;
      } else if (c == '?') {
        state_ = State::Pi;
      } else if (c == '!') {
        state_ = State::Markup;
      } else if (name_start(c)) {
        name_.assign(1, c);
        attr_names_.clear();
        attr_values_.clear();
        attr_ends_.clear();
        state_ = State::StartName;
      } else {
        return fail("'<' is not followed by a name");
      }
      return {};
    case State::Markup:
      tail_.push_back(c);
      if (tail_ == kComment) {
        tail_.clear();
        state_ = State::Comment;
      } else if (tail_ == kCData) {
        if (depth_ == 0) return fail("CDATA outside the root element");
        tail_.clear();
        state_ = State::CData;
      } else if (tail_ == kDoctype) {
        if (root_seen_) return fail("DOCTYPE after the root element");
        bracket_ = 0;
        quote_ = 0;
        state_ = State::Doctype;
      } else if (!kComment.starts_with(tail_) && !kCData.starts_with(tail_) && !kDoctype.starts_with(tail_)) {
        return fail("unknown markup '<!" + tail_ + "'");
      }
      return {};
    case State::Comment:  // ends at "-->"
      if (c == '>' && tail_ == "--") state_ = State::Text;
      else if (c == '-') tail_ = tail_ == "-" || tail_ == "--" ? "--" : "-";
      else tail_.clear();
      return {};
    case State::CData:  // ends at "]]>"; pending ']' are text unless the '>' follows
      if (c == '>' && tail_ == "]]") {
        tail_.clear();
        state_ = State::Text;
        return {};
      }
      if (c == ']') {
        if (tail_.size() < 2) {
          tail_.push_back(c);
          return {};
        }
        return text_byte(']');  // "]]]": the first one is text
      }
      for (const char p : tail_)
        if (auto st = text_byte(p); !st) return st;
      tail_.clear();
      return text_byte(c);
    case State::Doctype:
      if (quote_) {
        if (c == quote_) quote_ = 0;
      } else if (c == '"' || c == '\'') {
        quote_ = c;
      } else if (c == '[') {
        ++bracket_;
      } else if (c == ']') {
        --bracket_;
      } else if (c == '>' && bracket_ <= 0) {
        state_ = State::Text;
      }
      return {};
    case State::Pi:  // ends at "?>"
      if (c == '>' && tail_ == "?") state_ = State::Text;
      else tail_.assign(c == '?' ? "?" : "");
      return {};
    case State::StartName:
      if (name_char(c)) {
        if (!append(name_, c, lim_.max_name)) return fail("element name longer than " + std::to_string(lim_.max_name));
      } else if (is_space(c)) {
        state_ = State::InTag;
      } else if (c == '>') {
        return emit_start();
      } else if (c == '/') {
        state_ = State::EmptyClose;
      } else {
        return fail(std::string("bad character in the name of <") + name_ + ">");
      }
      return {};
    case State::InTag:
      if (is_space(c)) return {};
      if (c == '>') return emit_start();
      if (c == '/') {
        state_ = State::EmptyClose;
        return {};
      }
      if (!name_start(c)) return fail("bad character in the start tag <" + name_ + ">");
      if (attr_ends_.size() >= lim_.max_attributes)
        return fail("<" + name_ + "> has more than " + std::to_string(lim_.max_attributes) + " attributes");
      attr_names_.push_back(c);
      state_ = State::AttrName;
      return {};
    case State::AttrName:
      if (name_char(c)) {
        const size_t begin = attr_ends_.empty() ? 0 : attr_ends_.back().first;
        if (attr_names_.size() - begin >= lim_.max_name)
          return fail("attribute name longer than " + std::to_string(lim_.max_name));
        attr_names_.push_back(c);
      } else if (is_space(c)) {
        state_ = State::AfterAttrName;
      } else if (c == '=') {
        state_ = State::BeforeValue;
      } else {
        return fail("bad character in an attribute name of <" + name_ + ">");
      }
      return {};
    case State::AfterAttrName:
      if (is_space(c)) return {};
      if (c != '=') return fail("attribute without '=' in <" + name_ + ">");
      state_ = State::BeforeValue;
      return {};
    case State::BeforeValue:
      if (is_space(c)) return {};
      if (c != '"' && c != '\'') return fail("attribute value not quoted in <" + name_ + ">");
      quote_ = c;
      state_ = State::AttrValue;
      return {};
    case State::AttrValue:
      if (c == quote_) {
        const size_t begin = attr_ends_.empty() ? 0 : attr_ends_.back().first;
        const std::string_view added = std::string_view(attr_names_).substr(begin);
        size_t b = 0;
        for (const auto& [name_end, value_end] : attr_ends_) {
          if (std::string_view(attr_names_).substr(b, name_end - b) == added)
            return fail("attribute '" + std::string(added) + "' repeated in <" + name_ + ">");
          b = name_end;
        }
        attr_ends_.push_back({attr_names_.size(), attr_values_.size()});
        quote_ = 0;
        state_ = State::InTag;
      } else if (c == '<') {
        return fail("'<' in an attribute value of <" + name_ + ">");
      } else if (c == '&') {
        ref_.clear();
        ref_return_ = State::AttrValue;
        state_ = State::Reference;
      } else if (!append(attr_values_, c, lim_.max_text)) {
        return fail("attribute value longer than " + std::to_string(lim_.max_text));
      }
      return {};
    case State::EmptyClose:
      if (c != '>') return fail("'/' not followed by '>' in <" + name_ + ">");
      if (auto st = emit_start(); !st) return st;
      return emit_end();
    case State::EndName:
      if (name_.empty() ? name_start(c) : name_char(c)) {
        if (!append(name_, c, lim_.max_name)) return fail("element name longer than " + std::to_string(lim_.max_name));
      } else if (is_space(c) && !name_.empty()) {
        state_ = State::EndSpace;
      } else if (c == '>' && !name_.empty()) {
        return emit_end();
      } else {
        return fail("bad end tag </" + name_ + ">");
      }
      return {};
    case State::EndSpace:
      if (is_space(c)) return {};
      if (c != '>') return fail("bad end tag </" + name_ + ">");
      return emit_end();
    case State::Reference:
      if (c == ';') return resolve_reference();
      if (ref_.size() >= 12 || is_space(c) || c == '<' || c == '&')
        return fail("unterminated reference &" + ref_);
      ref_.push_back(c);
      return {};
  }
  return {};
}

}  // namespace core::io
