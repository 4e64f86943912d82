// libFuzzer target for the JobXML reader (core/io/xml_reader + jobxml): the input is parsed
// whole and again fed in chunks whose sizes come from the input's first byte; both must give
// the same outcome (the reader is streaming: chunk borders must not matter). What parses is
// mapped to an epoch (the files it names do not exist: a clear error, never a crash).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/io/jobxml.hpp"

namespace {

core::io::IoResult<core::io::JobXml> parse(std::string_view text, size_t chunk) {
  core::io::JobXmlParser parser("fuzz.jxl");
  for (size_t i = 0; i < text.size(); i += chunk)
    if (auto st = parser.feed(text.substr(i, chunk)); !st) return st.error();
  return parser.finish();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto whole = parse(text, text.size() ? text.size() : 1);
  auto pieces = parse(text, size ? 1 + data[0] % 13 : 1);
  if (whole.ok() != pieces.ok() || (!whole.ok() && whole.message() != pieces.message())) {
    std::fprintf(stderr, "chunked parse differs: %s | %s\n", whole.ok() ? "ok" : whole.message().c_str(),
                 pieces.ok() ? "ok" : pieces.message().c_str());
    std::abort();
  }
  if (!whole) {
    if (whole.message().empty()) std::abort();
    return 0;
  }
  auto meta = core::io::jobxml_epoch_meta(*whole, "/nonexistent-rgbdmon-fuzz");
  if (!meta && meta.message().empty()) std::abort();
  return 0;
}
