// libFuzzer target for the configuration: the input is a site file, parsed as INI and built
// on top of the simulated board's board.conf (read once from the source tree), so that the
// schema's validation of every section is reached. A document that parses is written back
// with text() and must parse again to the same entries; a configuration that builds is
// rendered.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "firmware/config/config_loader.hpp"
#include "core/config/ini_document.hpp"

namespace {

using core::config::IniDocument;

const IniDocument& board_file() {
  static const IniDocument doc = [] {
    auto d = IniDocument::load(RGBDMON_SOURCE_DIR "/board/sim/board.conf");
    if (!d) {
      std::fprintf(stderr, "%s\n", d.message().c_str());
      std::abort();
    }
    return *d;
  }();
  return doc;
}

void check_rewrite(const IniDocument& doc) {
  auto again = IniDocument::parse(doc.text(), "rewritten.conf");
  bool same = again && again->entries().size() == doc.entries().size();
  for (size_t i = 0; same && i < doc.entries().size(); ++i) {
    const auto &a = doc.entries()[i], &b = again->entries()[i];
    same = a.section == b.section && a.key == b.key && a.value == b.value;
  }
  if (!same) {
    std::fprintf(stderr, "INI text() does not parse back to the same entries:\n%s\n", doc.text().c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace firmware::config;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto site = IniDocument::parse(text, "fuzz.conf");
  if (!site) {
    if (site.message().empty()) __builtin_trap();
    return 0;
  }
  check_rewrite(*site);
  const IniDocument* docs[] = {&board_file(), &*site};
  auto config = build_config(docs);
  if (config) (void)render_config(*config);
  for (const auto& e : site->entries()) (void)check_value(e.section, e.key, e.value);
  return 0;
}
