#pragma once
/// Cardiac eigenaxes and torso axes, and their JSON file axes.json
/// (schema in docs/axes_transform.md). Units: mm for positions, mm² for eigenvalues.
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <string>

namespace ecgtwin {

/// Where the torso axes come from.
enum class TorsoFrame {
  model, ///< the model's frame: x = subject's left, y = anterior, z = superior
  pca    ///< PCA of the torso's non-heart tissue, signs aligned with the model frame
};

struct AxesOptions {
  /// AB is refused (AlgorithmError) when (λ1 − λ2) / λ1 < min_eigen_gap: the long axis is
  /// then not defined by the shape. Default 0.05.
  double min_eigen_gap = 0.05;
  /// RL is refused when the LV→RV vector is within this angle (degrees) of AB. Default 10.
  double min_rl_angle_deg = 10.0;
  /// Long-axis rule (see compute_axes): "auto", or force one candidate: "pca",
  /// "base_normal", "lv_cavity", "apex_base".
  std::string long_axis = "auto";
  /// auto: the first principal axis is kept while it is within this angle (degrees) of
  /// the base-plane normal. Default 4 (the analytic sample heart: 0.86 deg on tiny).
  double max_pca_to_base_deg = 4.0;
  /// auto without a base normal: the first principal axis is kept while it is within this
  /// angle (degrees) of the LV cavity's axis, else the LV cavity's axis is AB. Default 15
  /// (the LV cavity's axis lies 3-11 deg from the base normal on the geo1 test hearts).
  double max_pca_to_lv_deg = 15.0;
  TorsoFrame torso = TorsoFrame::model;
  /// Torso PCA: refused when two eigenvalues are closer than this relative gap. 0.02.
  double min_torso_gap = 0.02;
};

/// One long-axis candidate (unit, base → apex), or why it could not be computed.
struct AxisCandidate {
  std::string name;            ///< pca, base_normal, lv_cavity, apex_base
  bool valid = false;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  std::string note;            ///< how it was computed, or why it is not valid
};

/// The axes of one model. Unit vectors; (ab, rl, pa) and (torso_rl, torso_pa, torso_si) are
/// right-handed orthonormal frames.
struct CardiacAxes {
  Eigen::Vector3d origin;          ///< LV blood-pool centroid (volume-weighted), mm
  Eigen::Vector3d ab;              ///< apico-basal long axis, pointing base → apex
  Eigen::Vector3d rl;              ///< (RV − LV blood centre) orthogonalised against ab
  Eigen::Vector3d pa;              ///< ab × rl
  Eigen::Vector3d centre_of_mass;  ///< heart (all heart tissues, uniform density), mm
  Eigen::Vector3d eigenvalues;     ///< heart covariance, descending, mm²
  Eigen::Vector3d lv_centre, rv_centre; ///< blood-pool centroids, mm
  double heart_volume = 0;         ///< mm³
  std::string ab_orientation;      ///< how base → apex was decided (see compute_axes)
  std::string long_axis;           ///< the candidate AB is (pca, base_normal, ...)
  std::string long_axis_rule;      ///< why that candidate was chosen
  std::vector<AxisCandidate> candidates; ///< every candidate (empty in an old axes.json)
  double base_area = 0;            ///< mm², the blood pools' openings (0: closed heart)
  TorsoFrame torso_frame = TorsoFrame::model;
  Eigen::Vector3d torso_rl{1, 0, 0}; ///< towards the subject's left
  Eigen::Vector3d torso_pa{0, 1, 0}; ///< towards anterior
  Eigen::Vector3d torso_si{0, 0, 1}; ///< towards superior
  bool has_torso = true;           ///< false if an axes.json had no torso section
};

/// Volume-weighted second moments of a tet set: total volume (mm³), centroid (mm) and
/// covariance (mm²) of the solid (uniform density; exact per tet, not a node sample).
struct SolidMoments {
  double volume = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Moments of the tets whose tag is in `tags` (all tets if `tags` is empty). Summed in a
/// fixed order (deterministic at any thread count). Inverted tets count by |volume|.
SolidMoments solid_moments(const TetMesh& m, const std::vector<int>& tags);

/// Throws UsageError if the table has no lv_blood or rv_blood (checked before reading a mesh).
void require_axes_tags(const TagTable& table);

/// Computes the axes of a model or heart submesh (`table` names the tags).
/// - heart = tets of heart_tissues(). Long-axis candidates: `pca` (eigenvector of the
///   largest eigenvalue of the heart's solid covariance, the study's definition),
///   `base_normal` (normal of the plane of the openings, the blood-pool faces not shared
///   with another heart tet: the plane holding the most opening area within a slab of about
///   a face's size, refitted by least squares, so that wall holes do not tilt it), `lv_cavity` (first principal axis of lv_blood),
///   `apex_base` (opening centre → the heart point farthest along base_normal).
/// - rule ("auto"): pca if the model has atrial blood pools, or if pca is within
///   max_pca_to_base_deg of base_normal; else base_normal (a biventricular heart cut at the
///   base is often broader than long, and then pca is its broad axis). Without a valid
///   base_normal: pca if within max_pca_to_lv_deg of lv_cavity, else lv_cavity.
/// - base → apex: if the table's atrial blood pools (la_blood, ra_blood) are present, the
///   apex is on the side away from them (sign of (ventricular − atrial blood centroid)·AB);
///   else, with openings, away from them; else the apex is the end of the heart's extent
///   along AB farther from the ventricular (LV + RV) blood-pool centroid.
/// Throws UsageError if the table lacks lv_blood/rv_blood, AlgorithmError if the mesh has
/// no heart, no LV or RV blood cell, near-equal eigenvalues or RL parallel to AB (the
/// message says which and gives the numbers).
CardiacAxes compute_axes(const TetMesh& m, const TagTable& table, const AxesOptions& options = {});

/// Writes axes.json (atomically) / reads it back. read_axes throws FormatError naming the
/// file and key; vectors are re-normalised and must be orthonormal within 1e-6.
void write_axes(const std::string& path, const CardiacAxes& axes);
CardiacAxes read_axes(const std::string& path);

std::string to_string(TorsoFrame f);

} // namespace ecgtwin
