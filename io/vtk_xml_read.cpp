// VTK XML readers: read_vtu (tetrahedra) and read_vtp (triangles).
#include "core/atomic_file.h"
#include "io/formats.h"
#include "io/vtk_xml_codec.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <optional>

namespace ecgtwin::io {
namespace {
using namespace vtk;

struct Parsed {
  FileBytes data;
  Where w;
  XmlDoc doc;
  XmlContext c;
  int piece = -1;
  explicit Parsed(const std::string& path) : data(path), w{path, data.view()},
                                             doc(parse_xml(w)), c{w, doc, {}} {}
  const XmlElement& el(int e) const { return doc.elements[size_t(e)]; }
  [[noreturn]] void fail(int e, const std::string& m) const { w.fail_at(el(e).pos, m); }
};

// Root checks, file-wide settings and the single <Piece>.
void open_piece(Parsed& p, const char* dataset, const char* ext) {
  const XmlElement& root = p.el(0);
  if (root.name != "VTKFile")
    p.fail(0, "root element <" + std::string(root.name) + "> is not <VTKFile>");
  const std::string* type = root.attr("type");
  if (!type || *type != dataset)
    p.fail(0, std::string("VTKFile type is \"") + (type ? *type : "") + "\", a ." + ext +
                  " file is " + dataset);
  if (const std::string* bo = root.attr("byte_order")) {
    if (*bo == "BigEndian") p.c.settings.big_endian = true;
    else if (*bo != "LittleEndian") p.fail(0, "unknown byte_order \"" + *bo + "\"");
  }
  if (const std::string* ht = root.attr("header_type")) {
    if (*ht == "UInt64") p.c.settings.header64 = true;
    else if (*ht != "UInt32") p.fail(0, "unsupported header_type \"" + *ht + "\"");
  }
  if (const std::string* comp = root.attr("compressor")) {
    if (*comp == "vtkZLibDataCompressor") p.c.settings.zlib = true;
    else if (!comp->empty())
      p.fail(0, "unsupported compressor \"" + *comp + "\" (only vtkZLibDataCompressor)");
  }
  const auto grids = p.doc.children(0, dataset);
  if (grids.size() != 1) p.fail(0, std::string("expected one <") + dataset + "> element");
  const auto pieces = p.doc.children(grids[0], "Piece");
  if (pieces.empty()) p.fail(grids[0], "no <Piece>");
  if (pieces.size() > 1)
    p.fail(pieces[1], std::to_string(pieces.size()) + " pieces; only single-piece files are read");
  p.piece = pieces[0];
}

size_t count_attr(const Parsed& p, int e, const char* name, bool required) {
  const std::string* v = p.el(e).attr(name);
  if (!v) {
    if (required) p.fail(e, std::string("missing attribute ") + name);
    return 0;
  }
  long long n = -1;
  const auto r = std::from_chars(v->data(), v->data() + v->size(), n);
  if (r.ec != std::errc() || r.ptr != v->data() + v->size() || n < 0 || n > INT_MAX)
    p.fail(e, std::string(name) + "=\"" + *v + "\" is not a count in [0, 2^31)");
  return size_t(n);
}

std::optional<ArrayRef> find_array(const Parsed& p, int parent, const char* name) {
  for (int a : p.doc.children(parent, "DataArray")) {
    const std::string* n = p.el(a).attr("Name");
    if (n && *n == name) return array_ref(p.c, a);
  }
  return std::nullopt;
}

int one_child(const Parsed& p, int parent, const char* name) {
  const auto v = p.doc.children(parent, name);
  if (v.size() != 1) p.fail(parent, std::string("expected one <") + name + "> in <Piece>");
  return v[0];
}

Points read_points(const Parsed& p, size_t n) {
  const int pts = one_child(p, p.piece, "Points");
  const auto arrays = p.doc.children(pts, "DataArray");
  if (arrays.size() != 1) p.fail(pts, "<Points> must hold one DataArray");
  const ArrayRef a = array_ref(p.c, arrays[0]);
  if (!a.numeric || a.ncomp != 3) p.fail(a.elem, "Points must be a numeric array of 3 components");
  check_fits(p.c, a, 3 * n);
  Points V(Eigen::Index(n), 3);
  read_values(p.c, a, 3 * n, V.data());
  const size_t bad = first_non_finite(V.data(), 3 * n);
  if (bad < 3 * n)
    p.fail(a.elem, "point " + std::to_string(bad / 3) + " has a non-finite coordinate");
  return V;
}

template <class Int>
void read_ints(const Parsed& p, const ArrayRef& a, size_t n, Int* out) {
  if (!a.numeric || is_float(a.type) || a.ncomp != 1)
    p.fail(a.elem, "DataArray '" + a.name + "' must be a one-component integer array");
  read_values(p.c, a, n, out);
}

std::vector<int64_t> read_ints(const Parsed& p, const ArrayRef& a, size_t n) {
  check_fits(p.c, a, n);
  std::vector<int64_t> v(n);
  read_ints(p, a, n, v.data());
  return v;
}

// Cells as connectivity + end offsets, each of `nv` points, into ids (ncells × nv);
// `kind` names the cells (tetra/triangle) for messages. Ids are checked against npts.
void read_cells(const Parsed& p, int cells, size_t ncells, size_t nv, size_t npts,
                const char* kind, int* ids) {
  const auto off = find_array(p, cells, "offsets");
  const auto conn = find_array(p, cells, "connectivity");
  if (!off || !conn) p.fail(cells, "cells need 'connectivity' and 'offsets' arrays");
  const auto offsets = read_ints(p, *off, ncells);
  int64_t prev = 0;
  for (size_t i = 0; i < ncells; ++i) {
    const int64_t k = offsets[i] - prev;
    if (k != int64_t(nv)) {
      if (offsets[i] < prev)
        p.fail(off->elem, "offsets decrease at cell " + std::to_string(i));
      p.fail(off->elem, "cell " + std::to_string(i) + " has " + std::to_string(k) +
                            " points" + (nv == 3 && k == 4 ? " (a quad)" : "") +
                            "; only " + kind + " cells of " + std::to_string(nv) +
                            " points are read");
    }
    prev = offsets[i];
  }
  check_fits(p.c, *conn, ncells * nv);
  read_ints(p, *conn, ncells * nv, ids);
  const size_t n = ncells * nv;
  size_t bad = n;
  for (size_t i = 0; i < n; ++i) // branch-free scan; the message needs only the first
    bad = (unsigned(ids[i]) >= npts && bad == n) ? i : bad;
  if (bad < n)
    p.fail(conn->elem, "cell " + std::to_string(bad / nv) + " refers to point " +
                           (ids[bad] == INT_MIN ? std::string("out of int range")
                                                : std::to_string(ids[bad])) +
                           ", there are " + std::to_string(npts) + " points");
}

// A cell array read straight into a #cells × 3 matrix (fibres, sheets): the first of
// `names` present wins, as in take_special.
struct Direct {
  const std::vector<std::string>* names;
  Vectors* out;
};

// Every numeric array of a <PointData>/<CellData> section, n tuples each; arrays chosen
// by `direct` go to their matrix instead (no copy of a 100 MB fibre field).
DataArrays read_section(const Parsed& p, const char* section, size_t n,
                        const std::vector<Direct>& direct = {}) {
  std::vector<ArrayRef> arrays;
  for (int s : p.doc.children(p.piece, section))
    for (int e : p.doc.children(s, "DataArray")) {
      ArrayRef a = array_ref(p.c, e);
      if (!a.numeric) continue; // String and Bit arrays have no place in the mesh model
      if (a.name.empty()) a.name = "array" + std::to_string(arrays.size());
      arrays.push_back(std::move(a));
    }
  std::vector<bool> done(arrays.size(), false);
  for (const Direct& d : direct)
    for (const std::string& want : *d.names) {
      const auto it = std::find_if(arrays.begin(), arrays.end(),
                                   [&](const ArrayRef& a) { return a.name == want; });
      if (it == arrays.end()) continue;
      if (it->ncomp != 3) p.fail(it->elem, "cell array '" + want + "' must have 3 components");
      check_fits(p.c, *it, 3 * n);
      d.out->resize(Eigen::Index(n), 3);
      read_values(p.c, *it, 3 * n, d.out->data());
      const size_t bad = first_non_finite(d.out->data(), 3 * n);
      if (bad < 3 * n)
        p.fail(it->elem, "cell array '" + want + "': cell " + std::to_string(bad / 3) +
                             " has a non-finite component");
      done[size_t(it - arrays.begin())] = true;
      break;
    }
  DataArrays out;
  for (size_t i = 0; i < arrays.size(); ++i) {
    if (done[i]) continue;
    const ArrayRef& a = arrays[i];
    check_fits(p.c, a, n * size_t(a.ncomp));
    DataArray d(Eigen::Index(n), a.ncomp);
    read_values(p.c, a, n * size_t(a.ncomp), d.data());
    out[a.name] = std::move(d);
  }
  return out;
}

} // namespace

TetMesh read_vtu(const std::string& path) {
  Parsed p(path);
  open_piece(p, "UnstructuredGrid", "vtu");
  const size_t np = count_attr(p, p.piece, "NumberOfPoints", true);
  const size_t nc = count_attr(p, p.piece, "NumberOfCells", true);
  TetMesh m;
  m.V = read_points(p, np);
  const int cells = one_child(p, p.piece, "Cells");
  const auto types = find_array(p, cells, "types");
  if (!types) p.fail(cells, "<Cells> has no 'types' array");
  check_fits(p.c, *types, nc);
  std::vector<int> t(nc);
  read_ints(p, *types, nc, t.data());
  for (size_t i = 0; i < nc; ++i)
    if (t[i] != kVtkTetra)
      p.fail(types->elem, "cell " + std::to_string(i) + " is a " + cell_type_name(t[i]) +
                              " (VTK type " + std::to_string(t[i]) +
                              "); only tetra cells are read");
  m.T.resize(Eigen::Index(nc), 4);
  read_cells(p, cells, nc, 4, np, "tetra", m.T.data());
  m.point_data = read_section(p, "PointData", np);
  m.cell_data = read_section(p, "CellData", nc,
                             {{&fibre_names(), &m.fibre}, {&sheet_names(), &m.sheet}});
  const std::string err = take_special(m.cell_data, nc, false, m.tag, nullptr, nullptr);
  if (!err.empty()) p.fail(p.piece, err);
  return m;
}

SurfaceMesh read_vtp(const std::string& path) {
  Parsed p(path);
  open_piece(p, "PolyData", "vtp");
  const size_t np = count_attr(p, p.piece, "NumberOfPoints", true);
  const size_t nf = count_attr(p, p.piece, "NumberOfPolys", false);
  for (const char* other : {"Verts", "Lines", "Strips"}) {
    const size_t k = count_attr(p, p.piece, (std::string("NumberOf") + other).c_str(), false);
    if (k > 0)
      p.fail(p.piece, std::to_string(k) + " " + other +
                          " cells; only triangles (in <Polys>) are read");
  }
  SurfaceMesh m;
  m.V = read_points(p, np);
  const auto polys = p.doc.children(p.piece, "Polys");
  if (polys.size() > 1) p.fail(p.piece, "more than one <Polys>");
  if (nf > 0 && polys.empty()) p.fail(p.piece, "NumberOfPolys > 0 but no <Polys>");
  m.F.resize(Eigen::Index(nf), 3);
  if (nf > 0) read_cells(p, polys[0], nf, 3, np, "triangle", m.F.data());
  m.point_data = read_section(p, "PointData", np);
  m.cell_data = read_section(p, "CellData", nf);
  const std::string err = take_special(m.cell_data, nf, true, m.label, nullptr, nullptr);
  if (!err.empty()) p.fail(p.piece, err);
  return m;
}

} // namespace ecgtwin::io
