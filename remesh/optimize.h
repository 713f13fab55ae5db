#pragma once
/// A deterministic tetrahedral quality-improvement pass with frozen boundaries (in the
/// spirit of Klingner & Shewchuk's Stellar, 2007, and Freitag & Ollivier-Gooch, 1997):
/// the tets below a target minimum dihedral angle are worked on, worst first, by
/// topological moves on interior faces and edges (2-3 flips, 3-2 flips and general edge
/// removal over rings of 3..max_ring tets, choosing the ring's triangulation by Klincsek's
/// dynamic programme), by smoothing of the free points (non-smooth gradient ascent of the
/// smallest dihedral angle of the incident tets, with a line search) and by point
/// insertion inside a bad tet followed by the same moves. Every move is kept only if the
/// worst tet it creates is better than the worst one it removes and nothing inverts, so
/// the minimum dihedral angle never decreases. Faces with one tet (the region's boundary)
/// and the first `n_frozen` points are never changed. Single-threaded; every choice is
/// ordered by (quality, sorted ids), so the result is a function of the input only.
/// Units: the input's (mm), angles in degrees.
#include "remesh/fill.h"

#include <string>

namespace ecgtwin::remesh {

struct OptimizeOptions {
  double target_deg = 18;  ///< tets whose minimum dihedral angle is below this are worked on
  int max_passes = 12;     ///< passes over the bad tets (each: flips, smoothing, insertion)
  double seconds = 0;      ///< > 0: stop starting new passes after this (makes the result
                           ///< depend on the machine's speed; the remesh verb uses 0)
  bool flips = true;       ///< 2-3 / 3-2 flips and edge removal
  bool smooth = true;      ///< smoothing of free points
  bool insert = true;      ///< point insertion in the tets left below the target
  int max_ring = 7;        ///< largest ring of tets around an edge that edge removal tries
};

/// Counters of one optimisation, for quality.json.
struct OptimizeReport {
  long flips23 = 0, flips32 = 0, edge_removals = 0;  ///< edge removals: rings of >= 4 tets
  long smooths = 0;        ///< point moves kept
  long insertions = 0;     ///< points inserted
  int passes = 0;
  double before_min_deg = 0, after_min_deg = 0;
  long below_target_before = 0, below_target_after = 0;
  double seconds = 0;
};

/// Improves the tetrahedral mesh (V, T) (#V by 3, mm; #T by 4, positively oriented, a
/// conforming region mesh whose boundary faces are its faces with one tet). The points
/// [0, n_frozen) must include every boundary point; they and the boundary faces are kept
/// bit for bit. Returns the improved mesh: points [0, #V) in place (free ones possibly
/// moved), then inserted points; tets in no particular order (callers canonicalise).
RegionMesh optimize_tets(const Points& V, const Tets& T, int n_frozen, const OptimizeOptions& options,
                         OptimizeReport& report);

/// optimize_tets in this process with the cooperative time bound `bound_seconds` (> 0: no
/// new pass is started after it, so a run that long depends on the machine's speed; the
/// options' own `seconds` if smaller), canonicalised, and (if `check`) checked against
/// `boundary` by check_region (AlgorithmError if it does not conform).
RegionMesh optimize_halo(const RegionMesh& halo, int n_frozen, const Tris& boundary, const OptimizeOptions& options,
                         double bound_seconds, OptimizeReport& report, bool check = true);

/// The smallest of the six dihedral angles of the tet (a, b, c, d), degrees
/// (geometry's tet_min_dihedral_angle); -1 if its signed volume (tet_signed_volume) is not
/// positive.
double tet_min_dihedral(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& d);

} // namespace ecgtwin::remesh
