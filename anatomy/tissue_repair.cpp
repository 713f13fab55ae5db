#include "anatomy/tissue_repair.h"

#include "core/errors.h"
#include "geometry/mesh_defects.h"
#include "geometry/submesh.h"
#include "geometry/tag_table.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace ecgtwin::anatomy {
namespace {

std::vector<char> group_mask(const TetMesh& m, const std::vector<int>& tags) {
  std::vector<char> in(size_t(m.T.rows()), 0);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    in[size_t(t)] = std::find(tags.begin(), tags.end(), m.tag(t)) != tags.end();
  return in;
}

// Vertex -> tets (CSR).
struct Star {
  std::vector<long> start, tets;
};

Star vertex_star(const TetMesh& m) {
  Star s;
  s.start.assign(size_t(m.V.rows()) + 1, 0);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) ++s.start[size_t(m.T(t, k)) + 1];
  for (size_t v = 1; v < s.start.size(); ++v) s.start[v] += s.start[v - 1];
  s.tets.resize(size_t(s.start.back()));
  std::vector<long> fill(s.start.begin(), s.start.end() - 1);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) s.tets[size_t(fill[size_t(m.T(t, k))]++)] = long(t);
  return s;
}

// The defects of one group's submesh, in parent point ids.
struct GroupDefects {
  std::vector<std::vector<long>> edges, vertices;
  MeshDefects all;
};

GroupDefects group_defects(const TetMesh& m, const std::vector<char>& in) {
  GroupDefects g;
  if (std::find(in.begin(), in.end(), 1) == in.end()) return g;
  const Submesh sub = extract_cells(m, in);
  DefectOptions o;
  o.max_examples = 1 << 30;
  g.all = validate_mesh(sub.mesh, o);
  auto parent = [&](const std::vector<long>& e) {
    std::vector<long> p;
    for (long v : e) p.push_back(sub.point_parent[Eigen::Index(v)]);
    return p;
  };
  for (const auto& e : g.all.nonmanifold_edges.examples) g.edges.push_back(parent(e));
  for (const auto& v : g.all.nonmanifold_vertices.examples) g.vertices.push_back(parent(v));
  return g;
}

bool allowed(const std::vector<int>& retaggable, int tag) {
  return retaggable.empty() || std::find(retaggable.begin(), retaggable.end(), tag) != retaggable.end();
}

// The most common tag among `tets` (ties: the smallest), restricted to `retaggable`; -1 if none.
int common_tag(const TetMesh& m, const std::vector<long>& tets, const std::vector<int>& retaggable) {
  std::map<int, int> n;
  for (long t : tets)
    if (allowed(retaggable, m.tag(t))) ++n[m.tag(t)];
  int best = -1, count = 0;
  for (const auto& [tag, c] : n)
    if (c > count) best = tag, count = c;
  return best;
}

// Re-tags the smaller side of the tets around `ids` (an edge: tets holding both points;
// a vertex: its star). Returns the number of tets changed.
long retag_around(TetMesh& m, const Star& star, const std::vector<char>& in, const std::vector<long>& ids,
                  const std::vector<int>& retaggable) {
  std::vector<long> inside, outside;
  for (long i = star.start[size_t(ids[0])]; i < star.start[size_t(ids[0]) + 1]; ++i) {
    const long t = star.tets[size_t(i)];
    bool all = true;
    for (size_t k = 1; k < ids.size(); ++k)
      all = all && (m.T.row(t).array() == int(ids[k])).any();
    if (all) (in[size_t(t)] ? inside : outside).push_back(t);
  }
  // A side can change if all its tets may be re-tagged and the other side offers a tag.
  auto feasible = [&](const std::vector<long>& change, const std::vector<long>& keep) {
    for (long t : change)
      if (!allowed(retaggable, m.tag(t))) return false;
    return common_tag(m, keep, retaggable) >= 0;
  };
  const bool can_fill = feasible(outside, inside), can_cut = feasible(inside, outside);
  if (!can_fill && !can_cut) return 0;
  const bool fill = can_fill && (!can_cut || outside.size() <= inside.size());
  const std::vector<long>& change = fill ? outside : inside;
  const int to = common_tag(m, fill ? inside : outside, retaggable);
  long n = 0;
  for (long t : change)
    if (m.tag(t) != to) m.tag(t) = to, ++n;
  return n;
}

std::string where(const TetMesh& m, const std::vector<long>& ids) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (long v : ids) x += m.V.row(v).transpose() / double(ids.size());
  char b[96];
  std::snprintf(b, sizeof b, " at (%.2f, %.2f, %.2f) mm", x.x(), x.y(), x.z());
  return b;
}

} // namespace

std::vector<TissueGroup> organ_groups() {
  namespace t = default_tag;
  const std::vector<int> heart{t::myocardium, t::endocardium, t::lv_blood, t::rv_blood};
  const std::vector<int> outside{t::lungs, t::liver, t::bone, t::fat, t::skin, t::torso};
  return {{"lv_blood", {t::lv_blood}, heart}, {"rv_blood", {t::rv_blood}, heart},
          {"lungs", {t::lungs}, outside}, {"liver", {t::liver}, outside}};
}

TissueRepairReport repair_tissue_submeshes(TetMesh& m, const std::vector<TissueGroup>& groups,
                                           const std::vector<int>& retaggable, int max_rounds) {
  TissueRepairReport r;
  std::map<std::string, std::pair<long, long>> per_group;
  const Star star = vertex_star(m); // topology only: the tags change, the tets do not
  for (; r.rounds < max_rounds; ++r.rounds) {
    long changed = 0;
    for (const TissueGroup& g : groups) {
      const std::vector<char> in = group_mask(m, g.tags);
      const GroupDefects d = group_defects(m, in);
      per_group[g.name].first += long(d.edges.size());
      per_group[g.name].second += long(d.vertices.size());
      r.edges += long(d.edges.size());
      r.vertices += long(d.vertices.size());
      const std::vector<int>& may = g.retaggable.empty() ? retaggable : g.retaggable;
      for (const auto& e : d.edges) changed += retag_around(m, star, in, e, may);
      if (d.edges.empty()) // vertices only once the edges are manifold (an edge's ends are pinched too)
        for (const auto& v : d.vertices) changed += retag_around(m, star, in, v, may);
    }
    r.retagged += changed;
    if (changed == 0) break;
  }
  for (const auto& [name, ev] : per_group)
    if (ev.first + ev.second > 0)
      r.repaired.push_back(name + ": " + std::to_string(ev.first) + " non-manifold edges, " +
                           std::to_string(ev.second) + " non-manifold vertices");
  return r;
}

std::vector<std::string> count_tissue_defects(const TetMesh& m, const std::vector<TissueGroup>& groups) {
  std::vector<std::string> out;
  for (const TissueGroup& g : groups) {
    const GroupDefects d = group_defects(m, group_mask(m, g.tags));
    if (!d.edges.empty() || !d.vertices.empty())
      out.push_back(g.name + ": " + std::to_string(d.edges.size()) + " non-manifold edges, " +
                    std::to_string(d.vertices.size()) + " non-manifold vertices");
  }
  return out;
}

void check_tissue_submeshes(const TetMesh& m, const std::vector<TissueGroup>& groups) {
  const MeshDefects whole = validate_mesh(m);
  if (const DefectList* d = whole.first())
    throw AlgorithmError("the model is not a valid mesh: " + describe(*d));
  for (const TissueGroup& g : groups) {
    const GroupDefects d = group_defects(m, group_mask(m, g.tags));
    if (!d.edges.empty())
      throw AlgorithmError("the " + g.name + " submesh has " + std::to_string(d.edges.size()) +
                           " non-manifold edges after repair: edge (" + std::to_string(d.edges[0][0]) + ", " +
                           std::to_string(d.edges[0][1]) + ")" + where(m, d.edges[0]));
    if (!d.vertices.empty())
      throw AlgorithmError("the " + g.name + " submesh has " + std::to_string(d.vertices.size()) +
                           " non-manifold vertices after repair: point " + std::to_string(d.vertices[0][0]) +
                           where(m, d.vertices[0]));
    if (const DefectList* k = d.all.first()) throw AlgorithmError("the " + g.name + " submesh: " + describe(*k));
  }
}

} // namespace ecgtwin::anatomy
