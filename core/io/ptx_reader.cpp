// .ptx (Leica): one or more scans, each a header of 10 lines -- columns, rows, scanner
// position (3 numbers), scanner axes (3 lines of 3), the 4x4 pose (4 lines of 4, row-major,
// the last row the translation) -- then rows * columns lines "x y z intensity [r g b]" in
// the scanner frame. p_world = [x y z 1] * M. "0 0 0" marks a missing return and is skipped.
#include <Eigen/Core>

#include "core/io/cloud_readers.hpp"
#include "core/io/line_reader.hpp"

namespace core::io {

namespace {

// One header line of exactly n numbers into v; an error names the line and what it holds.
IoStatus header_line(FileName file, LineReader& lines, double* v, int n,
                     const char* what) {
  std::string_view line;
  if (!lines.next_content(line))
    return line_error(IoError::Truncated, file, lines.line_no() + 1,
                      strprintf("file ends inside a scan header, expected the %s", what));
  NumberFields f(line);
  if (f.read(v, n) != n || !f.at_end())
    return line_error(IoError::Parse, file, lines.line_no(),
                      strprintf("expected the %s (%d numbers)", what, n));
  return {};
}

bool is_count(double d) {
  return d >= 0 && d <= 1e9 && d == static_cast<double>(static_cast<long>(d));
}

}  // namespace

IoStatus read_ptx(FileName file, std::string_view data, PointCloud& out) {
  LineReader lines(data);
  std::string_view line;
  if (!lines.next_content(line))
    return fail(IoError::Truncated,
                strprintf("%s: empty file, expected a PTX header", file.c_str()));
  size_t n = 0, header_end = 0;  // the scan being read
  do {
    // Columns: the line just read; the rest of the header follows.
    double cols = 0, rows = 0;
    NumberFields fc(line);
    if (fc.read(&cols, 1) != 1 || !fc.at_end() || !is_count(cols))
      return line_error(IoError::Parse, file, lines.line_no(),
                        header_end == 0
                            ? std::string("expected the number of columns of a scan (one integer)")
                            : strprintf("expected a new scan header: more points than the %zu "
                                        "announced by the header ending on line %zu",
                                        n, header_end));
    if (auto s = header_line(file, lines, &rows, 1, "number of rows"); !s) return s;
    if (!is_count(rows))
      return line_error(IoError::Parse, file, lines.line_no(),
                        "expected the number of rows (one integer)");
    double v[4];
    if (auto s = header_line(file, lines, v, 3, "scanner position"); !s) return s;
    for (int i = 0; i < 3; ++i)
      if (auto s = header_line(file, lines, v, 3, "scanner axis"); !s) return s;
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      if (auto s = header_line(file, lines, v, 4, "pose matrix row"); !s) return s;
      m.row(r) << v[0], v[1], v[2], v[3];
    }
    const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
    const Eigen::RowVector3d t = m.block<1, 3>(3, 0);
    n = static_cast<size_t>(cols) * static_cast<size_t>(rows);
    header_end = lines.line_no();
    for (size_t i = 0; i < n; ++i) {
      if (!lines.next_content(line))
        return line_error(IoError::Truncated, file, lines.line_no() + 1,
                          strprintf("file ends after %zu of the %zu points of the scan whose "
                                    "header ends on line %zu",
                                    i, n, header_end));
      double p[8];
      NumberFields f(line);
      const int k = f.read(p, 8);
      if (k != 4 && k != 7)
        return line_error(IoError::Parse, file, lines.line_no(),
                          "expected \"x y z intensity [r g b]\"");
      if (p[0] == 0 && p[1] == 0 && p[2] == 0) continue;  // no return
      const Eigen::RowVector3d w = Eigen::RowVector3d(p[0], p[1], p[2]) * rot + t;
      if (!push_world(out, w.x(), w.y(), w.z())) return capacity_error(file, lines.line_no(), out);
    }
  } while (lines.next_content(line));
  return {};
}

}  // namespace core::io
