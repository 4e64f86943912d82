#include "core/io/json.hpp"

#include <cassert>
#include <charconv>
#include <cmath>

#include "core/common/strings.hpp"
#include "core/io/mapped_file.hpp"

namespace core::io {

JsonValue JsonValue::boolean(bool b) {
  JsonValue v;
  v.type_ = Type::Bool;
  v.bool_ = b;
  return v;
}
JsonValue JsonValue::number(double d) {
  JsonValue v;
  v.type_ = Type::Number;
  v.number_ = d;
  return v;
}
JsonValue JsonValue::string(std::string s) {
  JsonValue v;
  v.type_ = Type::String;
  v.string_ = std::move(s);
  return v;
}
JsonValue JsonValue::array() {
  JsonValue v;
  v.type_ = Type::Array;
  return v;
}
JsonValue JsonValue::object() {
  JsonValue v;
  v.type_ = Type::Object;
  return v;
}

bool JsonValue::as_bool() const {
  assert(is_bool());
  return bool_;
}
double JsonValue::as_number() const {
  assert(is_number());
  return number_;
}
const std::string& JsonValue::as_string() const {
  assert(is_string());
  return string_;
}

const JsonValue* JsonValue::find(std::string_view key) const {
  if (!is_object()) return nullptr;
  for (size_t i = 0; i < count_; ++i)
    if (keys_[i] == key) return &children_[i];
  return nullptr;
}

void JsonValue::reset(Type t) {
  type_ = t;
  bool_ = false;
  number_ = 0;
  string_.clear();
  count_ = 0;
  line_ = column_ = 0;
}

JsonValue& JsonValue::next_slot(std::string** key) {
  if (count_ == children_.size()) children_.emplace_back();
  if (key) {
    if (keys_.size() == count_) keys_.emplace_back();
    *key = &keys_[count_];
  }
  return children_[count_++];
}

JsonValue& JsonValue::push_back(JsonValue v) {
  assert(is_array());
  return next_slot(nullptr) = std::move(v);
}

JsonValue& JsonValue::set(std::string key, JsonValue v) {
  assert(is_object());
  std::string* k = nullptr;
  JsonValue& slot = next_slot(&k);
  *k = std::move(key);
  return slot = std::move(v);
}

const char* JsonValue::type_name(Type t) {
  switch (t) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
  }
  return "?";
}

namespace detail {

// Recursive-descent parser over a string_view into a JsonValue whose storage it reuses; the
// first error stops it.
class JsonTextParser {
 public:
  JsonTextParser(std::string_view text, std::string_view source, int max_depth)
      : s_(text), source_(source), max_depth_(max_depth) {}

  IoStatus run(JsonValue& root) {
    skip_ws();
    if (!value(root, 0)) return fail(IoError::Parse, error_);
    skip_ws();
    if (pos_ < s_.size() && !failed()) {
      error("unexpected text after the JSON value");
      return fail(IoError::Parse, error_);
    }
    return {};
  }

 private:
  bool failed() const { return !error_.empty(); }

  bool error(const char* what) {
    if (failed()) return false;
    // Line and column of pos_ (columns count bytes, 1-based).
    int line = 1, col = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) {
      if (s_[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
    error_ = strprintf("%.*s:%d:%d: %s", static_cast<int>(source_.size()), source_.data(), line,
                       col, what);
    return false;
  }

  void skip_ws() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      if (c == '\n') ++line_, line_start_ = pos_ + 1;
      ++pos_;
    }
  }

  bool literal(std::string_view word) {
    if (s_.substr(pos_, word.size()) != word) return error("invalid literal");
    pos_ += word.size();
    return true;
  }

  bool value(JsonValue& out, int depth) {
    if (pos_ >= s_.size()) return error("unexpected end of input, expected a value");
    const int line = line_, col = static_cast<int>(pos_ - line_start_) + 1;
    bool ok = false;
    using Type = JsonValue::Type;
    switch (s_[pos_]) {
      case '{': ok = object(out, depth + 1); break;
      case '[': ok = array(out, depth + 1); break;
      case '"':
        out.reset(Type::String);
        ok = string(out.string_);
        break;
      case 't': out.reset(Type::Bool), out.bool_ = true, ok = literal("true"); break;
      case 'f': out.reset(Type::Bool), ok = literal("false"); break;
      case 'n': out.reset(Type::Null), ok = literal("null"); break;
      default: ok = number(out); break;
    }
    out.set_position(line, col);
    return ok;
  }

  bool object(JsonValue& out, int depth) {
    if (depth > max_depth_) return error("nesting too deep");
    out.reset(JsonValue::Type::Object);
    ++pos_;  // '{'
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == '}') return ++pos_, true;
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != '"') return error("expected a string key");
      std::string* key = nullptr;
      JsonValue& v = out.next_slot(&key);
      key->clear();
      if (!string(*key)) return false;
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] != ':') return error("expected ':' after the key");
      ++pos_;
      skip_ws();
      if (!value(v, depth)) return false;
      skip_ws();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == '}') return ++pos_, true;
      return error("expected ',' or '}' in object");
    }
  }

  bool array(JsonValue& out, int depth) {
    if (depth > max_depth_) return error("nesting too deep");
    out.reset(JsonValue::Type::Array);
    ++pos_;  // '['
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == ']') return ++pos_, true;
    for (;;) {
      skip_ws();
      if (!value(out.next_slot(nullptr), depth)) return false;
      skip_ws();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == ']') return ++pos_, true;
      return error("expected ',' or ']' in array");
    }
  }

  static int hex(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }

  // Reads the 4 hex digits after "\u" at pos_.
  bool hex4(unsigned& cp) {
    if (pos_ + 4 > s_.size()) return error("truncated \\u escape");
    cp = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = hex(s_[pos_ + i]);
      if (h < 0) return error("invalid hex digit in \\u escape");
      cp = cp * 16 + static_cast<unsigned>(h);
    }
    pos_ += 4;
    return true;
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool escape(std::string& out) {
    if (pos_ >= s_.size()) return error("unterminated string");
    const char c = s_[pos_++];
    switch (c) {
      case '"': out += '"'; return true;
      case '\\': out += '\\'; return true;
      case '/': out += '/'; return true;
      case 'b': out += '\b'; return true;
      case 'f': out += '\f'; return true;
      case 'n': out += '\n'; return true;
      case 'r': out += '\r'; return true;
      case 't': out += '\t'; return true;
      case 'u': break;
      default: pos_ -= 2; return error("invalid escape in string");
    }
    unsigned cp = 0;
    if (!hex4(cp)) return false;
    if (cp >= 0xDC00 && cp <= 0xDFFF) return error("unpaired low surrogate in \\u escape");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      unsigned lo = 0;
      if (s_.substr(pos_, 2) != "\\u") return error("unpaired high surrogate in \\u escape");
      pos_ += 2;
      if (!hex4(lo)) return false;
      if (lo < 0xDC00 || lo > 0xDFFF) return error("invalid low surrogate in \\u escape");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
    }
    append_utf8(out, cp);
    return true;
  }

  bool string(std::string& out) {
    ++pos_;  // opening quote
    for (;;) {
      if (pos_ >= s_.size()) return error("unterminated string");
      const char c = s_[pos_];
      if (c == '"') return ++pos_, true;
      if (static_cast<unsigned char>(c) < 0x20) return error("control character in string");
      if (static_cast<unsigned char>(c) >= 0x80) {
        if (!utf8(out)) return false;
        continue;
      }
      ++pos_;
      if (c == '\\') {
        if (!escape(out)) return false;
      } else {
        out += c;
      }
    }
  }

  // One UTF-8 sequence at pos_ (RFC 3629: no overlong forms, no surrogates, <= U+10FFFF).
  bool utf8(std::string& out) {
    const auto b = [&](size_t i) {
      return pos_ + i < s_.size() ? static_cast<unsigned char>(s_[pos_ + i]) : 0u;
    };
    const unsigned lead = b(0);
    size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF)
      n = 2;
    else if (lead >= 0xE0 && lead <= 0xEF)
      n = 3, lo = lead == 0xE0 ? 0xA0 : 0x80, hi = lead == 0xED ? 0x9F : 0xBF;
    else if (lead >= 0xF0 && lead <= 0xF4)
      n = 4, lo = lead == 0xF0 ? 0x90 : 0x80, hi = lead == 0xF4 ? 0x8F : 0xBF;
    else
      return error("invalid UTF-8 in string");
    if (b(1) < lo || b(1) > hi) return error("invalid UTF-8 in string");
    for (size_t i = 2; i < n; ++i)
      if (b(i) < 0x80 || b(i) > 0xBF) return error("invalid UTF-8 in string");
    out.append(s_.data() + pos_, n);
    pos_ += n;
    return true;
  }

  bool digits() {
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
    return pos_ > start;
  }

  // RFC 8259 number grammar checked here; the value from std::from_chars.
  bool number(JsonValue& out) {
    const size_t start = pos_;
    if (s_[pos_] == '-') ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '0') {
      ++pos_;
    } else if (!digits()) {
      pos_ = start;
      return error("unexpected character, expected a value");
    }
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      if (!digits()) return error("expected digits after '.'");
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (!digits()) return error("expected digits in exponent");
    }
    double d = 0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + pos_, d);
    if (r.ec != std::errc() || r.ptr != s_.data() + pos_ || !std::isfinite(d)) {
      pos_ = start;
      return error("number out of range");
    }
    out.reset(JsonValue::Type::Number);
    out.number_ = d;
    return true;
  }

  std::string_view s_;
  std::string_view source_;
  int max_depth_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
  std::string error_;
};

}  // namespace detail

IoResult<JsonValue> JsonParser::parse(std::string_view text, std::string_view source) const {
  JsonValue root;
  if (auto st = parse_into(text, source, root); !st) return st.error();
  return root;
}

IoStatus JsonParser::parse_into(std::string_view text, std::string_view source, JsonValue& root) const {
  return detail::JsonTextParser(text, source, max_depth_).run(root);
}

IoResult<JsonValue> JsonParser::parse_file(const std::filesystem::path& file) const {
  MappedFile mapped;
  if (auto s = mapped.open(file); !s) return s.error();
  return parse(mapped.text(), file.string());
}

}  // namespace core::io
