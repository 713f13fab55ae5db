#pragma once
/// A small XML tokenizer for VTK XML files (.vtu, .vtp), held in memory: elements with
/// attributes, their direct text, and the byte offset of each element for error lines.
/// Parsing stops at <AppendedData>: what follows its '_' is raw or base64 data, not XML.
#include "io/vtk_common.h"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ecgtwin::io::vtk {

struct XmlElement {
  std::string_view name;
  std::vector<std::pair<std::string_view, std::string>> attrs; ///< values entity-decoded
  int parent = -1;
  std::vector<int> children;
  std::vector<std::string_view> text; ///< direct character data (CDATA included)
  size_t pos = 0;                     ///< byte offset of '<'

  /// Attribute value or nullptr.
  const std::string* attr(std::string_view key) const;
};

struct XmlDoc {
  std::vector<XmlElement> elements; ///< elements[0] is the root
  /// Offset of the first byte after AppendedData's '_' (npos when there is none).
  size_t appended = std::string_view::npos;
  std::string appended_encoding; ///< "raw" or "base64"
  size_t appended_pos = 0;       ///< offset of the <AppendedData> element

  /// Children of element `e` named `name`.
  std::vector<int> children(int e, std::string_view name) const;
};

/// Parses the document; throws FormatError (file:line) on malformed XML, a missing root or
/// unclosed elements (a truncated file).
XmlDoc parse_xml(const Where& w);

/// Escapes &, <, >, " for an attribute value.
std::string xml_escape(std::string_view s);

} // namespace ecgtwin::io::vtk
