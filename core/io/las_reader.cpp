// .las: ASPRS LAS 1.0–1.4, point data formats 0–10. parse_las_header() checks the header,
// the (E)VLRs and that every announced point record is in the file; here each record's
// X, Y, Z (int32 at bytes 0, 4, 8 in every format; the rest of the record, extra bytes
// included, skipped) becomes integer * scale + offset in double, stored as a float offset
// from out.origin like every other reader.
#include "core/io/cloud_readers.hpp"
#include "core/io/las_header.hpp"
#include "core/io/little_endian.hpp"

namespace core::io {

IoStatus read_las(FileName file, std::string_view data, PointCloud& out) {
  auto h = parse_las_header(file.c_str(), data);
  if (!h) return h.error();
  if (h->points > out.points.capacity())
    return fail(IoError::CapacityExceeded,
                strprintf("%s: byte %zu: %llu points, more than the reserved capacity of %zu",
                          file.c_str(), h->count_field,
                          static_cast<unsigned long long>(h->points), out.points.capacity()));
  announce_points(out, h->points);
  const auto* p = reinterpret_cast<const unsigned char*>(data.data()) + h->point_offset;
  for (uint64_t i = 0; i < h->points; ++i, p += h->record_length) {
    const double x = h->world(0, load_le<int32_t>(p));
    const double y = h->world(1, load_le<int32_t>(p + 4));
    const double z = h->world(2, load_le<int32_t>(p + 8));
    if (!push_world(out, x, y, z))
      return fail(IoError::CapacityExceeded,
                  strprintf("%s: byte %zu: more points than the reserved capacity of %zu",
                            file.c_str(), h->point_offset + static_cast<size_t>(i) * h->record_length,
                            out.points.capacity()));
  }
  return {};
}

}  // namespace core::io
