#pragma once
/// The morph path of `ecgtwin remesh` (docs/remesh.md "Morph"): a reference halo mesh, built
/// once per model for the unmoved heart (Gmsh + optimiser) and stored in the halo folder, is
/// deformed to a moved heart instead of meshing the halo afresh. The heart surface points go
/// to the moved heart's coordinates (by heart point id, any deformation), the halo boundary
/// points stay, and the free points follow a smooth extension of the displacement: a P1
/// Laplacian with Jacobian stiffening (element weights 1 / volume; Tezduyar et al. 1992,
/// Stein, Tezduyar & Benney 2003), solved by Jacobi-preconditioned conjugate gradients (Eigen,
/// single-threaded, deterministic; CHOLMOD simplicial took 157 s per solve at paper size). Large moves
/// are done in fractions: the rest of the move is solved on the current mesh, and the largest
/// fraction of it (1, 1/2, 1/4, ...) with no inverted tet and the minimum dihedral angle above
/// a floor is applied; then the tet optimiser (remesh/optimize.h) repairs the mesh before the
/// next solve.
/// Units: mm, deg.
#include "remesh/fill.h"
#include "remesh/optimize.h"

#include <string>

namespace ecgtwin::remesh {

/// A halo mesh tied to the ids of the parts it joins. Local point ids of `mesh`:
/// [0, ns) the halo boundary points (outer ids `boundary_points`), [ns, ns + nh) the heart
/// surface points (heart ids `heart_points`, ascending), then the free (interior) points.
struct HaloReference {
  Eigen::VectorXi boundary_points;  ///< ns outer ids
  Eigen::VectorXi heart_points;     ///< nh heart ids, ascending
  RegionMesh mesh;                  ///< mm; tets positively oriented
  /// The heart surface (heart ids, boundary_of order) and the heart tissues' tags (ascending)
  /// it was taken for, so that remesh need not extract it again; empty in a version-1 file.
  Tris heart_triangles;
  Eigen::VectorXi heart_tags;
};

/// Binary file (little-endian): "ECGTWIN-HALOREF2", int64 ns, nh, #V, #T, #tags, #triangles,
/// int32 outer ids (ns), int32 heart ids (nh), float64 points (#V by 3, row-major), int32
/// tets (#T by 4), int32 heart tags, int32 heart triangles (by 3). Written atomically.
/// Version 1 ("ECGTWIN-HALOREF1", without the counts, tags and triangles) is still read.
void write_reference(const std::string& path, const HaloReference& ref);
/// FormatError/IoError naming the file if it is not such a file or is inconsistent.
HaloReference read_reference(const std::string& path);

struct MorphOptions {
  int max_steps = 12;        ///< solves (one per accepted fraction) allowed; at least 1
  double step_floor_deg = 4; ///< a fraction is accepted if every tet keeps a min dihedral >= this
  /// Target of the optimiser between fractions, deg; <= 0 (default): the optimiser's own
  /// (a 12 deg target was no cheaper at paper size: the final pass then had more to do).
  double step_target_deg = 0;
  double min_fraction = 1.0 / 64; ///< smallest fraction of the move tried before giving up
  double tolerance = 1e-6;   ///< relative residual of the conjugate gradients
  int max_iterations = 5000; ///< per solve and component
  /// The optimiser between accepted fractions (its target_deg <= 0: none); bounded by
  /// optimize_seconds each (a cooperative time bound, in this process). The caller runs the
  /// final optimisation.
  OptimizeOptions optimize;
  double optimize_seconds = 120;
  /// check_region the result (AlgorithmError if it does not conform); remesh turns it off
  /// when its own final optimiser run checks the same mesh.
  bool check = true;
};

/// What the morph did, for quality.json.
struct MorphReport {
  int solves = 0, steps = 0;                 ///< solves done; fractions accepted
  long cg_iterations = 0;                    ///< the most conjugate-gradient iterations of one solve
  std::vector<double> fractions;             ///< cumulative fraction after each accepted step
  std::vector<double> step_min_deg;          ///< min dihedral right after each accepted move
  double seconds_solve = 0, seconds_optimize = 0, seconds = 0;
  double seconds_matrix = 0, seconds_cg = 0;  ///< parts of seconds_solve (the rest: the fraction checks)
  long optimizer_insertions = 0;
};

/// Deforms `ref` so that its heart surface points (local ns..ns+nh) are at `heart_surface`
/// (nh by 3, bit for bit at the end) and its halo boundary points stay. Returns a region mesh
/// with the reference's local point layout (frozen points first), checked against `boundary`
/// (local ids) by check_region if options.check. Throws AlgorithmError "morph: ..." if the step budget runs out
/// before the whole displacement is applied, a solve fails, or the result does not conform.
RegionMesh morph_halo(const HaloReference& ref, const Points& heart_surface, const Tris& boundary,
                      const MorphOptions& options, MorphReport& report);

} // namespace ecgtwin::remesh
