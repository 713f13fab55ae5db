#pragma once
/// Internal to remesh/optimize*.cpp: the mutable tet mesh the optimiser works on and its
/// moves (flips and edge removal, smoothing, insertion). Not a public API.
#include "remesh/optimize.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace ecgtwin::remesh::opt {

using Tet = std::array<int, 4>;

/// Outward faces of a positively oriented tet, as (x, y, z): vol(x, y, z, apex) < 0.
extern const int kOutward[4][3];

/// Tets with an alive flag, their qualities (tet_min_dihedral) and per-point incident tet
/// lists (alive tets only, in insertion order). Killed tets keep their slot.
struct DynMesh {
  std::vector<Eigen::Vector3d> P;
  int n_frozen = 0;
  std::vector<Tet> T;
  std::vector<double> q;
  std::vector<char> alive;
  std::vector<std::vector<int>> inc;

  DynMesh(const Points& V, const Tets& T, int n_frozen);
  double quality(const Tet& t) const;
  double quality_at(const Tet& t, int v, const Eigen::Vector3d& x) const;  ///< with point v at x
  int add(const Tet& t);                 ///< appends (no orientation check); returns the id
  void kill(int t);
  void revive(int t);
  bool has_edge(int a, int b) const;
  std::vector<int> tets_with(int a, int b) const;    ///< alive tets containing a and b, sorted
  int across(int t, int face) const;                 ///< the tet across face `face` (opposite vertex `face`) or -1
};

/// What was changed by an attempted move, to undo it.
struct Journal {
  std::vector<int> added, killed;
  int point = -1;
  Eigen::Vector3d old_position = Eigen::Vector3d::Zero();
  bool new_point = false;
  void undo(DynMesh& m);
};

/// The best topological move among the edge removals (rings of 3..max_ring tets) of t's six
/// edges and the 2-3 flips of its four faces that raises the worst quality of its cavity;
/// applied if there is one (then true). Counters go to `r`.
bool improve_topology(DynMesh& m, int t, int max_ring, OptimizeReport& r, Journal* j = nullptr);

/// Moves free point v to raise the smallest dihedral angle of its incident tets (a few
/// steps of non-smooth steepest ascent with a backtracking line search); true if moved.
bool smooth_point(DynMesh& m, int v, Journal* j = nullptr);

/// Inserts a point in the bad tet t (the cavity of the tets whose circumsphere contains
/// it, stopping at boundary faces, star-shaped from it), smooths it and flips around it;
/// kept (true) only if the worst quality over the touched tets rises above `old_min`.
bool insert_point(DynMesh& m, int t, int max_ring, OptimizeReport& r);

} // namespace ecgtwin::remesh::opt
