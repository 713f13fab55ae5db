// openCARP meshes: base.pts (count, then x y z per point, µm), base.elem (count, then
// "Tt n0 n1 n2 n3 [tag]" per element), base.lon (optional "1"/"2" count line, then fibre
// [sheet] per element); and the binary .bpts/.belem/.blon (opencarp_binary.cpp).
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats.h"
#include "io/formats_text.h"
#include "io/opencarp_binary.h"
#include "io/pts.h"

#include <climits>
#include <cstdio>
#include <fstream>
#include <memory>

namespace ecgtwin::io {
namespace {

bool exists(const std::string& path) { return std::ifstream(path).good(); }

const char* refused_type(std::string_view t) {
  if (t == "Tr") return "Tr (triangle, a surface element)";
  if (t == "Qd") return "Qd (quadrilateral)";
  if (t == "Hx") return "Hx (hexahedron)";
  if (t == "Pr") return "Pr (prism)";
  if (t == "Py") return "Py (pyramid)";
  if (t == "Oc") return "Oc (octahedron)";
  if (t == "Ln") return "Ln (line)";
  return nullptr;
}

void read_elem(const std::string& path, long long num_points, TetMesh& m) {
  const std::string data = read_file(path);
  TextScanner s(path, data);
  const long long n = s.integer("element count", 0, INT_MAX);
  s.check_count(n, 11, "element"); // "Tt 0 1 2 3\n"
  m.T.resize(n, 4);
  m.tag.resize(n);
  for (long long e = 0; e < n; ++e) {
    const std::string_view type = s.token("element type");
    if (type != "Tt") {
      const char* why = refused_type(type);
      s.fail("element " + std::to_string(e) + ": " +
             (why ? std::string("element type ") + why + " is not supported in a volume mesh, only Tt"
                  : "unknown element type " + printable(type)));
    }
    long long ids[4];
    for (long long& id : ids) id = s.integer("point id");
    const std::string problem = cell_problem(ids, 4, num_points);
    if (!problem.empty()) s.fail("element " + std::to_string(e) + ": " + problem);
    for (int k = 0; k < 4; ++k) m.T(e, k) = static_cast<int>(ids[k]);
    m.tag(e) = s.at_eol() ? 0 : static_cast<int>(s.integer("element tag", INT_MIN, INT_MAX));
    if (!s.at_eol()) s.fail("element " + std::to_string(e) + ": more than 4 point ids and a tag");
  }
  if (!s.at_end()) s.fail("data after the " + std::to_string(n) + " elements of the count line");
}

/// openCARP accepts fibre files with a count line ("1" or "2") and, from older versions,
/// without: then the number of values on the first line (3 or 6) tells.
void read_lon(const std::string& path, long long num_elements, TetMesh& m) {
  const std::string data = read_file(path);
  TextScanner s(path, data);
  int nvec = 0;
  {
    TextScanner first(path, std::string_view(data).substr(0, data.find('\n')));
    int values = 0;
    while (!first.at_end()) {
      first.token("value");
      ++values;
    }
    if (values == 1) {
      nvec = static_cast<int>(s.integer("number of vectors per element"));
      if (nvec != 1 && nvec != 2)
        s.fail("number of vectors per element must be 1 or 2, got " + std::to_string(nvec));
    } else if (values == 3 || values == 6) {
      nvec = values / 3;
    } else if (num_elements > 0 || values != 0) {
      s.fail("first line must be the number of vectors per element (1 or 2) or a fibre "
             "(3 or 6 values), got " + std::to_string(values) + " values");
    }
  }
  if (nvec == 0) return; // empty file for an empty mesh
  s.check_count(num_elements, 6 * nvec, "fibre");
  m.fibre.resize(num_elements, 3);
  if (nvec == 2) m.sheet.resize(num_elements, 3);
  for (long long e = 0; e < num_elements; ++e) {
    for (int k = 0; k < 3; ++k) m.fibre(e, k) = s.real("fibre component");
    if (nvec == 2)
      for (int k = 0; k < 3; ++k) m.sheet(e, k) = s.real("sheet component");
  }
  if (!s.at_end())
    s.fail("data after the " + std::to_string(num_elements) + " fibres of the mesh's elements");
}

void write_pts(std::ostream& os, const Points& V) {
  TextWriter w(os);
  w << static_cast<long long>(V.rows()) << '\n';
  for (Eigen::Index i = 0; i < V.rows(); ++i) w << V(i, 0) << ' ' << V(i, 1) << ' ' << V(i, 2) << '\n';
}

void write_elem(std::ostream& os, const TetMesh& m) {
  TextWriter w(os);
  w << static_cast<long long>(m.T.rows()) << '\n';
  for (Eigen::Index e = 0; e < m.T.rows(); ++e)
    w << "Tt " << m.T(e, 0) << ' ' << m.T(e, 1) << ' ' << m.T(e, 2) << ' ' << m.T(e, 3) << ' '
      << m.tag(e) << '\n';
}

void write_lon(std::ostream& os, const TetMesh& m) {
  TextWriter w(os);
  const bool sheets = m.sheet.rows() > 0;
  w << (sheets ? "2\n" : "1\n");
  for (Eigen::Index e = 0; e < m.fibre.rows(); ++e) {
    w << m.fibre(e, 0) << ' ' << m.fibre(e, 1) << ' ' << m.fibre(e, 2);
    if (sheets) w << ' ' << m.sheet(e, 0) << ' ' << m.sheet(e, 1) << ' ' << m.sheet(e, 2);
    w << '\n';
  }
}

} // namespace

TetMesh read_opencarp(const std::string& base, bool binary) {
  TetMesh m;
  if (binary) {
    m.V = read_bpts(base + ".bpts");
    read_belem(base + ".belem", m.V.rows(), m);
  } else {
    m.V = read_pts(base + ".pts");
    read_elem(base + ".elem", m.V.rows(), m);
  }
  // Fibres: the file of the same kind first, else the other kind.
  const std::string lon = base + ".lon", blon = base + ".blon";
  const bool has_lon = exists(lon), has_blon = exists(blon);
  if (binary ? has_blon : (has_blon && !has_lon)) read_blon(blon, m.T.rows(), m);
  else if (has_lon) read_lon(lon, m.T.rows(), m);
  return m;
}

void write_opencarp(const std::string& base, const TetMesh& m, const WriteOptions& options) {
  if (m.sheet.rows() && !m.fibre.rows())
    throw UsageError(base + ": the mesh has sheets but no fibres; openCARP cannot store that");
  const bool bin = options.binary;
  AtomicFile pts(base + (bin ? ".bpts" : ".pts"));
  AtomicFile elem(base + (bin ? ".belem" : ".elem"));
  std::unique_ptr<AtomicFile> lon;
  if (bin) {
    write_bpts(pts.stream(), m.V);
    write_belem(elem.stream(), m);
  } else {
    write_pts(pts.stream(), m.V);
    write_elem(elem.stream(), m);
  }
  if (m.fibre.rows()) {
    lon = std::make_unique<AtomicFile>(base + (bin ? ".blon" : ".lon"));
    bin ? write_blon(lon->stream(), m) : write_lon(lon->stream(), m);
  }
  pts.commit();
  elem.commit();
  if (lon) {
    lon->commit();
  } else {
    // A fibre file left from an earlier mesh of the same name would be read with this one.
    std::remove((base + ".lon").c_str());
    std::remove((base + ".blon").c_str());
  }
}

} // namespace ecgtwin::io
