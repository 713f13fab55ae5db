#pragma once
/// Boundary surfaces of tag sets in a tetrahedral mesh, the interface between two tag
/// sets, and the sorted face table both are built on. Results keep the parent mesh's
/// point ids; to_surface() compacts them into a SurfaceMesh with a "parent_id" map.
#include "core/mesh.h"
#include "geometry/mesh_defects.h"

#include <cstdint>
#include <vector>

namespace ecgtwin {

/// One face of one tet: its point ids sorted ascending, and code = 4·tet + local face,
/// local face k being the face opposite vertex k.
struct TetFace {
  int v[3];
  std::uint32_t code;
};

/// The local faces of a tet, opposite vertex 0..3, ordered so that their normals (right
/// hand) point out of a positively oriented tet.
extern const int kTetFaces[4][3];

/// All 4·#T faces sorted by (v, code): faces shared by several tets are adjacent.
/// Precondition: ids in range, #T < 2^30. Parallel sort; the order is total, so the result
/// does not depend on the thread count.
std::vector<TetFace> sorted_tet_faces(const Tets& T);

/// Codes (4·tet + local face) of the faces used by exactly one tet, the mesh's outer
/// boundary, in ascending order of their sorted point ids (sorted_tet_faces order).
std::vector<std::uint32_t> single_face_codes(const Tets& T);

/// A set of faces taken from tets, in parent ids.
struct Boundary {
  Tris F;                        ///< #F by 3 parent point ids, normal out of the set
  Eigen::VectorXi tet;           ///< #F parent tet (inside the set) of each face
  Eigen::VectorXi neighbour;     ///< #F parent tet across the face, -1 if none
};

/// The boundary of the tets whose tag is in `tags`: every face of such a tet whose
/// neighbour is outside the set or absent, oriented outward (away from the tet, by its
/// geometry, so inverted tets are handled too). Faces are ordered by (tet, local face).
/// Throws AlgorithmError if a face of the set is shared by more than two tets (a
/// non-manifold mesh: run `ecgtwin info` first). Empty if no tet has such a tag.
Boundary boundary_of(const TetMesh& m, const std::vector<int>& tags);

/// The faces shared by a tet of set A and a tet of set B, oriented out of A (into B).
/// Throws UsageError if the two sets share a tag.
Boundary interface_between(const TetMesh& m, const std::vector<int>& tags_a,
                           const std::vector<int>& tags_b);

/// Compacts a Boundary into a SurfaceMesh: points are the referenced parent points in
/// ascending parent id; point_data "parent_id" (#V by 1) holds those ids; label = tag of
/// the tet inside; cell_data "parent_tet" and "neighbour_tag" (-1 if none).
/// `parent_point`, if not null, receives the same ids as integers.
SurfaceMesh to_surface(const TetMesh& m, const Boundary& b,
                       Eigen::VectorXi* parent_point = nullptr);

/// Edge-manifold and orientation report of a triangle surface; examples as in
/// validate_mesh (edges as 2 point ids, faces as face ids).
struct SurfaceCheck {
  DefectList boundary_edges{"boundary_edges", "edge"};       ///< one face (0 when closed)
  DefectList nonmanifold_edges{"nonmanifold_edges", "edge"}; ///< more than two faces
  DefectList misoriented_edges{"misoriented_edges", "edge"}; ///< two faces run it the same way
  DefectList degenerate_faces{"degenerate_faces", "face"};   ///< repeated id or zero area
  double area = 0;              ///< mm²
  double enclosed_volume = 0;   ///< mm³ (divergence theorem; meaningful when closed)
  bool closed() const { return boundary_edges.count == 0 && nonmanifold_edges.count == 0; }
  bool oriented() const { return misoriented_edges.count == 0; }
};

/// Checks a surface (precondition: ids in range). The enclosed volume is positive for
/// outward normals. Sums run in face order.
SurfaceCheck check_surface(const Points& V, const Tris& F, int max_examples = 10);

} // namespace ecgtwin
