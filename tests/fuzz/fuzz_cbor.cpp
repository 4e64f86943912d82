// libFuzzer target for the rgbdmon/1 and 1.1 CBOR records: peek_kind, the four record
// decoders (summary, points, geometry, command) and the
// generic reader's skip over the whole input. A record that decodes is encoded again and
// must decode again (the decoder accepts nothing the encoder cannot write).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "core/wire/cbor_reader.hpp"
#include "core/wire/geometry_codec.hpp"
#include "core/wire/record_codec.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", what, message.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace core::wire;
  const std::span<const uint8_t> in(data, size);
  static core::BoundedVector<RecordPoint> points(64), points_again(64);
  static std::array<uint8_t, 65536> buf;  // more than any re-encoding of -max_len input

  (void)peek_kind(in);

  EpochSummary s;
  if (decode_summary(in, s)) {
    auto n = encode_summary(s, buf);
    if (!n) fail("encode_summary of a decoded summary", n.message());
    EpochSummary again;
    if (auto st = decode_summary(std::span(buf.data(), *n), again); !st)
      fail("decode_summary of a re-encoded summary", st.message());
  }

  PointsHeader h;
  if (decode_points(in, h, points)) {
    auto n = encode_points(h, std::span(points.data(), points.size()), buf);
    if (!n) fail("encode_points of decoded points", n.message());
    PointsHeader h2;
    if (auto st = decode_points(std::span(buf.data(), *n), h2, points_again); !st)
      fail("decode_points of re-encoded points", st.message());
  }

  static core::BoundedVector<ReferencePoint> geometry(64), geometry_again(64);
  GeometryHeader g;
  std::span<const uint8_t> thumb;
  if (decode_geometry(in, g, geometry, thumb)) {
    auto n = encode_geometry(g, std::span(geometry.data(), geometry.size()), thumb, buf);
    if (!n) fail("encode_geometry of decoded geometry", n.message());
    GeometryHeader g2;
    std::span<const uint8_t> thumb2;
    if (auto st = decode_geometry(std::span(buf.data(), *n), g2, geometry_again, thumb2); !st)
      fail("decode_geometry of re-encoded geometry", st.message());
  }

  Command c;
  if (decode_command(in, c)) {
    auto n = encode_command(c, buf);
    if (!n) fail("encode_command of a decoded command", n.message());
    Command c2;
    if (auto st = decode_command(std::span(buf.data(), *n), c2); !st)
      fail("decode_command of a re-encoded command", st.message());
  }

  CborReader reader(in);
  while (!reader.at_end() && reader.skip("item")) {
  }
  return 0;
}
