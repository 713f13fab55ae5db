// Gmsh MSH 4.1, ASCII and binary. Reading: gmsh_read.cpp parses the blocks; here node tags
// (sparse, unsorted) are mapped to rows, elements are put in element-tag order, and each
// element's tag is the physical tag of its entity (else the entity tag). Writing: one
// entity per tag with a physical group of that tag, one node block, element tags 1..n in
// mesh order, so that a round trip gives back identical arrays.
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats.h"
#include "io/formats_text.h"
#include "io/gmsh_read.h"

#include <algorithm>
#include <memory>
#include <numeric>
#include <set>
#include <unordered_map>

namespace ecgtwin::io {
namespace {

template <int K>
struct Cells {
  Eigen::Matrix<int, Eigen::Dynamic, K, Eigen::RowMajor> C;
  Eigen::VectorXi label;
  bool any_physical = false;
  std::set<std::pair<int, int>> entities;
};

/// Sorts V by node tag and returns a lookup tag -> row.
std::function<int(uint64_t)> order_nodes(const std::string& path, MshData& d) {
  const size_t n = d.node_tags.size();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  if (!std::is_sorted(d.node_tags.begin(), d.node_tags.end())) {
    std::stable_sort(perm.begin(), perm.end(),
                     [&](int a, int b) { return d.node_tags[a] < d.node_tags[b]; });
    Points V(d.V.rows(), 3);
    std::vector<uint64_t> tags(n);
    for (size_t i = 0; i < n; ++i) {
      V.row(static_cast<Eigen::Index>(i)) = d.V.row(perm[i]);
      tags[i] = d.node_tags[perm[i]];
    }
    d.V.swap(V);
    d.node_tags.swap(tags);
  }
  for (size_t i = 1; i < n; ++i)
    if (d.node_tags[i] == d.node_tags[i - 1])
      throw FormatError(path, "node tag " + std::to_string(d.node_tags[i]) + " appears twice");
  const uint64_t max_tag = n ? d.node_tags.back() : 0;
  if (max_tag <= 2 * static_cast<uint64_t>(n) + 1024) {
    auto dense = std::make_shared<std::vector<int>>(max_tag + 1, -1);
    for (size_t i = 0; i < n; ++i) (*dense)[d.node_tags[i]] = static_cast<int>(i);
    return [dense](uint64_t tag) { return tag < dense->size() ? (*dense)[tag] : -1; };
  }
  auto sparse = std::make_shared<std::unordered_map<uint64_t, int>>();
  sparse->reserve(n);
  for (size_t i = 0; i < n; ++i) (*sparse)[d.node_tags[i]] = static_cast<int>(i);
  return [sparse](uint64_t tag) {
    const auto it = sparse->find(tag);
    return it == sparse->end() ? -1 : it->second;
  };
}

template <int K>
Cells<K> assemble(const std::string& path, MshData& d) {
  const auto row_of = order_nodes(path, d);
  size_t total = 0;
  for (const auto& b : d.blocks) total += b.element_tags.size();
  std::vector<uint64_t> etag(total);
  std::vector<int> ids(total * K), label(total);
  Cells<K> out;
  size_t at = 0;
  for (const auto& b : d.blocks) {
    const auto phys = d.physical.find({b.dim, b.entity});
    const int lab = phys != d.physical.end() ? phys->second : b.entity;
    out.any_physical |= phys != d.physical.end();
    out.entities.insert({b.dim, b.entity});
    for (size_t e = 0; e < b.element_tags.size(); ++e, ++at) {
      etag[at] = b.element_tags[e];
      label[at] = lab;
      long long rows[K];
      for (int k = 0; k < K; ++k) {
        const uint64_t node = b.node_tags[e * K + k];
        rows[k] = row_of(node);
        if (rows[k] < 0)
          throw FormatError(path, "element tag " + std::to_string(etag[at]) + ": node tag " +
                                      std::to_string(node) + " is not in $Nodes");
        ids[at * K + k] = static_cast<int>(rows[k]);
      }
      const std::string problem = cell_problem(rows, K, d.V.rows());
      if (!problem.empty())
        throw FormatError(path, "element tag " + std::to_string(etag[at]) + ": " + problem);
    }
  }
  std::vector<size_t> perm(total);
  std::iota(perm.begin(), perm.end(), size_t{0});
  if (!std::is_sorted(etag.begin(), etag.end()))
    std::stable_sort(perm.begin(), perm.end(), [&](size_t a, size_t b) { return etag[a] < etag[b]; });
  out.C.resize(static_cast<Eigen::Index>(total), K);
  out.label.resize(static_cast<Eigen::Index>(total));
  for (size_t i = 0; i < total; ++i) {
    if (i && etag[perm[i]] == etag[perm[i - 1]])
      throw FormatError(path, "element tag " + std::to_string(etag[perm[i]]) + " appears twice");
    for (int k = 0; k < K; ++k) out.C(static_cast<Eigen::Index>(i), k) = ids[perm[i] * K + k];
    out.label(static_cast<Eigen::Index>(i)) = label[perm[i]];
  }
  return out;
}

/// Gmsh 4.1 values in text (space-separated, a line per record) or binary (raw, no
/// separators): the same calls write both.
struct MshWriter {
  TextWriter& w;
  bool binary;
  void size(uint64_t v) { binary ? w.bytes(&v, 8) : void(w << static_cast<long long>(v) << ' '); }
  void integer(int32_t v) { binary ? w.bytes(&v, 4) : void(w << v << ' '); }
  void real(double v) { binary ? w.bytes(&v, 8) : void(w << v << ' '); }
  void eol() {
    if (!binary) w << '\n';
  }
};

/// The entities: one per distinct label (or one, when there are no labels), entity tag =
/// label when all labels are positive, and the cells of each.
struct MshEntities {
  std::vector<int> labels;
  bool has_labels = false, label_is_entity = false;
  std::vector<std::vector<Eigen::Index>> members;
  int entity_of(size_t i) const { return label_is_entity ? labels[i] : static_cast<int>(i) + 1; }
};

MshEntities entities_of(const Eigen::VectorXi& label, Eigen::Index n) {
  MshEntities m;
  if (label.size()) m.labels.assign(label.data(), label.data() + label.size());
  std::sort(m.labels.begin(), m.labels.end());
  m.labels.erase(std::unique(m.labels.begin(), m.labels.end()), m.labels.end());
  m.has_labels = label.size() > 0;
  if (!m.has_labels) m.labels = {1};
  m.label_is_entity = m.labels.empty() || m.labels.front() > 0;
  m.members.resize(m.labels.size());
  for (Eigen::Index e = 0; e < n; ++e) {
    const size_t i = m.has_labels ? std::lower_bound(m.labels.begin(), m.labels.end(), label(e)) - m.labels.begin() : 0;
    m.members[i].push_back(e);
  }
  return m;
}

/// $Entities: every entity with the bounding box of its cells' points and its label.
template <class CellMatrix>
void write_entities(MshWriter& o, const Points& V, const CellMatrix& C, const MshEntities& m, int dim) {
  constexpr int K = CellMatrix::ColsAtCompileTime;
  o.w << "$Entities\n";
  for (int d = 0; d < 4; ++d) o.size(d == dim ? m.labels.size() : 0);
  o.eol();
  for (size_t i = 0; i < m.labels.size(); ++i) {
    Eigen::RowVector3d lo = Eigen::RowVector3d::Zero(), hi = lo;
    bool first = true;
    for (Eigen::Index e : m.members[i])
      for (int k = 0; k < K; ++k) {
        const Eigen::RowVector3d p = V.row(C(e, k));
        lo = first ? p : lo.cwiseMin(p);
        hi = first ? p : hi.cwiseMax(p);
        first = false;
      }
    o.integer(m.entity_of(i));
    for (int k = 0; k < 3; ++k) o.real(lo(k));
    for (int k = 0; k < 3; ++k) o.real(hi(k));
    if (m.has_labels) {
      o.size(1);
      o.integer(m.labels[i]);
    } else {
      o.size(0);
    }
    o.size(0); // no bounding entities
    o.eol();
  }
  if (o.binary) o.w << '\n';
  o.w << "$EndEntities\n";
}

/// $Nodes: all points in one block of the first entity, tags 1..n.
void write_nodes(MshWriter& o, const Points& V, const MshEntities& m, int dim) {
  o.w << "$Nodes\n";
  const uint64_t nv = static_cast<uint64_t>(V.rows());
  o.size(nv ? 1 : 0); o.size(nv); o.size(nv ? 1 : 0); o.size(nv);
  o.eol();
  if (nv) {
    o.integer(dim); o.integer(m.entity_of(0)); o.integer(0); o.size(nv);
    o.eol();
    for (uint64_t i = 0; i < nv; ++i) {
      o.size(i + 1);
      o.eol();
    }
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      o.real(V(i, 0)); o.real(V(i, 1)); o.real(V(i, 2));
      o.eol();
    }
  }
  if (o.binary) o.w << '\n';
  o.w << "$EndNodes\n";
}

/// $Elements: one block per entity, element tags 1..n in cell order.
template <class CellMatrix>
void write_elements(MshWriter& o, const CellMatrix& C, const MshEntities& m, int type, int dim) {
  constexpr int K = CellMatrix::ColsAtCompileTime;
  const Eigen::Index n = C.rows();
  o.w << "$Elements\n";
  o.size(n ? m.labels.size() : 0); o.size(static_cast<uint64_t>(n)); o.size(n ? 1 : 0);
  o.size(static_cast<uint64_t>(n));
  o.eol();
  for (size_t i = 0; i < m.labels.size() && n; ++i) {
    o.integer(dim); o.integer(m.entity_of(i)); o.integer(type); o.size(m.members[i].size());
    o.eol();
    for (Eigen::Index e : m.members[i]) {
      o.size(static_cast<uint64_t>(e) + 1);
      for (int k = 0; k < K; ++k) o.size(static_cast<uint64_t>(C(e, k)) + 1);
      o.eol();
    }
  }
  if (o.binary) o.w << '\n';
  o.w << "$EndElements\n";
}

/// Writes one mesh of K-node cells of Gmsh `type` and dimension `dim`, one entity per label.
template <class CellMatrix>
void write_generic(std::ostream& os, const Points& V, const CellMatrix& C,
                   const Eigen::VectorXi& label, int type, int dim, bool binary) {
  const MshEntities m = entities_of(label, C.rows());
  TextWriter w(os);
  MshWriter o{w, binary};
  w << "$MeshFormat\n4.1 " << (binary ? "1" : "0") << " 8\n";
  if (binary) {
    o.integer(1);
    w << '\n';
  }
  w << "$EndMeshFormat\n";
  write_entities(o, V, C, m, dim);
  write_nodes(o, V, m, dim);
  write_elements(o, C, m, type, dim);
}

} // namespace

TetMesh read_msh(const std::string& path) {
  const std::string data = read_file(path);
  MshData d = parse_msh(path, data, [](int dim, int type, std::string& refusal) {
    if (type == 4) return true;
    if (dim == 3) refusal = msh_element_name(type) + " is not supported in a volume mesh, only 4-node tetrahedra (type 4)";
    return false; // lower-dimensional (boundary) elements are skipped
  });
  auto cells = assemble<4>(path, d);
  if (cells.C.rows() == 0 && !d.blocks.empty()) throw FormatError(path, "no tetrahedra");
  TetMesh m;
  m.V.swap(d.V);
  m.T = std::move(cells.C);
  m.tag = std::move(cells.label);
  return m;
}

SurfaceMesh read_msh_surface(const std::string& path) {
  const std::string data = read_file(path);
  MshData d = parse_msh(path, data, [](int dim, int type, std::string& refusal) {
    if (type == 2) return true;
    if (dim >= 2) refusal = msh_element_name(type) + " is not supported in a surface, only 3-node triangles (type 2)";
    return false; // points and lines are skipped
  });
  auto cells = assemble<3>(path, d);
  SurfaceMesh m;
  m.V.swap(d.V);
  m.F = std::move(cells.C);
  // Labels: physical tags (else entity tags); a single entity without a physical group
  // carries no labels.
  if (cells.any_physical || cells.entities.size() > 1) m.label = std::move(cells.label);
  return m;
}

void write_msh(std::ostream& os, const TetMesh& mesh, const WriteOptions& options) {
  write_generic(os, mesh.V, mesh.T, mesh.tag, 4, 3, options.binary);
}

void write_msh_surface(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions& options) {
  write_generic(os, mesh.V, mesh.F, mesh.label, 2, 2, options.binary);
}

} // namespace ecgtwin::io
