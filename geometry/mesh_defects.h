#pragma once
/// Validation of a tetrahedral mesh: every defect kind a solver or remesher trips over,
/// each with its count and the first few offending entities.
///
/// What is checked (in this order, the order of MeshDefects::all()):
/// - nonfinite_points: a coordinate is NaN or ±inf (entity: point id).
/// - ids_out_of_range: a tet refers to a point id < 0 or ≥ #V (entity: tet id).
/// - repeated_ids: a tet uses the same point twice (entity: tet id).
/// - degenerate_tets: |volume| ≤ degenerate_tolerance · ℓ³, ℓ the tet's longest edge (a
///   scale-free test: a regular tet has |V|/ℓ³ = 1/(6√2) ≈ 0.118); also zero volume.
/// - inverted_tets: volume < 0 and not degenerate (entity: tet id).
/// - duplicate_points: two points with exactly equal coordinates (found by sorting,
///   O(n log n)); each point equal to a lower-numbered one counts once (entity: the pair
///   {point, the lowest-numbered equal point}).
/// - unreferenced_points: no tet uses the point (entity: point id).
/// - nonmanifold_faces: a triangle shared by more than two tets (entity: its 3 point ids).
/// - folded_faces: an interior face whose two tets' opposite vertices lie strictly on the
///   same side of its plane, i.e. the tets overlap (a geometric test, independent of the
///   vertex order; entity: the 3 point ids).
/// - nonmanifold_edges: an edge of the boundary surface (faces with one tet) used by more
///   than two boundary faces, e.g. two tets meeting only at an edge (entity: 2 point ids).
/// - nonmanifold_vertices: a vertex of the boundary surface whose boundary faces form more
///   than one fan (connected through boundary edges at that vertex), e.g. two tets meeting
///   only at a vertex (entity: point id).
/// The face and edge checks skip tets with out-of-range or repeated ids.
#include "core/mesh.h"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ecgtwin {

struct DefectOptions {
  double degenerate_tolerance = 1e-12; ///< relative: |V| ≤ tol · (longest edge)³
  int max_examples = 10;               ///< entities listed per defect kind
};

/// One defect kind: how many, and the first few (in id order).
struct DefectList {
  DefectList(std::string k = "", std::string e = "") : kind(std::move(k)), entity(std::move(e)) {}
  std::string kind;                        ///< e.g. "inverted_tets"
  std::string entity;                      ///< "point", "tet", "point pair", "face", "edge"
  long count = 0;
  std::vector<std::vector<long>> examples; ///< each one entity (1, 2 or 3 ids)
};

struct MeshDefects {
  DefectList nonfinite_points{"nonfinite_points", "point"};
  DefectList ids_out_of_range{"ids_out_of_range", "tet"};
  DefectList repeated_ids{"repeated_ids", "tet"};
  DefectList degenerate_tets{"degenerate_tets", "tet"};
  DefectList inverted_tets{"inverted_tets", "tet"};
  DefectList duplicate_points{"duplicate_points", "point pair"};
  DefectList unreferenced_points{"unreferenced_points", "point"};
  DefectList nonmanifold_faces{"nonmanifold_faces", "face"};
  DefectList folded_faces{"folded_faces", "face"};
  DefectList nonmanifold_edges{"nonmanifold_edges", "edge"};
  DefectList nonmanifold_vertices{"nonmanifold_vertices", "point"};
  std::map<int, long> tag_counts; ///< cells per tag (information, not a defect)
  long boundary_faces = 0;        ///< faces with exactly one tet (information)

  /// Every defect kind, in the documented order.
  std::vector<const DefectList*> all() const;
  /// The first kind with count > 0, or nullptr when the mesh is valid.
  const DefectList* first() const;
  bool valid() const { return first() == nullptr; }
};

/// Runs every check (per-tet work in parallel; results independent of the thread count).
MeshDefects validate_mesh(const TetMesh& m, const DefectOptions& options = {});

/// Points with exactly the same coordinates as a lower-numbered point, as (point, lowest
/// equal point) sorted by point; non-finite points are skipped. O(n log n) (parallel sort).
std::vector<std::pair<long, long>> find_duplicate_points(const Points& V);

/// "inverted_tets: 3 (tet 17, tet 20, tet 99)" — one line naming the kind, the count and
/// the examples.
std::string describe(const DefectList& d);

} // namespace ecgtwin
