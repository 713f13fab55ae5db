// MEDIT .mesh (ASCII): MeshVersionFormatted 1|2, Dimension 3, Vertices (x y z ref),
// Tetrahedra / Triangles (1-based ids, ref = tag), End. Keywords are case insensitive and,
// since the file is read as a stream of tokens, may be split across lines; '#' starts a
// comment. Other known sections are skipped (lower-dimensional ones) or refused.
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats.h"
#include "io/formats_text.h"

#include <climits>

namespace ecgtwin::io {
namespace {

struct Section {
  const char* name; // lower case
  int ints;         // integers per record (ids and ref)
  int reals;        // reals per record (before the ints)
  int dim;          // dimension of the element (-1: not an element)
};

const Section kSections[] = {
    {"vertices", 1, 3, 0},          {"edges", 3, 0, 1},          {"triangles", 4, 0, 2},
    {"quadrilaterals", 5, 0, 2},    {"tetrahedra", 5, 0, 3},     {"hexahedra", 9, 0, 3},
    {"prisms", 7, 0, 3},            {"pyramids", 6, 0, 3},       {"corners", 1, 0, -1},
    {"ridges", 1, 0, -1},           {"requiredvertices", 1, 0, -1},
    {"requirededges", 1, 0, -1},    {"requiredtriangles", 1, 0, -1},
    {"normals", 0, 3, -1},          {"normalatvertices", 2, 0, -1},
    {"tangents", 0, 3, -1},         {"tangentatvertices", 2, 0, -1},
    {"tangentatedges", 3, 0, -1},   {"identifier", 0, 0, -1},
};

const Section* find_section(const std::string& key) {
  for (const auto& s : kSections)
    if (key == s.name) return &s;
  return nullptr;
}

/// Reads the file; `want` is "tetrahedra" (volume) or "triangles" (surface). Cells of the
/// wanted kind go to `cells` (0-based) and `refs`.
void read_medit_file(const std::string& path, const std::string& want, Points& V,
                     std::vector<int>& cells, std::vector<int>& refs, bool& has_cells) {
  const std::string data = read_file(path);
  TextScanner s(path, data, '#');
  const int K = want == "tetrahedra" ? 4 : 3;
  bool version = false, dimension = false, vertices = false;
  has_cells = false;
  while (true) {
    if (s.at_end()) {
      if (!version) s.fail("empty file: expected MeshVersionFormatted");
      break; // "End" is optional in practice
    }
    const std::string key = lower(s.token("keyword"));
    if (key == "end") break;
    if (!version) {
      if (key != "meshversionformatted") s.fail("the file must start with MeshVersionFormatted");
      const long long v = s.integer("mesh version", LLONG_MIN, LLONG_MAX);
      if (v != 1 && v != 2) s.fail("MeshVersionFormatted " + std::to_string(v) + " is not supported (1 or 2)");
      version = true;
      continue;
    }
    if (key == "dimension") {
      const long long d = s.integer("dimension", LLONG_MIN, LLONG_MAX);
      if (d != 3) s.fail("Dimension " + std::to_string(d) + " is not supported, only 3");
      dimension = true;
      continue;
    }
    const Section* sec = find_section(key);
    if (!sec) s.fail("unknown keyword " + printable(key));
    if (!dimension && sec->dim >= 0) s.fail(std::string(sec->name) + " before Dimension");
    if (sec->ints == 0 && sec->reals == 0) { // Identifier: the rest of the line
      s.skip_line();
      continue;
    }
    const long long n = s.integer((std::string("number of ") + sec->name).c_str(), 0, INT_MAX);
    s.check_count(n, 2 * static_cast<size_t>(sec->ints + sec->reals), sec->name);
    if (key == "vertices") {
      if (vertices) s.fail("second Vertices section");
      vertices = true;
      V.resize(n, 3);
      for (long long i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) V(i, k) = s.real("coordinate");
        s.integer("vertex reference", INT_MIN, INT_MAX);
      }
      continue;
    }
    const bool wanted = key == want;
    if (!wanted && sec->dim >= (K == 4 ? 3 : 2) && n > 0)
      s.fail(std::string(sec->name) + " are not supported in a " +
             (K == 4 ? "volume mesh, only Tetrahedra" : "surface, only Triangles"));
    if (wanted) {
      // Several sections of the wanted kind (meshio writes one per block) are appended.
      if (!vertices) s.fail(std::string(sec->name) + " before Vertices");
      has_cells = true;
      const size_t first = refs.size();
      cells.resize((first + static_cast<size_t>(n)) * K);
      refs.resize(first + static_cast<size_t>(n));
      for (long long i = 0; i < n; ++i) {
        const size_t e = first + static_cast<size_t>(i);
        long long ids[4];
        for (int k = 0; k < K; ++k) ids[k] = s.integer("vertex id") - 1;
        const std::string problem = cell_problem(ids, K, V.rows());
        if (!problem.empty())
          s.fail(std::string(sec->name) + " " + std::to_string(i + 1) + ": " + problem +
                 " (0-based; the file counts from 1)");
        for (int k = 0; k < K; ++k) cells[e * K + k] = static_cast<int>(ids[k]);
        refs[e] = static_cast<int>(s.integer("reference", INT_MIN, INT_MAX));
      }
      continue;
    }
    for (long long i = 0; i < n; ++i) { // skipped section: still checked as numbers
      for (int k = 0; k < sec->reals; ++k) s.real("value");
      for (int k = 0; k < sec->ints; ++k) s.integer("value");
    }
  }
  if (!vertices) s.fail("no Vertices section");
}

template <class CellMatrix>
void write_medit_file(std::ostream& os, const Points& V, const CellMatrix& C,
                      const Eigen::VectorXi& ref, const char* name) {
  TextWriter w(os);
  w << "MeshVersionFormatted 2\nDimension 3\n\nVertices\n" << static_cast<long long>(V.rows()) << '\n';
  for (Eigen::Index i = 0; i < V.rows(); ++i) w << V(i, 0) << ' ' << V(i, 1) << ' ' << V(i, 2) << " 0\n";
  w << '\n' << name << '\n' << static_cast<long long>(C.rows()) << '\n';
  for (Eigen::Index e = 0; e < C.rows(); ++e) {
    for (int k = 0; k < C.cols(); ++k) w << C(e, k) + 1 << ' ';
    w << (ref.size() ? ref(e) : 0) << '\n';
  }
  w << "\nEnd\n";
}

} // namespace

TetMesh read_medit(const std::string& path) {
  TetMesh m;
  std::vector<int> cells, refs;
  bool has = false;
  read_medit_file(path, "tetrahedra", m.V, cells, refs, has);
  if (!has) throw FormatError(path, "no Tetrahedra section");
  m.T = Eigen::Map<const Tets>(cells.data(), static_cast<Eigen::Index>(refs.size()), 4);
  m.tag = Eigen::Map<const Eigen::VectorXi>(refs.data(), static_cast<Eigen::Index>(refs.size()));
  return m;
}

SurfaceMesh read_medit_surface(const std::string& path) {
  SurfaceMesh m;
  std::vector<int> cells, refs;
  bool has = false;
  read_medit_file(path, "triangles", m.V, cells, refs, has);
  if (!has) throw FormatError(path, "no Triangles section");
  m.F = Eigen::Map<const Tris>(cells.data(), static_cast<Eigen::Index>(refs.size()), 3);
  m.label = Eigen::Map<const Eigen::VectorXi>(refs.data(), static_cast<Eigen::Index>(refs.size()));
  return m;
}

void write_medit(std::ostream& os, const TetMesh& mesh, const WriteOptions&) {
  write_medit_file(os, mesh.V, mesh.T, mesh.tag, "Tetrahedra");
}

void write_medit_surface(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions&) {
  write_medit_file(os, mesh.V, mesh.F, mesh.label, "Triangles");
}

} // namespace ecgtwin::io
