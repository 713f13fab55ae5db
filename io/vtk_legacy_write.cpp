// VTK legacy writers: "# vtk DataFile Version 4.2" (the classic count-prefixed CELLS
// layout that every VTK since 2.0, ParaView and meshio read), ASCII or BINARY (big
// endian). Tags are SCALARS tag int, fibres VECTORS, sheets and other arrays FIELD arrays.
#include "io/formats.h"
#include "io/vtk_common.h"

#include <charconv>
#include <cstring>
#include <functional>

namespace ecgtwin::io {
namespace {

// Writes n values produced by get(i) (double or int32), ASCII or big-endian binary.
template <class T>
void put(std::ostream& os, bool binary, size_t n, int per_line, const std::function<T(size_t)>& get) {
  std::string buf;
  buf.reserve(1 << 20);
  char num[40];
  for (size_t i = 0; i < n; ++i) {
    const T v = get(i);
    if (binary) {
      unsigned char b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      for (size_t k = sizeof(T); k-- > 0;) buf += char(b[k]);
    } else {
      buf.append(num, std::to_chars(num, num + sizeof num, v).ptr);
      buf += (i + 1) % size_t(per_line) == 0 || i + 1 == n ? '\n' : ' ';
    }
    if (buf.size() > (1u << 20) - 64) {
      os.write(buf.data(), std::streamsize(buf.size()));
      buf.clear();
    }
  }
  os.write(buf.data(), std::streamsize(buf.size()));
  if (binary) os.put('\n');
}

void put_doubles(std::ostream& os, bool binary, const double* p, size_t n, int per_line) {
  put<double>(os, binary, n, per_line, [p](size_t i) { return p[i]; });
}

std::string encode_name(const std::string& s) { // VTK's %XX for blanks, '%' and non-ASCII
  std::string out;
  for (unsigned char c : s) {
    if (c <= ' ' || c > '~' || c == '%') {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      out += b;
    } else {
      out += char(c);
    }
  }
  return out.empty() ? "unnamed" : out;
}

void put_field(std::ostream& os, bool binary, const DataArrays& arrays) {
  if (arrays.empty()) return;
  os << "FIELD FieldData " << arrays.size() << '\n';
  for (const auto& [name, a] : arrays) {
    os << encode_name(name) << ' ' << a.cols() << ' ' << a.rows() << " double\n";
    put_doubles(os, binary, a.data(), size_t(a.size()), int(a.cols()));
  }
}

void put_header(std::ostream& os, bool binary, const char* title, const char* dataset,
                const Points& V) {
  os << "# vtk DataFile Version 4.2\n" << title << '\n' << (binary ? "BINARY" : "ASCII")
     << "\nDATASET " << dataset << "\nPOINTS " << V.rows() << " double\n";
  put_doubles(os, binary, V.data(), size_t(V.size()), 3);
}

// "k id0 id1 ..." per cell, as 4-byte ints.
template <class M>
void put_cells(std::ostream& os, bool binary, const char* keyword, const M& cells) {
  const int k = int(cells.cols());
  const size_t n = size_t(cells.rows());
  os << keyword << ' ' << n << ' ' << n * size_t(k + 1) << '\n';
  put<int32_t>(os, binary, n * size_t(k + 1), k + 1, [&cells, k](size_t i) {
    const size_t c = i / size_t(k + 1), j = i % size_t(k + 1);
    return j == 0 ? int32_t(k) : int32_t(cells.data()[c * size_t(k) + j - 1]);
  });
}

void put_ints(std::ostream& os, bool binary, const char* name, const Eigen::VectorXi& v) {
  os << "SCALARS " << name << " int 1\nLOOKUP_TABLE default\n";
  const int* p = v.data();
  put<int32_t>(os, binary, size_t(v.size()), 1, [p](size_t i) { return int32_t(p[i]); });
}

void put_vectors(std::ostream& os, bool binary, const char* name, const Vectors& v) {
  if (v.rows() == 0) return;
  os << "VECTORS " << name << " double\n";
  put_doubles(os, binary, v.data(), size_t(v.size()), 3);
}

} // namespace

void write_vtk(std::ostream& os, const TetMesh& m, const WriteOptions& o) {
  const bool b = o.binary;
  put_header(os, b, "ecgtwin tetrahedral mesh", "UNSTRUCTURED_GRID", m.V);
  put_cells(os, b, "CELLS", m.T);
  os << "CELL_TYPES " << m.T.rows() << '\n';
  put<int32_t>(os, b, size_t(m.T.rows()), 1, [](size_t) { return int32_t(vtk::kVtkTetra); });
  os << "CELL_DATA " << m.T.rows() << '\n';
  put_ints(os, b, "tag", m.tag);
  put_vectors(os, b, "fibre", m.fibre);
  // One VECTORS attribute only: VTK's legacy reader keeps just the first VECTORS of a
  // section unless ReadAllVectors is set, so the sheet goes with the FIELD arrays, which
  // every reader (ours, VTK, meshio) takes whole.
  DataArrays rest = m.cell_data;
  for (const char* n : {"tag", "fibre", "sheet"}) rest.erase(n);
  if (m.sheet.rows() > 0) rest["sheet"] = m.sheet;
  put_field(os, b, rest);
  if (!m.point_data.empty()) {
    os << "POINT_DATA " << m.V.rows() << '\n';
    put_field(os, b, m.point_data);
  }
}

void write_vtk_surface(std::ostream& os, const SurfaceMesh& m, const WriteOptions& o) {
  const bool b = o.binary;
  put_header(os, b, "ecgtwin triangle surface", "POLYDATA", m.V);
  put_cells(os, b, "POLYGONS", m.F);
  DataArrays rest = m.cell_data;
  if (m.label.size() > 0) rest.erase("label");
  if (m.label.size() > 0 || !rest.empty()) {
    os << "CELL_DATA " << m.F.rows() << '\n';
    if (m.label.size() > 0) put_ints(os, b, "label", m.label);
    put_field(os, b, rest);
  }
  if (!m.point_data.empty()) {
    os << "POINT_DATA " << m.V.rows() << '\n';
    put_field(os, b, m.point_data);
  }
}

} // namespace ecgtwin::io
