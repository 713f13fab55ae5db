#include "io/gmsh_read.h"

#include "core/errors.h"
#include "io/formats_binary.h"
#include "io/formats_text.h"

#include <climits>
#include <cmath>

namespace ecgtwin::io {

std::pair<int, int> msh_element_info(int type) {
  switch (type) {
    case 1: return {2, 1};   case 2: return {3, 2};   case 3: return {4, 2};
    case 4: return {4, 3};   case 5: return {8, 3};   case 6: return {6, 3};
    case 7: return {5, 3};   case 8: return {3, 1};   case 9: return {6, 2};
    case 10: return {9, 2};  case 11: return {10, 3}; case 12: return {27, 3};
    case 13: return {18, 3}; case 14: return {14, 3}; case 15: return {1, 0};
    case 16: return {8, 2};  case 17: return {20, 3}; case 18: return {15, 3};
    case 19: return {13, 3}; case 20: return {9, 2};  case 21: return {10, 2};
    case 22: return {12, 2}; case 23: return {15, 2}; case 24: return {15, 2};
    case 25: return {21, 2}; case 26: return {4, 1};  case 27: return {5, 1};
    case 28: return {6, 1};  case 29: return {20, 3}; case 30: return {35, 3};
    case 31: return {56, 3}; case 92: return {64, 3}; case 93: return {125, 3};
    default: return {0, -1};
  }
}

std::string msh_element_name(int type) {
  static const char* shapes[] = {"point", "line", "surface element", "volume element"};
  const auto [n, dim] = msh_element_info(type);
  std::string shape = dim < 0 ? "unknown element" : shapes[dim];
  if (type == 2 || type == 9 || (type >= 20 && type <= 25)) shape = "triangle";
  if (type == 3 || type == 10 || type == 16) shape = "quadrangle";
  if (type == 4 || type == 11 || (type >= 29 && type <= 31)) shape = "tetrahedron";
  if (type == 5 || type == 12 || type == 17 || type >= 92) shape = "hexahedron";
  if (type == 6 || type == 13 || type == 18) shape = "prism";
  if (type == 7 || type == 14 || type == 19) shape = "pyramid";
  return (n ? std::to_string(n) + "-node " : std::string()) + shape + " (type " +
         std::to_string(type) + ")";
}

namespace {

/// Reads numbers either as ASCII tokens or as binary values, from one shared position.
class MshStream {
public:
  MshStream(const std::string& path, const std::string& data)
      : text_(path, data), bin_(path, data) {}

  TextScanner& text() { return text_; }
  void set_binary(bool binary, int size_bytes, bool swap) {
    binary_ = binary;
    size_bytes_ = size_bytes;
    bin_.set_swap(swap);
  }
  bool binary() const { return binary_; }
  /// Enter the data of a section whose header token was just read.
  void begin_data() {
    if (!binary_) return;
    text_.skip_line();
    bin_.set_pos(text_.pos());
  }
  void end_data() {
    if (binary_) text_.seek_forward(bin_.pos());
  }
  uint64_t size(const char* what) {
    if (!binary_) return static_cast<uint64_t>(text_.integer(what, 0));
    return size_bytes_ == 8 ? bin_.get<uint64_t>(what) : bin_.get<uint32_t>(what);
  }
  int integer(const char* what) {
    if (!binary_) return static_cast<int>(text_.integer(what, INT_MIN, INT_MAX));
    return bin_.get<int32_t>(what);
  }
  double real(const char* what) {
    if (!binary_) return text_.real(what);
    const double v = bin_.get<double>(what);
    if (!std::isfinite(v)) {
      bin_.set_pos(bin_.pos() - 8);
      bin_.fail(std::string(what) + " is not a finite number");
    }
    return v;
  }
  /// Guards allocations: `count` records of at least `ascii` / `binary` bytes each.
  void check_count(uint64_t count, size_t ascii, size_t binary, const char* what) {
    if (binary_) bin_.check_count(count, binary, what);
    else if (count > static_cast<uint64_t>(LLONG_MAX)) text_.fail(std::string(what) + " count too large");
    else text_.check_count(static_cast<long long>(count), ascii, what);
  }
  [[noreturn]] void fail(const std::string& message) {
    if (binary_) bin_.fail(message);
    text_.fail(message);
  }
  int size_bytes() const { return size_bytes_; }

private:
  TextScanner text_;
  ByteReader bin_;
  bool binary_ = false;
  int size_bytes_ = 8;
};

void expect_end(MshStream& s, const std::string& name) {
  s.end_data();
  const std::string_view t = s.text().token(("$End" + name).c_str());
  if (t != "$End" + name)
    s.text().fail("expected $End" + name + ", got " + printable(t));
}

void skip_section(MshStream& s, const std::string& name) {
  const std::string end = "$End" + name;
  const std::string_view d = s.text().data();
  size_t at = s.text().pos();
  while (true) {
    at = d.find(end, at);
    if (at == std::string_view::npos) s.text().fail("section $" + name + " has no " + end);
    if (d[at - 1] == '\n') break;
    at += end.size();
  }
  s.text().seek_forward(at + end.size());
}

void read_format(MshStream& s) {
  TextScanner& t = s.text();
  const std::string_view version = t.token("MSH version");
  if (version != "4.1")
    t.fail("MSH version " + printable(version) +
           " is not supported, only 4.1 (save with gmsh -format msh41)");
  const long long type = t.integer("file type (0 ASCII, 1 binary)", 0, 1);
  const long long size = t.integer("data size", 4, 8);
  if (size != 4 && size != 8) t.fail("data size must be 4 or 8, got " + std::to_string(size));
  bool swap = false;
  if (type == 1) {
    t.skip_line();
    ByteReader b(t.path(), t.data(), t.pos());
    const int32_t one = b.get<int32_t>("the binary endianness marker");
    if (one == 1) swap = false;
    else if (byte_swapped(one) == 1) swap = true;
    else b.fail("binary endianness marker is " + std::to_string(one) + ", expected 1");
    t.seek_forward(b.pos());
  }
  s.set_binary(type == 1, static_cast<int>(size), swap);
  const std::string_view end = t.token("$EndMeshFormat");
  if (end != "$EndMeshFormat") t.fail("expected $EndMeshFormat");
}

void read_entities(MshStream& s, MshData& out) {
  s.begin_data();
  uint64_t counts[4];
  for (auto& c : counts) c = s.size("entity count");
  for (int dim = 0; dim < 4; ++dim) {
    s.check_count(counts[dim], 8, 4 + 24 + s.size_bytes(), "entity");
    for (uint64_t i = 0; i < counts[dim]; ++i) {
      const int tag = s.integer("entity tag");
      for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) s.real("entity bounding box");
      const uint64_t nphys = s.size("number of physical tags");
      s.check_count(nphys, 2, 4, "physical tag");
      for (uint64_t p = 0; p < nphys; ++p) {
        const int phys = s.integer("physical tag");
        if (p == 0) out.physical[{dim, tag}] = phys;
      }
      if (dim > 0) {
        const uint64_t nb = s.size("number of bounding entities");
        s.check_count(nb, 2, 4, "bounding entity");
        for (uint64_t b = 0; b < nb; ++b) s.integer("bounding entity tag");
      }
    }
  }
  expect_end(s, "Entities");
}

void read_nodes(MshStream& s, MshData& out) {
  s.begin_data();
  const uint64_t blocks = s.size("number of node blocks");
  const uint64_t total = s.size("number of nodes");
  s.size("minimum node tag");
  s.size("maximum node tag");
  if (total > static_cast<uint64_t>(INT_MAX)) s.fail("more nodes than this reader supports");
  s.check_count(total, 8, 24 + s.size_bytes(), "node");
  s.check_count(blocks, 8, 12 + s.size_bytes(), "node block");
  out.V.resize(static_cast<Eigen::Index>(total), 3);
  out.node_tags.resize(total);
  uint64_t at = 0;
  for (uint64_t b = 0; b < blocks; ++b) {
    const int dim = s.integer("entity dimension");
    s.integer("entity tag");
    const int parametric = s.integer("parametric flag");
    if (parametric != 0 && parametric != 1) s.fail("parametric flag must be 0 or 1");
    const uint64_t n = s.size("number of nodes in block");
    if (n > total - at) s.fail("node blocks hold more nodes than the header's " + std::to_string(total));
    for (uint64_t i = 0; i < n; ++i) out.node_tags[at + i] = s.size("node tag");
    const int extra = parametric ? std::max(0, std::min(dim, 3)) : 0;
    for (uint64_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) out.V(static_cast<Eigen::Index>(at + i), k) = s.real("coordinate");
      for (int k = 0; k < extra; ++k) s.real("parametric coordinate");
    }
    at += n;
  }
  if (at != total)
    s.fail("node blocks hold " + std::to_string(at) + " nodes, the header says " + std::to_string(total));
  expect_end(s, "Nodes");
}

void read_elements(MshStream& s, MshData& out, const MshBlockFilter& keep) {
  s.begin_data();
  const uint64_t blocks = s.size("number of element blocks");
  const uint64_t total = s.size("number of elements");
  s.size("minimum element tag");
  s.size("maximum element tag");
  s.check_count(total, 4, 2 * s.size_bytes(), "element");
  s.check_count(blocks, 8, 12 + s.size_bytes(), "element block");
  uint64_t seen = 0;
  for (uint64_t b = 0; b < blocks; ++b) {
    MshBlock blk;
    blk.dim = s.integer("entity dimension");
    blk.entity = s.integer("entity tag");
    blk.type = s.integer("element type");
    const uint64_t n = s.size("number of elements in block");
    const auto [nodes, dim] = msh_element_info(blk.type);
    const std::string where = "element block " + std::to_string(b) + " (entity " +
                              std::to_string(blk.dim) + "," + std::to_string(blk.entity) + ")";
    if (dim < 0) s.fail(where + ": unknown element type " + std::to_string(blk.type));
    if (n > total - seen) s.fail(where + ": more elements than the header's " + std::to_string(total));
    s.check_count(n, 2 * (1 + nodes), (1 + nodes) * s.size_bytes(), "element");
    seen += n;
    std::string refusal;
    const bool kept = keep(dim, blk.type, refusal);
    if (!refusal.empty()) s.fail(where + ": " + refusal);
    if (kept) {
      blk.element_tags.resize(n);
      blk.node_tags.resize(n * nodes);
    }
    for (uint64_t e = 0; e < n; ++e) {
      const uint64_t tag = s.size("element tag");
      if (kept) blk.element_tags[e] = tag;
      for (int k = 0; k < nodes; ++k) {
        const uint64_t node = s.size("node tag");
        if (kept) blk.node_tags[e * nodes + k] = node;
      }
    }
    if (kept) out.blocks.push_back(std::move(blk));
  }
  if (seen != total)
    s.fail("element blocks hold " + std::to_string(seen) + " elements, the header says " + std::to_string(total));
  expect_end(s, "Elements");
}

} // namespace

MshData parse_msh(const std::string& path, const std::string& data, const MshBlockFilter& keep) {
  MshStream s(path, data);
  TextScanner& t = s.text();
  MshData out;
  bool format = false, nodes = false, elements = false;
  while (!t.at_end()) {
    const std::string_view head = t.token("section");
    if (head.size() < 2 || head[0] != '$')
      t.fail("expected a section ($Name), got " + printable(head));
    const std::string name(head.substr(1));
    if (!format && name != "MeshFormat") t.fail("the file must start with $MeshFormat");
    if (name == "MeshFormat") {
      if (format) t.fail("second $MeshFormat");
      read_format(s);
      format = true;
    } else if (name == "Entities") {
      read_entities(s, out);
    } else if (name == "Nodes") {
      if (nodes) t.fail("second $Nodes section");
      read_nodes(s, out);
      nodes = true;
    } else if (name == "Elements") {
      if (elements) t.fail("second $Elements section");
      read_elements(s, out, keep);
      elements = true;
    } else {
      skip_section(s, name); // $PhysicalNames, $NodeData, $ElementData, $Periodic, ...
    }
  }
  if (!format) t.fail("empty file: no $MeshFormat");
  if (!nodes) t.fail("no $Nodes section");
  if (!elements) t.fail("no $Elements section");
  return out;
}

} // namespace ecgtwin::io
