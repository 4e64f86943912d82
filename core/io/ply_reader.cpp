// .ply: ascii and binary_little_endian (binary_big_endian is Unsupported). The "vertex"
// element must have scalar x, y, z properties of any PLY type; its other properties and all
// other elements (before or after it, with scalar or list properties) are skipped. The data
// must hold exactly what the header announces (ascii: one line per element instance).
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>

#include "core/io/cloud_readers.hpp"
#include "core/io/line_reader.hpp"
#include "core/io/little_endian.hpp"

namespace core::io {

namespace {

enum class PlyType : uint8_t { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

struct PlyProperty {
  std::string_view name;
  PlyType type = PlyType::Float32;  // the value type (the item type of a list)
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;
};

struct PlyElement {
  static constexpr int kMaxProperties = 32;
  std::string_view name;
  size_t count = 0;
  int n_props = 0;
  std::array<PlyProperty, kMaxProperties> props;
};

struct PlyHeader {
  static constexpr int kMaxElements = 16;
  enum class Format { Ascii, BinaryLE } format = Format::Ascii;
  int n_elements = 0;
  std::array<PlyElement, kMaxElements> elements;
  int vertex = -1;            // index of the vertex element
  int xyz[3] = {-1, -1, -1};  // property indices of x, y, z in it
  size_t data_offset = 0;     // first byte after end_header
  size_t data_line = 0;       // line number of the first data line (ascii)
};

size_t type_size(PlyType t) {
  static constexpr size_t kSize[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return kSize[static_cast<int>(t)];
}

bool parse_type(std::string_view s, PlyType& t) {
  struct Name {
    std::string_view a, b;
    PlyType t;
  };
  static constexpr Name kNames[] = {
      {"char", "int8", PlyType::Int8},        {"uchar", "uint8", PlyType::Uint8},
      {"short", "int16", PlyType::Int16},     {"ushort", "uint16", PlyType::Uint16},
      {"int", "int32", PlyType::Int32},       {"uint", "uint32", PlyType::Uint32},
      {"float", "float32", PlyType::Float32}, {"double", "float64", PlyType::Float64}};
  for (const Name& n : kNames)
    if (s == n.a || s == n.b) return t = n.t, true;
  return false;
}

// Whitespace-separated words of a header line.
size_t split_words(std::string_view line, std::string_view* words, size_t max) {
  size_t n = 0, p = 0;
  while (n < max) {
    p = line.find_first_not_of(" \t", p);
    if (p == std::string_view::npos) break;
    const size_t e = std::min(line.find_first_of(" \t", p), line.size());
    words[n++] = line.substr(p, e - p);
    p = e;
  }
  return n;
}

IoStatus parse_header(FileName file, std::string_view data, PlyHeader& h) {
  LineReader lines(data);
  std::string_view line;
  if (!lines.next(line) || line != "ply")
    return fail(IoError::Parse, strprintf("%s:1: not a PLY file (no \"ply\" magic)", file.c_str()));
  bool have_format = false;
  auto err = [&](IoError code, const std::string& what) {
    return line_error(code, file, lines.line_no(), what);
  };
  while (lines.next(line)) {
    std::string_view w[6];
    const size_t n = split_words(line, w, 6);
    if (n == 0 || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (!have_format) return err(IoError::Parse, "no format line before end_header");
      if (h.vertex < 0) return err(IoError::MissingKey, "no \"vertex\" element");
      const char* axis[3] = {"x", "y", "z"};
      for (int i = 0; i < 3; ++i)
        if (h.xyz[i] < 0)
          return err(IoError::MissingKey,
                     strprintf("the vertex element has no property \"%s\"", axis[i]));
      h.data_offset = lines.offset();
      h.data_line = lines.line_no() + 1;
      return {};
    }
    if (w[0] == "format") {
      if (n != 3) return err(IoError::Parse, "expected \"format <type> <version>\"");
      if (w[1] == "ascii")
        h.format = PlyHeader::Format::Ascii;
      else if (w[1] == "binary_little_endian")
        h.format = PlyHeader::Format::BinaryLE;
      else if (w[1] == "binary_big_endian")
        return err(IoError::Unsupported, "binary_big_endian PLY is not supported");
      else
        return err(IoError::Parse,
                   strprintf("unknown PLY format \"%.*s\"", int(w[1].size()), w[1].data()));
      have_format = true;
    } else if (w[0] == "element") {
      double count = -1;
      NumberFields f(n == 3 ? w[2] : std::string_view());
      if (n != 3 || f.read(&count, 1) != 1 || count < 0 || count > 1e15 ||
          count != static_cast<double>(static_cast<size_t>(count)))
        return err(IoError::Parse, "expected \"element <name> <count>\"");
      if (h.n_elements == PlyHeader::kMaxElements)
        return err(IoError::Unsupported,
                   strprintf("more than %d elements", PlyHeader::kMaxElements));
      PlyElement& e = h.elements[h.n_elements++];
      e.name = w[1];
      e.count = static_cast<size_t>(count);
      if (e.name == "vertex") {
        if (h.vertex >= 0) return err(IoError::Parse, "a second \"vertex\" element");
        h.vertex = h.n_elements - 1;
      }
    } else if (w[0] == "property") {
      if (h.n_elements == 0) return err(IoError::Parse, "property before any element");
      PlyElement& e = h.elements[h.n_elements - 1];
      if (e.n_props == PlyElement::kMaxProperties)
        return err(IoError::Unsupported,
                   strprintf("more than %d properties", PlyElement::kMaxProperties));
      PlyProperty p;
      const bool list = n == 5 && w[1] == "list";
      if (list ? !(parse_type(w[2], p.count_type) && parse_type(w[3], p.type))
               : !(n == 3 && parse_type(w[1], p.type)))
        return err(IoError::Parse,
                   "expected \"property <type> <name>\" or \"property list "
                   "<count type> <item type> <name>\" with a PLY type");
      p.is_list = list;
      p.name = w[n - 1];
      if (h.vertex == h.n_elements - 1) {
        const char* axis[3] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
          if (p.name == axis[i]) {
            if (list) return err(IoError::Unsupported, "vertex coordinates as a list property");
            h.xyz[i] = e.n_props;
          }
      }
      e.props[e.n_props++] = p;
    } else {
      return err(IoError::Parse,
                 strprintf("unknown header line \"%.*s\"", int(line.size()), line.data()));
    }
  }
  return fail(IoError::Truncated,
              strprintf("%s: file ends inside the header (no end_header)", file.c_str()));
}

double load(PlyType t, const unsigned char* p) {
  switch (t) {
    case PlyType::Int8: return static_cast<int8_t>(p[0]);
    case PlyType::Uint8: return p[0];
    case PlyType::Int16: return load_le<int16_t>(p);
    case PlyType::Uint16: return load_le<uint16_t>(p);
    case PlyType::Int32: return load_le<int32_t>(p);
    case PlyType::Uint32: return load_le<uint32_t>(p);
    case PlyType::Float32: return load_le<float>(p);
    case PlyType::Float64: return load_le<double>(p);
  }
  return 0;
}

IoStatus read_binary(FileName file, std::string_view data, const PlyHeader& h,
                     PointCloud& out) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const size_t end = data.size();
  size_t pos = h.data_offset;
  auto truncated = [&](const PlyElement& e, size_t i) {
    return fail(IoError::Truncated,
                strprintf("%s: byte %zu: file ends inside %.*s %zu of %zu", file.c_str(), pos,
                          int(e.name.size()), e.name.data(), i, e.count));
  };
  for (int ei = 0; ei < h.n_elements; ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool is_vertex = ei == h.vertex;
    if (e.n_props == 0) continue;  // records of no bytes: nothing to read, however many
    for (size_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      const size_t record = pos;
      for (int pi = 0; pi < e.n_props; ++pi) {
        const PlyProperty& p = e.props[pi];
        size_t items = 1;
        if (p.is_list) {
          if (end - pos < type_size(p.count_type)) return truncated(e, i);
          const double c = load(p.count_type, bytes + pos);
          if (!(c >= 0))
            return fail(IoError::Parse,
                        strprintf("%s: byte %zu: negative list count", file.c_str(), pos));
          // A float count beyond the file's bytes would not convert to size_t.
          if (c > static_cast<double>(end - pos)) return truncated(e, i);
          items = static_cast<size_t>(c);
          pos += type_size(p.count_type);
        }
        if (items > (end - pos) / type_size(p.type)) return truncated(e, i);
        const size_t sz = items * type_size(p.type);
        if (is_vertex)
          for (int a = 0; a < 3; ++a)
            if (pi == h.xyz[a]) xyz[a] = load(p.type, bytes + pos);
        pos += sz;
      }
      if (!is_vertex) continue;
      if (!(std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2])))
        return fail(IoError::Parse,
                    strprintf("%s: byte %zu: vertex %zu is not finite", file.c_str(), record, i));
      if (!push_world(out, xyz[0], xyz[1], xyz[2]))
        return fail(IoError::CapacityExceeded,
                    strprintf("%s: byte %zu: more points than the reserved capacity of %zu",
                              file.c_str(), record, out.points.capacity()));
    }
  }
  if (pos != end)
    return fail(IoError::Parse, strprintf("%s: byte %zu: %zu bytes after the last element the "
                                          "header announces",
                                          file.c_str(), pos, end - pos));
  return {};
}

IoStatus read_ascii(FileName file, std::string_view data, const PlyHeader& h,
                    PointCloud& out) {
  LineReader lines(data.substr(h.data_offset), h.data_line);
  std::string_view line;
  for (int ei = 0; ei < h.n_elements; ++ei) {
    const PlyElement& e = h.elements[ei];
    const bool is_vertex = ei == h.vertex;
    for (size_t i = 0; i < e.count; ++i) {
      if (!lines.next_content(line))
        return line_error(IoError::Truncated, file, lines.line_no() + 1,
                          strprintf("file ends after %zu of %zu %.*s lines", i, e.count,
                                    int(e.name.size()), e.name.data()));
      NumberFields f(line);
      double xyz[3] = {0, 0, 0};
      for (int pi = 0; pi < e.n_props; ++pi) {
        const PlyProperty& p = e.props[pi];
        double v = 0, items = 1;
        if (p.is_list && (f.next(items) != NumberFields::Got::Number || items < 0 || items > 1e9 ||
                          items != std::floor(items)))
          return line_error(IoError::Parse, file, lines.line_no(), "expected a list count");
        for (size_t k = 0; k < static_cast<size_t>(items); ++k)
          if (f.next(v) != NumberFields::Got::Number)
            return line_error(IoError::Parse, file, lines.line_no(),
                              strprintf("expected %d finite numbers for the properties of %.*s",
                                        e.n_props, int(e.name.size()), e.name.data()));
        if (is_vertex)
          for (int a = 0; a < 3; ++a)
            if (pi == h.xyz[a]) xyz[a] = v;
      }
      if (!f.at_end())
        return line_error(IoError::Parse, file, lines.line_no(), "more values than properties");
      if (is_vertex && !push_world(out, xyz[0], xyz[1], xyz[2]))
        return capacity_error(file, lines.line_no(), out);
    }
  }
  if (lines.next_content(line))
    return line_error(IoError::Parse, file, lines.line_no(),
                      "data after the last element the header announces");
  return {};
}

}  // namespace

IoStatus read_ply(FileName file, std::string_view data, PointCloud& out) {
  PlyHeader h;
  if (auto s = parse_header(file, data, h); !s) return s;
  const size_t n = h.elements[h.vertex].count;
  if (n > out.points.capacity())
    return fail(IoError::CapacityExceeded,
                strprintf("%s: %zu vertices, more than the reserved capacity of %zu", file.c_str(),
                          n, out.points.capacity()));
  announce_points(out, n);
  return h.format == PlyHeader::Format::Ascii ? read_ascii(file, data, h, out)
                                              : read_binary(file, data, h, out);
}

}  // namespace core::io
