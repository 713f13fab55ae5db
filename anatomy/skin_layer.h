#pragma once
/// The skin as a true thin layer: a prism layer extruded from the outer boundary of a tet
/// mesh (the skin/fat interface, as meshed by Mesh_3) out to the outer skin surface, each
/// prism split into 3 tets by the global-index rule of Dompierre, Labbé, Vallet and
/// Camarero (1999), "How to subdivide pyramids, prisms and hexahedra into tetrahedra",
/// so that neighbouring prisms share conforming faces. The existing tets are not moved.
#include "core/mesh.h"

#include <array>
#include <functional>
#include <vector>

namespace ecgtwin::anatomy {

/// Where the outer node above a boundary node goes: given the boundary node p (mm) and its
/// outward unit normal n (area-weighted over the boundary faces at p), returns the point
/// of the outer surface (normally p + s n with s the skin thickness there).
using OuterPoint = std::function<Eigen::Vector3d(const Eigen::Vector3d& p, const Eigen::Vector3d& n)>;

struct SkinLayerReport {
  long boundary_nodes = 0;  ///< nodes on the outer boundary before (= new outer nodes)
  long prisms = 0;          ///< boundary faces (= prisms; 3 tets each)
  double outer_area = 0;    ///< area of the new outer surface, mm²
  double inner_area = 0;    ///< area of the old outer boundary, mm²
  double min_height = 0, max_height = 0, mean_height = 0; ///< |outer - inner node|, mm
  double min_dihedral_deg = 180; ///< smallest dihedral angle of the layer's tets
  std::vector<Eigen::Index> outer_nodes; ///< ids of the new outer-surface nodes (sorted)
};

/// Splits the prism (bottom b0 b1 b2, top t0 t1 t2, t_i above b_i; global node ids) into 3
/// tets by the global-index rule (orientation not normalised). Two prisms sharing a quad
/// face split it along the same diagonal (the one through its smallest id).
std::array<std::array<int, 4>, 3> split_prism(const std::array<int, 6>& v);

/// Appends the prism layer to `m` in place: one new node per boundary node (at
/// outer(p, n)), 3 positively oriented tets with tag `tag` per boundary face. Fibres and
/// sheets (if present) get zero rows, point/cell data arrays are extended with zeros.
/// Throws AlgorithmError if a layer tet would be inverted or degenerate (names the node).
SkinLayerReport add_skin_layer(TetMesh& m, const OuterPoint& outer, int tag);

} // namespace ecgtwin::anatomy
