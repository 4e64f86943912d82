#pragma once
// The appliance's configuration as the console sees it: the board file and the site file
// (firmware/config/config_loader.hpp), the validated Config, and `config set`, which changes
// one key of the site file, re-validates the whole configuration and only then writes
// the site file (atomically, comments kept). On any error nothing changes.
#include <filesystem>
#include <string_view>

#include "firmware/config/config.hpp"
#include "firmware/config/config_error.hpp"
#include "core/config/ini_document.hpp"

namespace firmware::console {

class ConfigEditor {
 public:
  // board_file may be empty (the site file then holds everything).
  firmware::config::ConfigStatus load(const std::filesystem::path& board_file, const std::filesystem::path& site_file);

  const firmware::config::Config& config() const { return config_; }
  const std::filesystem::path& site_file() const { return site_path_; }

  // key is "section.key" as printed by `config show`.
  firmware::config::ConfigStatus set(std::string_view key, std::string_view value);

 private:
  firmware::config::ConfigResult<firmware::config::Config> build(const core::config::IniDocument& site) const;

  std::filesystem::path site_path_;
  bool has_board_ = false;
  core::config::IniDocument board_, site_;
  firmware::config::Config config_;
};

}  // namespace firmware::console
