#include "forward/eikonal_activation.h"

#include "core/errors.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace ecgtwin::forward {
namespace {

long find_root(std::vector<long>& p, long x) {
  while (p[x] != x) x = p[x] = p[p[x]];
  return x;
}

std::string tissue_name(const TagTable& tags, int tag) {
  const std::string n = tags.name_of(tag);
  return n.empty() ? "tag " + std::to_string(tag) : n;
}

/// The nodes of at least one active tet (tissue with a conduction velocity), and the first
/// active tet of each (its tissue names the node in messages; -1 for passive nodes).
struct ActiveNodes {
  std::vector<char> active;
  std::vector<long> tet_of;
};

ActiveNodes active_nodes(const TetMesh& mesh, const TetMetrics& metrics) {
  const long nv = mesh.V.rows(), nt = mesh.T.rows();
  ActiveNodes n{std::vector<char>(nv, 0), std::vector<long>(nv, -1)};
  for (long t = 0; t < nt; ++t)
    if (!metrics.row(t).hasNaN())
      for (int k = 0; k < 4; ++k) {
        n.active[mesh.T(t, k)] = 1;
        if (n.tet_of[mesh.T(t, k)] < 0) n.tet_of[mesh.T(t, k)] = t;
      }
  return n;
}

/// Sources label the fronts in both schemes (a front a site: updates never interpolate
/// between the values of different sites, docs/forward_eikonal.md); the factored scheme
/// also corrects with them. A node site: every node a point source with the site's onset
/// and the metric of its first active tet. A ball site: one point source at its centre
/// (its nodes start at the exact times from it). Fills eo.sources and eo.initial_source.
void add_front_sources(const TetMesh& mesh, const TetMetrics& metrics, const ActiveNodes& nodes,
                       const std::vector<StimulusSite>& stimuli, const StimulusInit& si, EikonalOptions& eo) {
  const long nv = mesh.V.rows();
  eo.sources.clear();
  eo.initial_source.assign(nv, -1);
  std::vector<int> ball_source(stimuli.size(), -1);
  for (std::size_t s = 0; s < stimuli.size(); ++s)
    if (stimuli[s].ball) {
      FactorSource f;
      f.x0 = stimuli[s].centre;
      f.t = stimuli[s].onset_ms;
      f.metric = si.ball_metric[s];
      f.front = int(s);
      ball_source[s] = int(eo.sources.size());
      eo.sources.push_back(f);
    }
  for (long i = 0; i < nv; ++i) {
    if (!std::isfinite(si.time[i])) continue;
    const int s = si.site[i];
    if (ball_source[s] >= 0) {
      eo.initial_source[i] = ball_source[s];
      continue;
    }
    FactorSource f;
    f.x0 = mesh.V.row(i).transpose();
    f.t = si.time[i];
    for (int k = 0; k < 6; ++k) f.metric[k] = metrics(nodes.tet_of[i], k);
    f.front = s;
    eo.initial_source[i] = int(eo.sources.size());
    eo.sources.push_back(f);
  }
}

/// Throws UnreachedNodesError naming the regions of active nodes no front reached
/// (connected through active tets) and the largest of them, unless `o` allows them.
void refuse_unreached(const TetMesh& mesh, const TagTable& tags, const TetMetrics& metrics,
                      const ActiveNodes& nodes, const Activation& a, const ActivationOptions& o) {
  if (a.unreached_nodes == 0) return;
  const long nv = mesh.V.rows(), nt = mesh.T.rows();
  std::vector<long> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (long t = 0; t < nt; ++t) {
    if (metrics.row(t).hasNaN() || std::isfinite(a.time[mesh.T(t, 0)])) continue;
    for (int k = 1; k < 4; ++k) parent[find_root(parent, mesh.T(t, k))] = find_root(parent, mesh.T(t, 0));
  }
  std::vector<long> size(nv, 0);
  long regions = 0, largest = -1;
  for (long i = 0; i < nv; ++i)
    if (nodes.active[i] && !std::isfinite(a.time[i])) {
      const long r = find_root(parent, i);
      if (size[r]++ == 0) ++regions;
      if (largest < 0 || size[r] > size[largest] || (size[r] == size[largest] && r < largest)) largest = r;
    }
  if (o.allow_unreached) return;
  std::ostringstream m;
  m << o.mesh_name << ": " << a.unreached_nodes << " active node(s) in " << regions
    << " region(s) that no stimulus reaches; largest region " << size[largest] << " nodes, e.g. node "
    << largest << " at (" << mesh.V(largest, 0) << ", " << mesh.V(largest, 1) << ", " << mesh.V(largest, 2)
    << ") mm, tissue '" << tissue_name(tags, mesh.tag[nodes.tet_of[largest]])
    << "'; add a stimulus there or allow unreached nodes";
  throw UnreachedNodesError(m.str());
}

} // namespace

Activation compute_activation(const TetMesh& mesh, const TagTable& tags, const CvTable& cv,
                              const std::vector<StimulusSite>& stimuli, const ActivationOptions& o) {
  const long nv = mesh.V.rows();
  const TetMetrics metrics = tet_metrics(mesh, tags, cv, o.mesh_name);
  const ActiveNodes nodes = active_nodes(mesh, metrics);
  const StimulusInit si = stimulus_init(stimuli, mesh.V, mesh.T, metrics, nodes.active, o.stimuli_name);
  EikonalOptions eo = o.eikonal;
  eo.factor_correction = o.factored;
  add_front_sources(mesh, metrics, nodes, stimuli, si, eo);
  Activation a;
  a.time = solve_eikonal(mesh.V, mesh.T, metrics, si.time, eo, &a.stats);
  for (long i = 0; i < nv; ++i) {
    if (!nodes.active[i]) ++a.passive_nodes;
    else if (!std::isfinite(a.time[i])) ++a.unreached_nodes;
    else ++a.active_nodes;
  }
  refuse_unreached(mesh, tags, metrics, nodes, a, o);
  // Passive and (allowed) unreached nodes have no activation time: NaN.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.first = std::numeric_limits<double>::infinity();
  a.last = -a.first;
  for (long i = 0; i < nv; ++i) {
    if (!nodes.active[i] || !std::isfinite(a.time[i])) {
      a.time[i] = nan;
      continue;
    }
    a.first = std::min(a.first, a.time[i]);
    if (a.time[i] > a.last) a.last = a.time[i], a.last_node = i;
  }
  a.last_region = tissue_name(tags, mesh.tag[nodes.tet_of[a.last_node]]);
  return a;
}

} // namespace ecgtwin::forward
