#include "io/opencarp_binary.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats_binary.h"
#include "io/formats_text.h"

#include <array>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdio>
#include <vector>

namespace ecgtwin::io {
namespace {

constexpr size_t kHeader = 1024;

/// The integers of the header text (up to its first NUL), and a reader positioned after it
/// with byte swapping set from the endianness field at `endian_field`.
std::vector<long long> read_header(const std::string& path, const std::string& data,
                                   size_t endian_field, ByteReader& r) {
  r.need(kHeader, "the 1024-byte header");
  std::string_view text(data.data(), kHeader);
  text = text.substr(0, text.find('\0'));
  TextScanner s(path, text, '#'); // some writers append "# npts is_big chksum"
  std::vector<long long> v;
  while (!s.at_end() && v.size() < 4) v.push_back(s.integer("header value"));
  if (v.empty()) r.fail("header has no count");
  bool file_big = false;
  if (v.size() > endian_field) {
    if (v[endian_field] != 0 && v[endian_field] != 1)
      r.fail("header endianness must be 0 (little) or 1 (big), got " +
             std::to_string(v[endian_field]));
    file_big = v[endian_field] == 1;
  }
  r.set_pos(kHeader);
  r.set_swap(file_big == host_is_little_endian());
  return v;
}

void put_header(std::ostream& os, const std::string& text) {
  std::array<char, kHeader> h{};
  std::snprintf(h.data(), h.size(), "%s", text.c_str());
  os.write(h.data(), h.size());
}

int host_endian_flag() { return host_is_little_endian() ? 0 : 1; }

float to_float(double v, const char* what) {
  if (!(std::fabs(v) <= static_cast<double>(FLT_MAX))) // also NaN; the cast would be UB
    throw UsageError(std::string(what) + " " + std::to_string(v) +
                     " does not fit a float32 (openCARP binary)");
  return static_cast<float>(v);
}

void check_end(const ByteReader& r) {
  if (r.remaining() != 0)
    r.fail(std::to_string(r.remaining()) + " bytes after the last record (wrong count?)");
}

const char* type_name(int type) {
  static const char* names[] = {"Tt (tetrahedron)", "Hx (hexahedron)", "Oc (octahedron)",
                                "Py (pyramid)",     "Pr (prism)",      "Qd (quadrilateral)",
                                "Tr (triangle)",    "Ln (line)"};
  return type >= 0 && type < 8 ? names[type] : nullptr;
}

} // namespace

Points read_bpts(const std::string& path) {
  const std::string data = read_file(path);
  ByteReader r(path, data);
  const auto h = read_header(path, data, 1, r);
  if (h[0] < 0) r.fail("negative point count");
  r.check_count(static_cast<unsigned long long>(h[0]), 12, "point");
  Points V(h[0], 3);
  for (long long i = 0; i < h[0]; ++i)
    for (int k = 0; k < 3; ++k) {
      const float f = r.get<float>("coordinate");
      if (!std::isfinite(f)) {
        r.set_pos(r.pos() - 4);
        r.fail("point " + std::to_string(i) + ": coordinate is not finite");
      }
      V(i, k) = f;
    }
  check_end(r);
  return V;
}

void read_belem(const std::string& path, long long num_points, TetMesh& m) {
  const std::string data = read_file(path);
  ByteReader r(path, data);
  const auto h = read_header(path, data, 1, r);
  if (h[0] < 0) r.fail("negative element count");
  r.check_count(static_cast<unsigned long long>(h[0]), 24, "element");
  m.T.resize(h[0], 4);
  m.tag.resize(h[0]);
  for (long long e = 0; e < h[0]; ++e) {
    const size_t at = r.pos();
    const int type = r.get<int32_t>("element type");
    if (type != 0) {
      r.set_pos(at);
      const char* name = type_name(type);
      r.fail("element " + std::to_string(e) + ": " +
             (name ? std::string("element type ") + name + " is not supported, only Tt"
                   : "unknown element type " + std::to_string(type)));
    }
    long long ids[4];
    for (long long& id : ids) id = r.get<int32_t>("point id");
    const std::string problem = cell_problem(ids, 4, num_points);
    if (!problem.empty()) {
      r.set_pos(at);
      r.fail("element " + std::to_string(e) + ": " + problem);
    }
    for (int k = 0; k < 4; ++k) m.T(e, k) = static_cast<int>(ids[k]);
    m.tag(e) = r.get<int32_t>("element tag");
  }
  check_end(r);
}

void read_blon(const std::string& path, long long num_elements, TetMesh& m) {
  const std::string data = read_file(path);
  ByteReader r(path, data);
  const auto h = read_header(path, data, 2, r);
  if (h[0] != 1 && h[0] != 2)
    r.fail("header: vectors per element must be 1 or 2, got " + std::to_string(h[0]));
  if (h.size() > 1 && h[1] != num_elements)
    r.fail("header: " + std::to_string(h[1]) + " elements, the mesh has " +
           std::to_string(num_elements));
  const int nvec = static_cast<int>(h[0]);
  r.check_count(static_cast<unsigned long long>(num_elements), 12 * nvec, "fibre");
  m.fibre.resize(num_elements, 3);
  if (nvec == 2) m.sheet.resize(num_elements, 3);
  for (long long e = 0; e < num_elements; ++e)
    for (int k = 0; k < 3 * nvec; ++k) {
      const float f = r.get<float>("fibre component");
      if (!std::isfinite(f)) {
        r.set_pos(r.pos() - 4);
        r.fail("element " + std::to_string(e) + ": fibre component is not finite");
      }
      (k < 3 ? m.fibre(e, k) : m.sheet(e, k - 3)) = f;
    }
  check_end(r);
}

void write_bpts(std::ostream& os, const Points& V) {
  put_header(os, std::to_string(V.rows()) + " " + std::to_string(host_endian_flag()) + " 666");
  std::vector<float> buf;
  buf.reserve(static_cast<size_t>(V.size()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) buf.push_back(to_float(V(i, k), "coordinate"));
  os.write(reinterpret_cast<const char*>(buf.data()),
           static_cast<std::streamsize>(buf.size() * sizeof(float)));
}

void write_belem(std::ostream& os, const TetMesh& m) {
  put_header(os, std::to_string(m.T.rows()) + " " + std::to_string(host_endian_flag()) + " 666");
  std::vector<int32_t> buf;
  buf.reserve(static_cast<size_t>(m.T.rows()) * 6);
  for (Eigen::Index e = 0; e < m.T.rows(); ++e) {
    buf.push_back(0);
    for (int k = 0; k < 4; ++k) buf.push_back(m.T(e, k));
    buf.push_back(m.tag(e));
  }
  os.write(reinterpret_cast<const char*>(buf.data()),
           static_cast<std::streamsize>(buf.size() * sizeof(int32_t)));
}

void write_blon(std::ostream& os, const TetMesh& m) {
  const int nvec = m.sheet.rows() ? 2 : 1;
  put_header(os, std::to_string(nvec) + " " + std::to_string(m.fibre.rows()) + " " +
                     std::to_string(host_endian_flag()) + " 666");
  std::vector<float> buf;
  buf.reserve(static_cast<size_t>(m.fibre.rows()) * 3 * nvec);
  for (Eigen::Index e = 0; e < m.fibre.rows(); ++e) {
    for (int k = 0; k < 3; ++k) buf.push_back(to_float(m.fibre(e, k), "fibre component"));
    if (nvec == 2)
      for (int k = 0; k < 3; ++k) buf.push_back(to_float(m.sheet(e, k), "sheet component"));
  }
  os.write(reinterpret_cast<const char*>(buf.data()),
           static_cast<std::streamsize>(buf.size() * sizeof(float)));
}

} // namespace ecgtwin::io
