#pragma once
// Typed lookups in a parsed JSON document, with the contract's error messages. The first
// error sticks (later lookups return defaults and change nothing), so a reader fetches all
// its fields and checks status() once:
//
//   JsonFields doc(root, "/data/e1/epoch.json");
//   JsonFields cam = doc.object("camera");
//   p.fx = cam.positive("fx");
//   if (!doc.ok()) return doc.status();
//     -> epoch.json: missing key "camera.fx" (/data/e1/epoch.json)
//     -> /data/e1/epoch.json: key "camera.fx" must be a number (line 9)
//
// Views (object(), element()) share the error state of the document they come from and
// must not outlive the JsonValue they look at (nor the State given to the document). Keys
// are direct members; paths in messages are dotted ("camera.offset.d3d_m",
// "sensors[2].reading_mm", kept in the view up to 63 characters).
// Looking fields up allocates nothing (messages are built when an error is recorded); a
// reader on the per-epoch path also keeps the State, so the document allocates nothing.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/io/json.hpp"

namespace core::io {

class JsonFields {
 public:
  // The error state of a document and its views.
  struct State {
    std::string file;  // named in messages
    bool failed = false;
    Error<IoError> error;
  };

  JsonFields(const JsonValue& root, const std::filesystem::path& file);
  // With the caller's state (reset here, its storage reused): no allocation.
  JsonFields(const JsonValue& root, State& state, std::string_view file);

  // Required object member (a view), or an empty view after recording the error.
  JsonFields object(std::string_view key) const;
  // Element i of the array this view looks at, which must be an object.
  JsonFields element(size_t i) const;
  // The required array `key` as a view (for size() and element()), or an empty view after
  // recording the error.
  JsonFields array(std::string_view key) const;
  // Elements of the array (or members of the object) this view looks at; 0 for an empty view.
  size_t size() const { return node_ ? node_->size() : 0; }

  // The member, nullptr when absent. has(): present and not null.
  const JsonValue* find(std::string_view key) const;
  bool has(std::string_view key) const;

  std::string string(std::string_view key) const;
  // The same as a view of the document's string (empty after an error).
  std::string_view text(std::string_view key) const;
  double number(std::string_view key) const;                          // finite
  double positive(std::string_view key) const;                        // finite and > 0
  int positive_int(std::string_view key) const;                       // integral, > 0
  std::optional<double> optional_number(std::string_view key) const;  // absent/null -> nullopt
  // An array of exactly n finite numbers into out[0..n).
  void numbers(std::string_view key, double* out, size_t n) const;
  // An array of `rows` arrays of `cols` finite numbers into out[0..rows*cols), row-major.
  void matrix(std::string_view key, double* out, size_t rows, size_t cols) const;

  // Records an error about `key` of this view (if none is recorded yet):
  // "<file>: key "<path>" <what> (line L)".
  void bad_value(std::string_view key, const std::string& what,
                 IoError code = IoError::BadValue) const;

  bool ok() const { return !st_->failed; }
  IoStatus status() const;
  const std::string& file() const { return st_->file; }

 private:
  // The dotted path of a view (truncated beyond its capacity).
  struct KeyPath {
    char text[64] = "";
    void fit(int written);  // after snprintf into text: a truncated path ends in "..."
  };
  JsonFields(const JsonFields& parent, const JsonValue* node, const KeyPath& path)
      : owner_(parent.owner_), st_(parent.st_), node_(node), path_(path) {}

  KeyPath child_path(std::string_view key) const;
  // The member `key` of the required type; nullptr after recording an error.
  const JsonValue* require(std::string_view key, JsonValue::Type type) const;
  void record(IoError code, std::string message) const;

  std::shared_ptr<State> owner_;  // the state of a document made from a path, else null
  State* st_;
  const JsonValue* node_ = nullptr;  // nullptr: an empty view after an error
  KeyPath path_;
};

}  // namespace core::io
