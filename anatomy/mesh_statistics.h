#pragma once
/// Quality and volume statistics of a tet mesh, as recorded in the anatomy sidecar.
#include "core/mesh.h"

#include <array>
#include <map>

namespace ecgtwin::anatomy {

struct MeshStatistics {
  double min_dihedral_deg = 180, max_dihedral_deg = 0; ///< over all tets
  /// Count of tets whose minimum dihedral angle falls in [0,5), [5,10), ... [85,90].
  std::array<long, 18> min_dihedral_histogram{};
  double min_volume = 0;        ///< smallest signed tet volume, mm³ (> 0: none inverted)
  long inverted_or_degenerate = 0; ///< tets with volume <= 1e-12 · mean volume
  double mean_edge = 0;         ///< mean edge length over all tets (edges counted per tet), mm
  std::map<int, double> volume; ///< per tag, mm³
  std::map<int, long> tets;     ///< per tag
  std::map<int, double> mean_edge_by_tag; ///< mm
};

/// The six dihedral angles (degrees) of tet `t`.
std::array<double, 6> dihedral_angles(const TetMesh& m, Eigen::Index t);

MeshStatistics mesh_statistics(const TetMesh& m);

} // namespace ecgtwin::anatomy
