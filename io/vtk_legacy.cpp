// VTK legacy reader (.vtk, "# vtk DataFile Version 2.0".."5.1"), ASCII and BINARY (big
// endian): UNSTRUCTURED_GRID and POLYDATA, both the count-prefixed CELLS layout and the
// 5.1 OFFSETS/CONNECTIVITY layout, CELL_DATA/POINT_DATA with SCALARS, VECTORS, NORMALS,
// TENSORS, TEXTURE_COORDINATES, COLOR_SCALARS and FIELD arrays. Writers are in
// vtk_legacy_write.cpp.
#include "core/atomic_file.h"
#include "io/formats.h"
#include "io/vtk_common.h"

#include <algorithm>
#include <climits>
#include <charconv>

namespace ecgtwin::io {
namespace {
using namespace vtk;

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

class Scan {
public:
  Scan(const std::string& path, std::string_view d)
      : w_{path, d}, p_(d.data()), begin_(d.data()), end_(d.data() + d.size()) {}
  const Where& where() const { return w_; }
  bool at_end() { skip(); return p_ == end_; }
  std::string_view token(const char* what) {
    skip();
    if (p_ == end_) fail(std::string("expected ") + what + ", got end of file");
    const char* s = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return {s, size_t(p_ - s)};
  }
  /// The next token without consuming anything (binary data may follow a newline).
  std::string_view peek(bool same_line = false) const {
    const char* q = p_;
    while (q < end_ && is_space(*q) && !(same_line && *q == '\n')) ++q;
    const char* s = q;
    while (q < end_ && !is_space(*q)) ++q;
    return {s, size_t(q - s)};
  }
  std::string_view line() { // the rest of the current line, without '\n'
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    std::string_view r(s, size_t(p_ - s));
    if (p_ < end_) ++p_, ++line_;
    if (!r.empty() && r.back() == '\r') r.remove_suffix(1);
    return r;
  }
  long long count(const char* what, long long max = INT_MAX) {
    const std::string_view t = token(what);
    long long v = -1;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0 || v > max)
      fail(std::string(what) + " '" + std::string(t) + "' is not a count in [0, " +
           std::to_string(max) + "]");
    return v;
  }
  // n values: ASCII text, or big-endian bytes right after the end of the keyword line.
  template <class Out>
  void values(bool binary, size_t n, Scalar t, Out* out, const char* what) {
    if (binary) {
      line(); // the keyword line ends here; the bytes follow
      const size_t bytes = n * scalar_size(t);
      if (n > size_t(end_ - p_) / scalar_size(t))
        fail_byte(std::string(what) + ": truncated binary data (" + std::to_string(bytes) +
                  " bytes expected, " + std::to_string(end_ - p_) + " left)");
      convert_binary(p_, n, t, true, out);
      p_ += bytes;
      return;
    }
    const char* s = p_;
    p_ = parse_ascii(w_, p_, end_, n, t, out, what);
    line_ += long(std::count(s, p_, '\n'));
  }
  void check_fits(size_t n, bool binary, Scalar t, const char* what) {
    const size_t per = binary ? scalar_size(t) : 2;
    if (n > size_t(end_ - p_) / per + 1)
      fail(std::string(what) + ": " + std::to_string(n) +
           " values cannot fit in the rest of the file (truncated or bad count?)");
  }
  /// Where an entity starts, for errors found later: a line (ASCII) or a byte (BINARY;
  /// line numbers mean little once binary data has gone by).
  struct Mark {
    long line;
    size_t byte;
  };
  Mark mark() const { return {line_, size_t(p_ - begin_)}; }
  [[noreturn]] void fail_at(const Mark& m, const std::string& msg) const {
    if (binary_) throw FormatError(w_.file, "byte " + std::to_string(m.byte) + ": " + msg);
    throw FormatError(w_.file, m.line, msg);
  }
  [[noreturn]] void fail(const std::string& m) const { fail_at(mark(), m); }
  void set_binary(bool b) { binary_ = b; }
  [[noreturn]] void fail_byte(const std::string& m) const {
    throw FormatError(w_.file, "byte " + std::to_string(p_ - begin_) + ": " + m);
  }

private:
  void skip() {
    while (p_ < end_ && is_space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  Where w_;
  const char* p_;
  const char* begin_;
  const char* end_;
  long line_ = 1;
  bool binary_ = false;
};

std::string decode_name(std::string_view s) { // VTK writes %XX for blanks and '%'
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    int v = 0;
    if (s[i] == '%' && i + 2 < s.size() + 0 &&
        std::from_chars(s.data() + i + 1, s.data() + i + 3, v, 16).ptr == s.data() + i + 3) {
      out += char(v);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

Scalar scalar_type(Scan& s, std::string_view t) {
  Scalar r;
  if (!scalar_from_legacy(t, r) || t == "bit")
    s.fail("unsupported data type '" + std::string(t) + "'");
  return r;
}

// A cell block: ids of every cell, start offsets (#cells + 1).
struct CellBlock {
  std::vector<int64_t> offsets{0}, ids;
  size_t count() const { return offsets.size() - 1; }
};

CellBlock read_cells(Scan& s, bool binary, const char* what) {
  const long long n = s.count("cell count");
  const long long size = s.count("cell list size");
  CellBlock b;
  if (s.peek() == "OFFSETS") { // 5.1 layout: CELLS n+1 m; OFFSETS; CONNECTIVITY
    s.token("OFFSETS");
    const Scalar ot = scalar_type(s, s.token("offsets type"));
    if (is_float(ot)) s.fail("OFFSETS must be integers");
    s.check_fits(size_t(n), binary, ot, "OFFSETS");
    b.offsets.resize(size_t(n));
    s.values(binary, size_t(n), ot, b.offsets.data(), "OFFSETS");
    if (s.token("CONNECTIVITY") != "CONNECTIVITY") s.fail("expected CONNECTIVITY after OFFSETS");
    const Scalar ct = scalar_type(s, s.token("connectivity type"));
    if (is_float(ct)) s.fail("CONNECTIVITY must be integers");
    s.check_fits(size_t(size), binary, ct, "CONNECTIVITY");
    b.ids.resize(size_t(size));
    s.values(binary, size_t(size), ct, b.ids.data(), "CONNECTIVITY");
    if (n == 0) b.offsets = {0};
    if (b.offsets[0] != 0) s.fail(std::string(what) + ": OFFSETS must start at 0");
    for (size_t i = 1; i < b.offsets.size(); ++i)
      if (b.offsets[i] < b.offsets[i - 1]) s.fail(std::string(what) + ": OFFSETS decrease at cell " + std::to_string(i - 1));
    if (b.offsets.back() != size) s.fail(std::string(what) + ": last offset is not the CONNECTIVITY size");
    return b;
  }
  s.check_fits(size_t(size), binary, Scalar::Int32, what);
  // Every cell takes at least its point count from the list: a larger cell count is a lie,
  // and must not size the offsets it would reserve.
  if (n > size) s.fail(std::string(what) + ": " + std::to_string(n) + " cells cannot fit a list of " + std::to_string(size));
  std::vector<int64_t> list(static_cast<size_t>(size));
  s.values(binary, size_t(size), Scalar::Int32, list.data(), what);
  b.offsets.reserve(size_t(n) + 1);
  size_t i = 0;
  for (long long c = 0; c < n; ++c) {
    if (i >= list.size()) s.fail(std::string(what) + ": list ends before cell " + std::to_string(c));
    const int64_t k = list[i];
    if (k < 0 || size_t(k) > list.size() - i - 1)
      s.fail(std::string(what) + ": cell " + std::to_string(c) + " claims " + std::to_string(k) + " points");
    b.ids.insert(b.ids.end(), list.begin() + long(i) + 1, list.begin() + long(i) + 1 + k);
    b.offsets.push_back(int64_t(b.ids.size()));
    i += size_t(k) + 1;
  }
  if (i != list.size()) s.fail(std::string(what) + ": list size " + std::to_string(size) + " does not match the cells");
  return b;
}

struct Legacy {
  bool polydata = false;
  Points V;
  CellBlock cells, polys;
  bool have_types = false;
  std::vector<int64_t> types;
  DataArrays point_data, cell_data;
  long long cell_n = -1, point_n = -1; ///< CELL_DATA / POINT_DATA counts
  Scan::Mark cells_at{0, 0}, types_at{0, 0}, cell_data_at{0, 0}, point_data_at{0, 0};
};

void read_data(Scan& s, bool binary, size_t n, DataArrays& out) {
  const std::string_view kw = s.token("data keyword");
  std::string name = decode_name(s.token("array name"));
  int ncomp = 1;
  Scalar t = Scalar::Float32;
  if (kw == "SCALARS") {
    t = scalar_type(s, s.token("type"));
    const std::string_view next = s.peek(true);
    if (!next.empty() && std::isdigit(static_cast<unsigned char>(next[0])))
      ncomp = int(s.count("components", 1024));
    if (s.peek() == "LOOKUP_TABLE") s.token("LOOKUP_TABLE"), s.token("table name");
  } else if (kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6") {
    t = scalar_type(s, s.token("type"));
    ncomp = kw == "TENSORS" ? 9 : kw == "TENSORS6" ? 6 : 3;
  } else if (kw == "TEXTURE_COORDINATES") {
    ncomp = int(s.count("dimension", 3));
    t = scalar_type(s, s.token("type"));
  } else if (kw == "COLOR_SCALARS") {
    ncomp = int(s.count("components", 4));
    t = binary ? Scalar::UInt8 : Scalar::Float32;
  }
  const size_t total = n * size_t(ncomp);
  s.check_fits(total, binary, t, std::string(kw).c_str());
  DataArray a(Eigen::Index(n), ncomp);
  s.values(binary, total, t, a.data(), (std::string(kw) + " " + name).c_str());
  if (kw == "COLOR_SCALARS" && binary) a /= 255.0;
  out[name] = std::move(a);
}

void read_field(Scan& s, bool binary, size_t n, DataArrays* out) {
  s.token("field name");
  const long long k = s.count("array count", 1 << 20);
  for (long long i = 0; i < k; ++i) {
    const std::string name = decode_name(s.token("array name"));
    const long long nc = s.count("components", 1 << 20);
    const long long nt = s.count("tuples", LLONG_MAX / (1 << 20));
    const Scalar t = scalar_type(s, s.token("type"));
    const size_t total = size_t(nc * nt);
    s.check_fits(total, binary, t, "FIELD array");
    DataArray a(static_cast<Eigen::Index>(nt), static_cast<Eigen::Index>(nc));
    s.values(binary, total, t, a.data(), ("FIELD array " + name).c_str());
    if (!out || nc == 0) continue; // dataset-level FIELD data has no place in the mesh
    if (size_t(nt) != n)
      s.fail("FIELD array '" + name + "' has " + std::to_string(nt) + " tuples, expected " +
             std::to_string(n));
    (*out)[name] = std::move(a);
  }
}

// The three header lines and the DATASET line; returns whether the body is BINARY.
bool read_header(Scan& s, Legacy& L) {
  const std::string_view head = s.line();
  if (head.substr(0, 22) != "# vtk DataFile Version")
    s.fail("not a VTK legacy file (the first line is not '# vtk DataFile Version x.y')");
  const std::string_view ver = head.substr(std::min<size_t>(23, head.size()));
  if (ver.empty() || ver[0] < '1' || ver[0] > '5')
    s.fail("unsupported VTK legacy version '" + std::string(ver) + "' (2.0 to 5.1 are read)");
  s.line(); // title
  std::string fmt(s.line());
  std::transform(fmt.begin(), fmt.end(), fmt.begin(), ::toupper);
  while (!fmt.empty() && is_space(fmt.back())) fmt.pop_back();
  if (fmt != "ASCII" && fmt != "BINARY") s.fail("expected ASCII or BINARY, got '" + fmt + "'");
  const bool binary = fmt == "BINARY";
  s.set_binary(binary);
  if (s.token("DATASET") != "DATASET") s.fail("expected DATASET");
  const std::string_view ds = s.token("dataset type");
  if (ds == "POLYDATA") L.polydata = true;
  else if (ds != "UNSTRUCTURED_GRID")
    s.fail("DATASET " + std::string(ds) + " is not read (only UNSTRUCTURED_GRID and POLYDATA)");
  return binary;
}

// Where the body is: the data section open (CELL_DATA / POINT_DATA) and its count.
struct BodyState {
  bool binary = false;
  DataArrays* section = nullptr;
  size_t section_n = 0;
  bool have_points = false;
};

void read_points(Scan& s, const BodyState& b, Legacy& L) {
  s.token("POINTS");
  const size_t n = size_t(s.count("point count"));
  const Scalar t = scalar_type(s, s.token("point type"));
  s.check_fits(3 * n, b.binary, t, "POINTS");
  L.V.resize(Eigen::Index(n), 3);
  s.values(b.binary, 3 * n, t, L.V.data(), "POINTS");
  const size_t bad = first_non_finite(L.V.data(), 3 * n);
  if (bad < 3 * n) s.fail("point " + std::to_string(bad / 3) + " has a non-finite coordinate");
}

void read_cell_types(Scan& s, const BodyState& b, Legacy& L) {
  L.types_at = s.mark();
  s.token("CELL_TYPES");
  const size_t n = size_t(s.count("cell count"));
  s.check_fits(n, b.binary, Scalar::Int32, "CELL_TYPES");
  L.types.resize(n);
  s.values(b.binary, n, Scalar::Int32, L.types.data(), "CELL_TYPES");
  L.have_types = true;
}

// The sections read only to be skipped: a lookup table, VTK 9 metadata.
void skip_section(Scan& s, const BodyState& b, std::string_view kw) {
  if (kw == "LOOKUP_TABLE") {
    s.token("LOOKUP_TABLE");
    s.token("table name");
    const size_t n = size_t(s.count("table size"));
    const Scalar t = b.binary ? Scalar::UInt8 : Scalar::Float32;
    s.check_fits(4 * n, b.binary, t, "LOOKUP_TABLE");
    std::vector<double> skip(4 * n);
    s.values(b.binary, 4 * n, t, skip.data(), "LOOKUP_TABLE");
  } else { // METADATA: VTK 9 information blocks, up to an empty line
    s.token("METADATA");
    s.line();
    while (!s.at_end() && !s.line().empty()) {
    }
  }
}

bool is_data_keyword(std::string_view kw) {
  return kw == "SCALARS" || kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6" ||
         kw == "TEXTURE_COORDINATES" || kw == "COLOR_SCALARS";
}

// One section of the body, named by its keyword `kw` (not yet consumed).
void read_section(Scan& s, std::string_view kw, BodyState& b, Legacy& L) {
  if (kw == "POINTS") {
    read_points(s, b, L);
    b.have_points = true;
  } else if ((kw == "CELLS" && !L.polydata) || (kw == "POLYGONS" && L.polydata)) {
    L.cells_at = s.mark();
    const std::string k(s.token("cells"));
    (L.polydata ? L.polys : L.cells) = read_cells(s, b.binary, k.c_str());
  } else if (kw == "VERTICES" || kw == "LINES" || kw == "TRIANGLE_STRIPS") {
    const std::string k(s.token("cells"));
    if (read_cells(s, b.binary, k.c_str()).count() > 0) s.fail(k + " present; only triangles (POLYGONS) are read");
  } else if (kw == "CELL_TYPES") {
    read_cell_types(s, b, L);
  } else if (kw == "CELL_DATA" || kw == "POINT_DATA") {
    const bool cell = kw == "CELL_DATA";
    (cell ? L.cell_data_at : L.point_data_at) = s.mark();
    s.token("section");
    b.section_n = size_t(s.count("count"));
    (cell ? L.cell_n : L.point_n) = (long long)b.section_n;
    b.section = cell ? &L.cell_data : &L.point_data;
  } else if (is_data_keyword(kw)) {
    if (!b.section) s.fail(std::string(kw) + " outside CELL_DATA/POINT_DATA");
    read_data(s, b.binary, b.section_n, *b.section);
  } else if (kw == "FIELD") {
    s.token("FIELD");
    read_field(s, b.binary, b.section_n, b.section); // dataset FIELD data (before any section) is dropped
  } else if (kw == "LOOKUP_TABLE" || kw == "METADATA") {
    skip_section(s, b, kw);
  } else {
    s.fail("unknown keyword '" + std::string(kw.substr(0, 40)) + "'");
  }
}

// The counts of the sections against each other, once the whole file is read.
void check_counts(const Scan& s, const Legacy& L) {
  const size_t nc = L.polydata ? L.polys.count() : L.cells.count();
  if (!L.polydata && L.have_types && L.types.size() != nc)
    s.fail("CELL_TYPES has " + std::to_string(L.types.size()) + " cells, CELLS has " + std::to_string(nc));
  if (!L.polydata && !L.have_types && nc > 0) s.fail("CELLS without CELL_TYPES");
  if (L.cell_n >= 0 && size_t(L.cell_n) != nc)
    s.fail_at(L.cell_data_at, "CELL_DATA " + std::to_string(L.cell_n) + " does not match the " +
                                  std::to_string(nc) + " cells");
  if (L.point_n >= 0 && L.point_n != L.V.rows())
    s.fail_at(L.point_data_at, "POINT_DATA " + std::to_string(L.point_n) + " does not match the " +
                                   std::to_string(L.V.rows()) + " points");
}

Legacy parse(Scan& s) {
  Legacy L;
  BodyState b;
  b.binary = read_header(s, L);
  while (!s.at_end()) read_section(s, s.peek(), b, L);
  if (!b.have_points) s.fail("no POINTS section");
  check_counts(s, L);
  return L;
}

// Checks the cells' types and sizes and converts them to a #cells × nv id matrix.
template <class M>
M to_matrix(const Scan& s, const Legacy& L, const CellBlock& b, int type, int nv) {
  const size_t nc = b.count();
  for (size_t i = 0; i < nc; ++i) {
    const long long t = L.polydata ? (b.offsets[i + 1] - b.offsets[i] == 3 ? kVtkTriangle : -1) : L.types[i];
    if (t != type || b.offsets[i + 1] - b.offsets[i] != nv) {
      const std::string got = L.polydata ? "polygon of " + std::to_string(b.offsets[i + 1] - b.offsets[i]) + " points"
                                         : cell_type_name(t) + " (VTK type " + std::to_string(t) + ")";
      s.fail_at(L.polydata ? L.cells_at : L.types_at, "cell " + std::to_string(i) + " is a " + got + "; only " +
                                  cell_type_name(type) + " cells are read");
    }
  }
  M m(Eigen::Index(nc), nv);
  for (size_t i = 0; i < b.ids.size(); ++i) {
    if (b.ids[i] < 0 || b.ids[i] >= L.V.rows())
      s.fail_at(L.cells_at, "cell " + std::to_string(i / size_t(nv)) + " refers to point " +
                                  std::to_string(b.ids[i]) + ", there are " + std::to_string(L.V.rows()) + " points");
    m.data()[i] = int(b.ids[i]);
  }
  return m;
}

} // namespace

TetMesh read_vtk(const std::string& path) {
  const FileBytes data(path);
  Scan s(path, data.view());
  Legacy L = parse(s);
  if (L.polydata) throw FormatError(path, "POLYDATA is a surface; a volume mesh needs UNSTRUCTURED_GRID tetra cells");
  TetMesh m;
  m.T = to_matrix<Tets>(s, L, L.cells, kVtkTetra, 4);
  m.V = std::move(L.V);
  m.point_data = std::move(L.point_data);
  m.cell_data = std::move(L.cell_data);
  const std::string err = take_special(m.cell_data, size_t(m.T.rows()), false, m.tag, &m.fibre, &m.sheet);
  if (!err.empty()) s.fail_at(L.cell_data_at, err);
  return m;
}

SurfaceMesh read_vtk_surface(const std::string& path) {
  const FileBytes data(path);
  Scan s(path, data.view());
  Legacy L = parse(s);
  SurfaceMesh m;
  m.F = to_matrix<Tris>(s, L, L.polydata ? L.polys : L.cells, kVtkTriangle, 3);
  m.V = std::move(L.V);
  m.point_data = std::move(L.point_data);
  m.cell_data = std::move(L.cell_data);
  const std::string err = take_special(m.cell_data, size_t(m.F.rows()), true, m.label, nullptr, nullptr);
  if (!err.empty()) s.fail_at(L.cell_data_at, err);
  return m;
}

} // namespace ecgtwin::io
