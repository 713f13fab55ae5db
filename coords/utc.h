#pragma once
/// Universal torso coordinates (UTC, docs/coords.md) on a skin surface:
///   z   ∈ [0,1]: height along the superior–inferior (SI) axis, 0 at the lowest and 1 at
///       the highest closed cross-section (open ends such as the neck, the arms and the
///       abdomen are excluded); linear in height, so it increases monotonically upwards.
///   phi ∈ [-1,1): angle around the SI axis through the area centroid of the torso's
///       cross-section at that height, divided by π: 0 on the anterior midline, positive
///       towards the subject's left, ±1 on the posterior midline.
/// The cross-section centroid is sampled on `sections` planes and interpolated linearly
/// in height (held constant outside the band).
#include "core/mesh.h"

#include <vector>

namespace ecgtwin::coords {

/// The frame in which UTC are defined. Heights h = p·si (mm, from the model origin).
struct UtcFrame {
  Eigen::Vector3d si{0, 0, 1};       ///< unit, inferior → superior
  Eigen::Vector3d anterior{0, 1, 0}; ///< unit, ⟂ si, towards the front (phi = 0)
  Eigen::Vector3d left{1, 0, 0};     ///< unit, = anterior × si, subject's left (phi = +0.5)
  double h0 = 0, h1 = 1;             ///< heights of the lowest / highest closed section, mm
  std::vector<double> heights;       ///< sampled section heights, ascending, mm
  std::vector<Eigen::Vector2d> centroids; ///< torso-loop centroid (p·anterior, p·left), mm
};

struct UtcOptions {
  Eigen::Vector3d si{0, 0, 1};       ///< SI direction (any length; need not be a coordinate axis)
  Eigen::Vector3d anterior{0, 1, 0}; ///< anterior direction; its part ⟂ si is used
  int sections = 64;                 ///< sampled cross-sections between h0 and h1 (≥ 2)
  /// An open boundary whose perimeter is below this fraction of the torso section's
  /// perimeter is a hole (refused if it reaches into the band); larger ones are cut ends.
  double hole_fraction = 0.25;
};

/// UTC of every point of a surface, and the frame.
struct Utc {
  UtcFrame frame;
  Eigen::VectorXd z, phi; ///< #V each; z may fall outside [0,1] on the open ends
};

/// Builds the frame from the surface (V mm, F; need not be closed or oriented) and
/// evaluates UTC at its points. Throws UsageError if si and anterior are parallel or
/// sections < 2, AlgorithmError if there is no closed section, or if a hole reaches into
/// the band (the message names its position and height).
Utc compute_utc(const SurfaceMesh& skin, const UtcOptions& options = {});

/// Makes si, anterior, left orthonormal and right-handed as documented; throws UsageError.
UtcFrame make_axes(const Eigen::Vector3d& si, const Eigen::Vector3d& anterior);

/// (z, phi) of any point, mm in.
Eigen::Vector2d utc_of_point(const UtcFrame& frame, const Eigen::Vector3d& p);
/// The point on the SI axis (through the section centroids) at normalised height z, mm.
Eigen::Vector3d axis_point(const UtcFrame& frame, double z);
/// The unit direction ⟂ si at angle phi (0 anterior, +0.5 left).
Eigen::Vector3d phi_direction(const UtcFrame& frame, double phi);
/// Wraps an angle to [-1, 1).
double wrap_phi(double phi);

} // namespace ecgtwin::coords
