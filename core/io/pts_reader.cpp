// .pts: a line with the point count, then that many lines "x y z [intensity [r g b]]". Files
// that concatenate several such blocks (one per scan) are read block after block.
#include "core/io/cloud_readers.hpp"
#include "core/io/line_reader.hpp"

namespace core::io {

IoStatus read_pts(FileName file, std::string_view data, PointCloud& out) {
  LineReader lines(data);
  std::string_view line;
  if (!lines.next_content(line))
    return fail(IoError::Truncated,
                strprintf("%s: empty file, expected a point count", file.c_str()));
  size_t n = 0, count_line = 0;  // the block being read
  do {
    double count = 0;
    NumberFields header(line);
    if (header.read(&count, 1) != 1 || !header.at_end() || count < 0 || count > 1e15 ||
        count != static_cast<double>(static_cast<size_t>(count)))
      return line_error(
          IoError::Parse, file, lines.line_no(),
          count_line == 0
              ? std::string("expected the point count (one integer)")
              : strprintf("more points than the %zu announced on line %zu", n, count_line));
    n = static_cast<size_t>(count);
    count_line = lines.line_no();
    if (out.points.size() + n > out.points.capacity()) return capacity_error(file, count_line, out);
    for (size_t i = 0; i < n; ++i) {
      if (!lines.next_content(line))
        return line_error(IoError::Truncated, file, lines.line_no() + 1,
                          strprintf("file ends after %zu of the %zu points announced on line %zu",
                                    i, n, count_line));
      double v[8];
      NumberFields f(line);
      const int k = f.read(v, 8);
      if (k < 3 || k > 7)
        return line_error(IoError::Parse, file, lines.line_no(),
                          strprintf("expected \"x y z [intensity [r g b]]\" (point %zu of the %zu "
                                    "announced on line %zu)",
                                    i + 1, n, count_line));
      if (!push_world(out, v[0], v[1], v[2])) return capacity_error(file, lines.line_no(), out);
    }
  } while (lines.next_content(line));
  return {};
}

}  // namespace core::io
