#pragma once
// Loading and validating the configuration. Files are read in order and a later file
// overrides an earlier one key by key: the board file (board/<name>/board.conf: devices,
// GPIO lines, capacities) first, then the site file. Every value is checked against the
// schema; an error names the file, the line and the field, and says what is allowed.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/config/ini_document.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_error.hpp"

namespace firmware::config {

using core::config::IniDocument;  // the INI syntax is core's; the schema is this module's

ConfigResult<Config> build_config(std::span<const IniDocument* const> docs);
ConfigResult<Config> load_config(std::span<const std::filesystem::path> files);

// Checks one value for a field without a document (for `config set`): the error names
// "[section] key" and the allowed range.
ConfigStatus check_value(std::string_view section, std::string_view key, std::string_view value);

// "section.key = value" for every field and then every control point, in schema order.
std::vector<std::string> render_config(const Config& c);

}  // namespace firmware::config
