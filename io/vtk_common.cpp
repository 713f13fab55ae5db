#include "io/vtk_common.h"

#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace ecgtwin::io::vtk {

size_t scalar_size(Scalar s) {
  switch (s) {
  case Scalar::Int8: case Scalar::UInt8: return 1;
  case Scalar::Int16: case Scalar::UInt16: return 2;
  case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
  default: return 8;
  }
}

bool is_float(Scalar s) { return s == Scalar::Float32 || s == Scalar::Float64; }

namespace {
struct Named {
  const char* name;
  Scalar s;
};
const Named kXml[] = {{"Int8", Scalar::Int8},       {"UInt8", Scalar::UInt8},
                      {"Int16", Scalar::Int16},     {"UInt16", Scalar::UInt16},
                      {"Int32", Scalar::Int32},     {"UInt32", Scalar::UInt32},
                      {"Int64", Scalar::Int64},     {"UInt64", Scalar::UInt64},
                      {"Float32", Scalar::Float32}, {"Float64", Scalar::Float64}};
const Named kLegacy[] = {
    {"bit", Scalar::UInt8},          {"unsigned_char", Scalar::UInt8},
    {"char", Scalar::Int8},          {"signed_char", Scalar::Int8},
    {"unsigned_short", Scalar::UInt16}, {"short", Scalar::Int16},
    {"unsigned_int", Scalar::UInt32},   {"int", Scalar::Int32},
    {"unsigned_long", Scalar::UInt64},  {"long", Scalar::Int64},
    {"unsigned_long_long", Scalar::UInt64}, {"long_long", Scalar::Int64},
    {"float", Scalar::Float32},      {"double", Scalar::Float64},
    {"vtkIdType", Scalar::Int32},    {"vtktypeint8", Scalar::Int8},
    {"vtktypeuint8", Scalar::UInt8}, {"vtktypeint16", Scalar::Int16},
    {"vtktypeuint16", Scalar::UInt16}, {"vtktypeint32", Scalar::Int32},
    {"vtktypeuint32", Scalar::UInt32}, {"vtktypeint64", Scalar::Int64},
    {"vtktypeuint64", Scalar::UInt64}, {"vtktypefloat32", Scalar::Float32},
    {"vtktypefloat64", Scalar::Float64}};

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

template <class T>
T load(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

template <class In, class Out>
void convert_as(const char* bytes, size_t n, bool swap, Out* out) {
  if (!swap && std::is_same_v<In, Out>) {
    if (n > 0) std::memcpy(out, bytes, n * sizeof(In)); // out may be null when n == 0
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    const In v = load<In>(bytes + i * sizeof(In), swap);
    if constexpr (std::is_floating_point_v<In> && std::is_integral_v<Out>) {
      // Out of range (or NaN) would be undefined behaviour: map it to a value every
      // id/tag range check refuses.
      const double lo = double(std::numeric_limits<Out>::min()), hi = -lo;
      out[i] = (v >= lo && v < hi) ? static_cast<Out>(v) : std::numeric_limits<Out>::min();
    } else if constexpr (std::is_integral_v<In> && std::is_same_v<Out, int>) {
      // Narrowing to int: values outside its range become INT_MIN (refused as an id).
      const bool fits = std::is_signed_v<In> ? (int64_t(v) >= INT_MIN && int64_t(v) <= INT_MAX)
                                             : uint64_t(v) <= uint64_t(INT_MAX);
      out[i] = fits ? static_cast<int>(v) : INT_MIN;
    } else {
      out[i] = static_cast<Out>(v);
    }
  }
}

template <class Out>
void convert_any(const char* b, size_t n, Scalar t, bool big_endian, Out* out) {
  const bool swap = big_endian; // the host is little-endian (x86-64, arm64)
  switch (t) {
  case Scalar::Int8: convert_as<int8_t>(b, n, swap, out); break;
  case Scalar::UInt8: convert_as<uint8_t>(b, n, swap, out); break;
  case Scalar::Int16: convert_as<int16_t>(b, n, swap, out); break;
  case Scalar::UInt16: convert_as<uint16_t>(b, n, swap, out); break;
  case Scalar::Int32: convert_as<int32_t>(b, n, swap, out); break;
  case Scalar::UInt32: convert_as<uint32_t>(b, n, swap, out); break;
  case Scalar::Int64: convert_as<int64_t>(b, n, swap, out); break;
  case Scalar::UInt64: convert_as<uint64_t>(b, n, swap, out); break;
  case Scalar::Float32: convert_as<float>(b, n, swap, out); break;
  case Scalar::Float64: convert_as<double>(b, n, swap, out); break;
  }
}

std::string shown(const char* p, const char* end) {
  const char* q = p;
  while (q < end && !is_space(*q) && q - p < 24) ++q;
  return std::string(p, q);
}

// One number token starting at p (not whitespace). Returns the end of the token or
// nullptr when it is not a number of the wanted kind.
const char* number(const char* p, const char* end, Scalar t, double& out) {
  if (p < end && *p == '+') ++p;
  if (is_float(t)) {
    const auto r = std::from_chars(p, end, out);
    if (r.ec == std::errc::result_out_of_range) return nullptr;
    if (r.ec != std::errc()) return nullptr;
    if (t == Scalar::Float32) out = static_cast<double>(static_cast<float>(out));
    return r.ptr;
  }
  if (t == Scalar::UInt64) {
    uint64_t u;
    const auto r = std::from_chars(p, end, u);
    if (r.ec != std::errc()) return nullptr;
    out = static_cast<double>(u);
    return r.ptr;
  }
  int64_t i;
  const auto r = std::from_chars(p, end, i);
  if (r.ec != std::errc()) return nullptr;
  out = static_cast<double>(i);
  return r.ptr;
}

const char* number(const char* p, const char* end, Scalar t, int64_t& out) {
  if (p < end && *p == '+') ++p;
  if (is_float(t)) {
    double d;
    const char* q = number(p, end, t, d);
    if (!q || !(d == std::floor(d)) || std::fabs(d) > 9.2e18) return nullptr;
    out = static_cast<int64_t>(d);
    return q;
  }
  const auto r = std::from_chars(p, end, out);
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

const char* number(const char* p, const char* end, Scalar t, int& out) {
  int64_t v;
  const char* q = number(p, end, t, v);
  out = (q && v >= INT_MIN && v <= INT_MAX) ? int(v) : INT_MIN;
  return q;
}

template <class Out>
const char* parse_any(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                      Out* out, const char* what) {
  // Each number takes at least one character and one separator.
  if (n > 0 && size_t(end - p) / 2 + 1 < n)
    w.fail_at(p, std::string(what) + ": expected " + std::to_string(n) +
                     " numbers, the text holds at most " + std::to_string((end - p) / 2 + 1));
  for (size_t i = 0; i < n; ++i) {
    while (p < end && is_space(*p)) ++p;
    if (p == end)
      w.fail_at(p, std::string(what) + ": expected " + std::to_string(n) + " numbers, got " +
                       std::to_string(i));
    const char* q = number(p, end, t, out[i]);
    if (!q || (q < end && !is_space(*q)))
      w.fail_at(p, std::string(what) + ": value " + std::to_string(i) + " '" + shown(p, end) +
                       "' is not a valid " + scalar_xml_name(t));
    p = q;
  }
  return p;
}

} // namespace

bool scalar_from_xml(std::string_view name, Scalar& out) {
  for (const auto& n : kXml)
    if (name == n.name) return out = n.s, true;
  return false;
}

const char* scalar_xml_name(Scalar s) {
  for (const auto& n : kXml)
    if (n.s == s) return n.name;
  return "?";
}

bool scalar_from_legacy(std::string_view name, Scalar& out) {
  for (const auto& n : kLegacy)
    if (name == n.name) return out = n.s, true;
  return false;
}

std::string cell_type_name(long long type) {
  static const char* names[] = {"empty cell", "vertex", "poly_vertex", "line", "poly_line",
                                "triangle", "triangle_strip", "polygon", "pixel", "quad",
                                "tetra", "voxel", "hexahedron", "wedge", "pyramid",
                                "pentagonal_prism", "hexagonal_prism"};
  if (type >= 0 && type < 17) return names[type];
  switch (type) {
  case 21: return "quadratic_edge";
  case 22: return "quadratic_triangle";
  case 23: return "quadratic_quad";
  case 24: return "quadratic_tetra";
  case 25: return "quadratic_hexahedron";
  case 26: return "quadratic_wedge";
  case 27: return "quadratic_pyramid";
  case 42: return "polyhedron";
  default: return "VTK cell type " + std::to_string(type);
  }
}

const std::vector<std::string>& tag_names(bool surface) {
  static const std::vector<std::string> vol = {"tag", "tags", "elemTag", "gmsh:physical",
                                               "medit:ref", "Material", "CellEntityIds"};
  static const std::vector<std::string> surf = {"label", "labels", "tag", "tags", "elemTag",
                                                "gmsh:physical", "medit:ref", "Material",
                                                "CellEntityIds"};
  return surface ? surf : vol;
}

const std::vector<std::string>& fibre_names() {
  static const std::vector<std::string> n = {"fibre", "fiber", "fibres", "fibers"};
  return n;
}

const std::vector<std::string>& sheet_names() {
  static const std::vector<std::string> n = {"sheet", "sheets"};
  return n;
}

namespace {
bool take(DataArrays& cd, const std::vector<std::string>& names, std::string& name,
          DataArray& out) {
  for (const auto& n : names) {
    auto it = cd.find(n);
    if (it == cd.end()) continue;
    name = n;
    out = std::move(it->second);
    cd.erase(it);
    return true;
  }
  return false;
}

std::string take_vectors(DataArrays& cd, const std::vector<std::string>& names, Vectors& v) {
  std::string name;
  DataArray a;
  if (!take(cd, names, name, a)) return "";
  if (a.cols() != 3) return "cell array '" + name + "' must have 3 components";
  const size_t bad = first_non_finite(a.data(), size_t(a.size()));
  if (bad < size_t(a.size()))
    return "cell array '" + name + "': cell " + std::to_string(bad / 3) +
           " has a non-finite component";
  v = a;
  return "";
}
} // namespace

std::string take_special(DataArrays& cd, size_t n, bool surface, Eigen::VectorXi& tags,
                         Vectors* fibre, Vectors* sheet) {
  std::string name;
  DataArray a;
  if (!take(cd, tag_names(surface), name, a)) {
    tags = surface ? Eigen::VectorXi() : Eigen::VectorXi::Zero(Eigen::Index(n));
  } else {
    if (a.cols() != 1) return "cell array '" + name + "' must have 1 component";
    tags.resize(Eigen::Index(n));
    const size_t bad = to_ints(a.data(), n, tags.data());
    if (bad < n)
      return "cell array '" + name + "': value of cell " + std::to_string(bad) +
             " is not an integer tag";
  }
  std::string err;
  if (fibre && !(err = take_vectors(cd, fibre_names(), *fibre)).empty()) return err;
  if (sheet && !(err = take_vectors(cd, sheet_names(), *sheet)).empty()) return err;
  return "";
}

FileBytes::FileBytes(const std::string& path) {
  // Mapping avoids zero-filling and copying hundreds of MB (page faults on fresh memory
  // dominate reading a big VTU otherwise).
  const std::string source = staged_name(path);
  if (source == path) check_input_file(path); // a FIFO or directory is refused unopened
  const int fd = ::open(source.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    void* p = ::mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (p != MAP_FAILED) {
      map_ = p;
      map_size_ = size_t(st.st_size);
      view_ = std::string_view(static_cast<const char*>(p), map_size_);
    }
  }
  if (fd >= 0) ::close(fd);
  if (!map_) {
    copy_ = read_file(path);
    view_ = copy_;
  }
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, map_size_);
}

long Where::line_of(size_t pos) const {
  pos = std::min(pos, data.size());
  return 1 + long(std::count(data.begin(), data.begin() + long(pos), '\n'));
}

void Where::fail_at(size_t pos, const std::string& message) const {
  throw FormatError(file, line_of(pos), message);
}

const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        double* out, const char* what) {
  return parse_any(w, p, end, n, t, out, what);
}

const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        int64_t* out, const char* what) {
  return parse_any(w, p, end, n, t, out, what);
}

void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, double* out) {
  convert_any(bytes, n, t, big_endian, out);
}

void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, int64_t* out) {
  convert_any(bytes, n, t, big_endian, out);
}

void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, int* out) {
  convert_any(bytes, n, t, big_endian, out);
}

const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        int* out, const char* what) {
  return parse_any(w, p, end, n, t, out, what);
}

size_t first_non_finite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return i;
  return n;
}

size_t to_ints(const double* v, size_t n, int* out) {
  for (size_t i = 0; i < n; ++i) {
    const double d = v[i];
    if (!(d >= INT_MIN && d <= INT_MAX) || d != std::floor(d)) return i;
    out[i] = static_cast<int>(d);
  }
  return n;
}

} // namespace ecgtwin::io::vtk
