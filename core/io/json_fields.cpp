#include "core/io/json_fields.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/common/strings.hpp"

namespace core::io {

JsonFields::JsonFields(const JsonValue& root, const std::filesystem::path& file)
    : owner_(std::make_shared<State>()), st_(owner_.get()), node_(&root) {
  st_->file = file.string();
}

JsonFields::JsonFields(const JsonValue& root, State& state, std::string_view file) : st_(&state), node_(&root) {
  state.file.assign(file);
  state.failed = false;
}

void JsonFields::KeyPath::fit(int written) {
  if (written >= int(sizeof text)) std::memcpy(text + sizeof text - 4, "...", 4);
}

IoStatus JsonFields::status() const {
  if (st_->failed) return st_->error;
  return {};
}

void JsonFields::record(IoError code, std::string message) const {
  if (st_->failed) return;
  st_->failed = true;
  st_->error = fail(code, std::move(message));
}

JsonFields::KeyPath JsonFields::child_path(std::string_view key) const {
  KeyPath p;
  p.fit(std::snprintf(p.text, sizeof p.text, "%s%s%.*s", path_.text, path_.text[0] && !key.empty() ? "." : "",
                      int(key.size()), key.data()));
  return p;
}

void JsonFields::bad_value(std::string_view key, const std::string& what, IoError code) const {
  const JsonValue* v = key.empty() ? node_ : find(key);
  const int line = v ? v->line() : 0;
  std::string msg =
      strprintf("%s: key \"%s\" %s", st_->file.c_str(), child_path(key).text, what.c_str());
  if (line > 0) msg += strprintf(" (line %d)", line);
  record(code, std::move(msg));
}

const JsonValue* JsonFields::find(std::string_view key) const {
  return node_ ? node_->find(key) : nullptr;
}

bool JsonFields::has(std::string_view key) const {
  const JsonValue* v = find(key);
  return v && !v->is_null();
}

const JsonValue* JsonFields::require(std::string_view key, JsonValue::Type type) const {
  if (!ok() || !node_) return nullptr;
  const JsonValue* v = find(key);
  if (!v) {
    const std::string_view file = st_->file;
    const std::string_view name = file.substr(file.rfind('/') + 1);  // npos + 1: all of it
    record(IoError::MissingKey, strprintf("%.*s: missing key \"%s\" (%s)", int(name.size()), name.data(),
                                          child_path(key).text, st_->file.c_str()));
    return nullptr;
  }
  if (v->type() != type) {
    bad_value(key, std::string("must be ") + JsonValue::type_name(type));
    return nullptr;
  }
  return v;
}

JsonFields JsonFields::object(std::string_view key) const {
  const JsonValue* v = require(key, JsonValue::Type::Object);
  return JsonFields(*this, v, child_path(key));
}

JsonFields JsonFields::array(std::string_view key) const {
  const JsonValue* v = require(key, JsonValue::Type::Array);
  return JsonFields(*this, v, child_path(key));
}

JsonFields JsonFields::element(size_t i) const {
  KeyPath p;
  p.fit(std::snprintf(p.text, sizeof p.text, "%s[%zu]", path_.text, i));
  if (!ok() || !node_ || !node_->is_array() || i >= node_->size()) return JsonFields(*this, nullptr, p);
  const JsonValue* v = &(*node_)[i];
  JsonFields view(*this, v, p);
  if (!v->is_object()) {
    view.bad_value("", "must be an object");
    view.node_ = nullptr;
  }
  return view;
}

std::string JsonFields::string(std::string_view key) const { return std::string(text(key)); }

std::string_view JsonFields::text(std::string_view key) const {
  const JsonValue* v = require(key, JsonValue::Type::String);
  return v ? std::string_view(v->as_string()) : std::string_view();
}

double JsonFields::number(std::string_view key) const {
  const JsonValue* v = require(key, JsonValue::Type::Number);
  return v ? v->as_number() : 0.0;  // the parser admits finite numbers only
}

double JsonFields::positive(std::string_view key) const {
  const double d = number(key);
  if (ok() && !(d > 0)) bad_value(key, "must be > 0");
  return d;
}

int JsonFields::positive_int(std::string_view key) const {
  const double d = number(key);
  if (!ok()) return 0;
  if (!(d >= 1 && d <= 1e9 && d == std::floor(d))) {
    bad_value(key, "must be a positive integer");
    return 0;
  }
  return static_cast<int>(d);
}

std::optional<double> JsonFields::optional_number(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  const double d = number(key);
  if (!ok()) return std::nullopt;
  return d;
}

namespace {

// Copies n numbers of the array v into out; false if v is not such an array.
bool copy_numbers(const JsonValue& v, double* out, size_t n) {
  if (!v.is_array() || v.size() != n) return false;
  for (size_t i = 0; i < n; ++i) {
    if (!v[i].is_number()) return false;
    out[i] = v[i].as_number();
  }
  return true;
}

}  // namespace

void JsonFields::numbers(std::string_view key, double* out, size_t n) const {
  const JsonValue* v = require(key, JsonValue::Type::Array);
  if (v && !copy_numbers(*v, out, n))
    bad_value(key, strprintf("must be an array of %zu numbers", n));
}

void JsonFields::matrix(std::string_view key, double* out, size_t rows, size_t cols) const {
  const JsonValue* v = require(key, JsonValue::Type::Array);
  if (!v) return;
  bool good = v->size() == rows;
  for (size_t r = 0; good && r < rows; ++r) good = copy_numbers((*v)[r], out + r * cols, cols);
  if (!good) bad_value(key, strprintf("must be a %zux%zu array of numbers", rows, cols));
}

}  // namespace core::io
