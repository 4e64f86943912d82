#pragma once
// One configuration file in the rgbdmon INI format (docs/config.md):
//
//   # comment            (also "; comment"; " #" after a value starts a comment)
//   [section]
//   key = value
//
// Sections and keys are lower-case [a-z0-9_]; values are the text after '=', trimmed.
// A key may repeat (lists such as [station] point). The document keeps the file's lines, so
// set() changes one value and text() writes the file back with its comments intact.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/config/ini_error.hpp"

namespace core::config {

class IniDocument {
 public:
  struct Entry {
    std::string section;
    std::string key;
    std::string value;
    int line = 0;  // 1-based line in the file
  };

  static constexpr size_t kMaxLine = 512;

  // Syntax errors name the file and the line.
  static IniResult<IniDocument> parse(std::string_view text, std::string file_name);
  static IniResult<IniDocument> load(const std::filesystem::path& file);

  const std::string& file() const { return file_; }
  const std::vector<Entry>& entries() const { return entries_; }
  // The last entry for section/key (the one that counts), or nullptr.
  const Entry* find(std::string_view section, std::string_view key) const;

  // Replaces the value of the last section/key entry, or appends the key to its section
  // (creating the section at the end of the file when it is absent).
  void set(std::string_view section, std::string_view key, std::string_view value);
  // The file's text, one '\n' per line.
  std::string text() const;

 private:
  IniStatus reindex();

  std::string file_;
  std::vector<std::string> lines_;
  std::vector<Entry> entries_;
};

}  // namespace core::config
