#pragma once
// XmlReader: a small streaming (SAX-like) XML 1.0 reader for outside input (Trimble
// JobXML exports). It is fed bytes in chunks of any size and calls an XmlHandler for each
// start tag (with its attributes), run of character data and end tag. It checks
// well-formedness (matching tags, one root, attribute syntax, entity references) and
// enforces limits (nesting depth, name, text-run and attribute sizes); it never expands
// DTD entities (a DOCTYPE is skipped, internal subset included), so no entity bomb.
// Supported: the XML declaration and processing instructions (skipped), comments, CDATA
// sections, the five predefined entities and numeric character references (as UTF-8), a
// UTF-8 byte-order mark. Errors are IoError::Parse with "<source>:<line>:<column>: what
// (in <a/b/c>)" naming the element path; after an error the reader stays failed.
// Buffers are reserved in the constructor from the limits; feeding does not allocate.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/io_error.hpp"

namespace core::io {

struct XmlAttribute {
  std::string_view name, value;  // value with references replaced
};

// Each call returns false to stop the reader (the handler found an error of its own): the
// reader then fails at once, so what the handler saw does not depend on the chunking.
class XmlHandler {
 public:
  virtual ~XmlHandler() = default;
  virtual bool start_element(std::string_view name, std::span<const XmlAttribute> attributes) = 0;
  virtual bool end_element(std::string_view name) = 0;
  // Character data of the innermost open element; a long run may come in several pieces.
  virtual bool text(std::string_view chars) = 0;
};

struct XmlLimits {
  size_t max_depth = 64;
  size_t max_name = 128;         // element and attribute names
  size_t max_text = 4096;        // one attribute value; text is delivered in pieces of this
  size_t max_attributes = 32;    // per element
};

class XmlReader {
 public:
  XmlReader(XmlHandler& handler, std::string source, XmlLimits limits = {});

  // The next bytes of the document.
  IoStatus feed(std::string_view bytes);
  // The end of the document: fails if it is incomplete (open elements, no root).
  IoStatus finish();

  size_t line() const { return line_; }  // 1-based line of the byte last read
  // Fails the reader from the handler's side (a bad value); the message gets the position.
  core::Error<IoError> error(IoError code, const std::string& what) const;

 private:
  enum class State : std::uint8_t {
    Text, TagOpen, Markup, Comment, CData, Doctype, Pi, StartName, InTag, AttrName, AfterAttrName,
    BeforeValue, AttrValue, EmptyClose, EndName, EndSpace, Reference
  };
  IoStatus step(char c);
  IoStatus fail(const std::string& what);
  IoStatus handler_stopped();
  IoStatus text_byte(char c);
  IoStatus flush_text();
  IoStatus emit_start();
  IoStatus emit_end();
  IoStatus resolve_reference();
  static bool append(std::string& to, char c, size_t limit);

  XmlHandler& h_;
  std::string source_;
  XmlLimits lim_;
  State state_ = State::Text;
  State ref_return_ = State::Text;  // where a reference (&...;) goes back to
  bool failed_ = false;
  bool root_seen_ = false;
  size_t line_ = 1, column_ = 0, offset_ = 0;
  char quote_ = 0;
  int bracket_ = 0;                 // DOCTYPE internal subset depth
  std::string tail_;                // last bytes seen in comments/CDATA/PI/markup
  std::string name_, text_, ref_;
  std::string attr_names_, attr_values_;  // concatenated; attr_ends_ marks the ends
  std::vector<std::pair<size_t, size_t>> attr_ends_;
  std::vector<XmlAttribute> attrs_;
  std::vector<std::string> open_;   // element stack (max_depth names, reserved)
  size_t depth_ = 0;                // open elements
  std::string failure_;             // the first error, repeated by later calls
};

}  // namespace core::io
