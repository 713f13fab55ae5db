#pragma once
/// Element quality of tetrahedral meshes: signed volume, the six dihedral angles and the
/// radius-edge ratio per tet, per-tag volumes, and summaries with percentiles and a
/// dihedral histogram. Per-tet arrays are computed in parallel (TBB); every reduction runs
/// in a fixed order, so results do not depend on the thread count.
#include "core/mesh.h"

#include <array>
#include <vector>

namespace ecgtwin {

/// Signed volume (mm³) of the tet (a, b, c, d): (b-a)·((c-a)×(d-a)) / 6, positive for the
/// orientation of TetMesh::T.
double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& d);

/// The six interior dihedral angles (degrees) at the edges 01, 02, 03, 12, 13, 23.
/// Independent of orientation. A degenerate tet gives 0 or 180 (or NaN if a face has zero
/// area).
/// Gradients of the 4 barycentric (P1) basis functions of a tet (rows, 1/mm) and its volume
/// (mm³, signed: positive for positive orientation).
void tet_gradients(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                   const Eigen::Vector3d& x3, Eigen::Matrix<double, 4, 3>& G, double& volume);

std::array<double, 6> tet_dihedral_angles(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, const Eigen::Vector3d& d);

/// The smallest of tet_dihedral_angles (degrees, the same formula bit for bit, NaN angles
/// skipped; NaN if all are). Independent of orientation: callers check the volume's sign.
double tet_min_dihedral_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c, const Eigen::Vector3d& d);

/// Circumradius over shortest edge length (dimensionless): sqrt(6)/4 ≈ 0.612 for the
/// regular tet (the minimum), +inf for a flat tet.
double tet_radius_edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c, const Eigen::Vector3d& d);

/// Per-tet quality arrays. Tets with point ids out of range get NaN everywhere.
struct TetQuality {
  Eigen::VectorXd volume;        ///< #T signed volume, mm³
  Eigen::VectorXd min_dihedral;  ///< #T smallest dihedral angle, degrees
  Eigen::VectorXd max_dihedral;  ///< #T largest dihedral angle, degrees
  Eigen::VectorXd radius_edge;   ///< #T circumradius / shortest edge
};

/// Computes TetQuality for every tet of `V`, `T` (parallel over tets).
TetQuality tet_quality(const Points& V, const Tets& T);

struct QualityOptions {
  int dihedral_bins = 18;                          ///< histogram bins over [0°, 180°]
  std::vector<double> percentiles = {50, 90, 99};  ///< of the radius-edge ratio, in %
};

/// Summary of a TetQuality (NaN entries are skipped; infinite radius-edge ratios count).
struct QualitySummary {
  long tets = 0;                        ///< tets with finite quality (NaNs skipped)
  double min_dihedral = 0, max_dihedral = 0;       ///< degrees, over all tets
  double min_volume = 0, max_volume = 0;           ///< signed, mm³
  double total_volume = 0;                         ///< sum of signed volumes, mm³
  double radius_edge_min = 0, radius_edge_max = 0; ///< dimensionless
  std::vector<double> percentiles;                 ///< as in the options
  /// Nearest-rank percentiles of the radius-edge ratio, one per `percentiles`.
  std::vector<double> radius_edge_percentiles;
  /// Histogram of each tet's smallest dihedral angle: bin i counts [i·w, (i+1)·w),
  /// w = 180°/dihedral_bins, the last bin includes 180°.
  std::vector<long> min_dihedral_histogram;
};

QualitySummary summarize_quality(const TetQuality& q, const QualityOptions& options = {});

/// Cell count and volume of one tag.
struct TagVolume {
  int tag = 0;
  long cells = 0;
  double volume = 0;  ///< sum of signed tet volumes, mm³ (NaN volumes skipped)
};

/// One entry per distinct tag, sorted by tag; summed in tet order.
std::vector<TagVolume> tag_volumes(const Eigen::VectorXi& tag, const Eigen::VectorXd& volume);

} // namespace ecgtwin
