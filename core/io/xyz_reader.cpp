// .xyz / .txt: one point per line, "x y h" and any further columns (ignored); blank lines
// and '#' comment lines are skipped.
#include "core/io/cloud_readers.hpp"
#include "core/io/line_reader.hpp"

namespace core::io {

IoStatus read_xyz(FileName file, std::string_view data, PointCloud& out) {
  LineReader lines(data);
  std::string_view line;
  while (lines.next_content(line, /*comments=*/true)) {
    double p[3];
    NumberFields f(line);
    const int n = f.read(p, 3);
    if (n != 3)
      return line_error(IoError::Parse, file, lines.line_no(),
                        "expected \"x y h\" (three finite numbers)");
    if (!push_world(out, p[0], p[1], p[2])) return capacity_error(file, lines.line_no(), out);
  }
  return {};
}

}  // namespace core::io
