#pragma once
// A small JSON (RFC 8259) document model and parser for the contract's metadata files
// (epoch.json, summary.json). JsonParser::parse never throws and never crashes on any input:
// nesting is limited (default 64 levels), numbers go through std::from_chars, strings are
// unescaped (\uXXXX incl. surrogate pairs -> UTF-8) and must be valid UTF-8 (RFC 3629). A
// syntax error is IoError::Parse with "<source>:<line>:<column>: <what>". Every value keeps
// the line and column where it started, for messages about its content. Duplicate object
// keys: the first one wins in find().
// JsonParser::parse_into re-parses into an existing value and reuses the storage of its
// strings and children: the per-epoch reader of epoch.json makes no heap allocation once its
// tree has held a document as large as the current one.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/io_error.hpp"

namespace core::io {

namespace detail {
class JsonTextParser;
}

class JsonValue {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };

  JsonValue() = default;
  static JsonValue null() { return JsonValue(); }
  static JsonValue boolean(bool b);
  static JsonValue number(double d);
  static JsonValue string(std::string s);
  static JsonValue array();
  static JsonValue object();

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_bool() const { return type_ == Type::Bool; }
  bool is_number() const { return type_ == Type::Number; }
  bool is_string() const { return type_ == Type::String; }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }

  // Accessors: only valid for the matching type (asserted).
  bool as_bool() const;
  double as_number() const;
  const std::string& as_string() const;

  // Array elements, or object values (in document order); empty for scalars.
  size_t size() const { return count_; }
  const JsonValue& operator[](size_t i) const { return children_[i]; }
  // Object keys, parallel to the values; empty for arrays and scalars.
  const std::string& key(size_t i) const { return keys_[i]; }
  // The value of `key` in an object, nullptr when absent (or when this is not an object).
  const JsonValue* find(std::string_view key) const;

  // Building (arrays and objects only).
  JsonValue& push_back(JsonValue v);
  JsonValue& set(std::string key, JsonValue v);

  // Where the value starts in the parsed text (1-based; 0 for built values).
  int line() const { return line_; }
  int column() const { return column_; }
  void set_position(int line, int column) { line_ = line, column_ = column; }

  static const char* type_name(Type t);

 private:
  friend class detail::JsonTextParser;
  // Becomes an empty value of type t, keeping the storage of its string and children.
  void reset(Type t);
  // The next child (a slot kept from an earlier parse when there is one) and, for an
  // object, its key slot.
  JsonValue& next_slot(std::string** key);

  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<std::string> keys_;
  std::vector<JsonValue> children_;  // [0, count_) in use, the rest kept for reuse
  size_t count_ = 0;
  int line_ = 0, column_ = 0;
};

class JsonParser {
 public:
  explicit JsonParser(int max_depth = 64) : max_depth_(max_depth) {}
  // Parses one JSON text (surrounding whitespace allowed, nothing else). `source` names the
  // text in error messages (usually the file path).
  IoResult<JsonValue> parse(std::string_view text, std::string_view source) const;
  // The same into root, reusing its storage (no allocation while the text's document is no
  // larger than root's largest so far); on an error root holds a part of the document.
  IoStatus parse_into(std::string_view text, std::string_view source, JsonValue& root) const;
  // Reads and parses a whole file (NotFound / Unreadable naming the path, or Parse).
  IoResult<JsonValue> parse_file(const std::filesystem::path& file) const;

 private:
  int max_depth_;
};

}  // namespace core::io
