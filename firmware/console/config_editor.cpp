#include "firmware/console/config_editor.hpp"

#include "core/common/strings.hpp"
#include "firmware/config/config_loader.hpp"
#include "firmware/storage/atomic_file.hpp"

namespace firmware::console {

using core::fail;
using firmware::config::ConfigError;

firmware::config::ConfigResult<firmware::config::Config> ConfigEditor::build(const core::config::IniDocument& site) const {
  const core::config::IniDocument* docs[] = {&board_, &site};
  return firmware::config::build_config(
      std::span<const core::config::IniDocument* const>(has_board_ ? docs : docs + 1, has_board_ ? 2 : 1));
}

firmware::config::ConfigStatus ConfigEditor::load(const std::filesystem::path& board_file,
                                              const std::filesystem::path& site_file) {
  has_board_ = !board_file.empty();
  if (has_board_) {
    auto b = core::config::IniDocument::load(board_file);
    if (!b) return firmware::config::from_ini(b.error());
    board_ = std::move(b.value());
  }
  auto s = core::config::IniDocument::load(site_file);
  if (!s) return firmware::config::from_ini(s.error());
  auto c = build(s.value());
  if (!c) return c.error();
  site_ = std::move(s.value());
  site_path_ = site_file;
  config_ = std::move(c.value());
  return {};
}

firmware::config::ConfigStatus ConfigEditor::set(std::string_view key, std::string_view value) {
  const size_t dot = key.find('.');
  if (dot == std::string_view::npos)
    return fail(ConfigError::UnknownKey, core::strprintf("'%.*s' is not SECTION.KEY (see 'config show')",
                                                          int(key.size()), key.data()));
  const std::string_view section = key.substr(0, dot), name = key.substr(dot + 1);
  if (value.find('#') != std::string_view::npos || value.find('\n') != std::string_view::npos)
    return fail(ConfigError::BadValue, "a value cannot contain '#' or a line break");
  if (auto st = firmware::config::check_value(section, name, value); !st) return st;
  core::config::IniDocument site = site_;
  site.set(section, name, value);
  auto c = build(site);
  if (!c) return c.error();
  if (auto st = storage::write_file_atomic(site_path_.c_str(), site.text()); !st)
    return fail(ConfigError::Unreadable, st.message());
  site_ = std::move(site);
  config_ = std::move(c.value());
  return {};
}

}  // namespace firmware::console
