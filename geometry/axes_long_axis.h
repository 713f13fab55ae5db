#pragma once
/// Internal to geometry/axes.cpp and geometry/axes_long_axis.cpp (no other file includes
/// it): the long-axis candidates of compute_axes (pca, base_normal from the blood
/// pools' openings, lv_cavity, apex_base) and the rule that picks AB among them.
#include "geometry/axes.h"
#include "core/mesh.h"

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace ecgtwin::axes_detail {

/// A number with 4 significant digits, for messages and notes.
std::string fmt(double x);

/// Angle between two vectors, degrees.
double angle_between(const Eigen::Vector3d& u, const Eigen::Vector3d& v);

// The blood pools' openings: faces of blood-pool tets that no other heart tet shares (the
// valve openings / base cut of a heart without atria). Area, centroid, area covariance.
struct Openings {
  double area = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero(); ///< of the fitted plane (fit_openings)
};

/// The openings of the blood-pool tets (pool_in) among the heart tets (heart_in), with the
/// plane fitted to them (fit_openings in axes_long_axis.cpp).
Openings find_openings(const TetMesh& m, const std::vector<char>& heart_in, const std::vector<char>& pool_in);

/// First principal axis of a covariance; valid when the two largest eigenvalues differ by
/// at least `min_gap` (relative).
AxisCandidate principal_axis(const std::string& name, const Eigen::Matrix3d& cov, double min_gap,
                             const std::string& what);

/// Normal of the plane of the openings; not valid when they are not planar.
AxisCandidate base_normal_of(const Openings& op);

/// The end of the heart's extent along `ab` farther from `vent` is the apex: +1 or −1.
double extent_sign(const TetMesh& m, const std::vector<char>& heart_in, const Eigen::Vector3d& vent,
                   const Eigen::Vector3d& ab);

/// Base centre → the heart point farthest along the (oriented) base normal.
AxisCandidate apex_base_of(const TetMesh& m, const std::vector<char>& heart_in, const Openings& op,
                           const AxisCandidate& normal);

/// The candidate named `name`; UsageError if there is none.
const AxisCandidate& candidate(const std::vector<AxisCandidate>& c, const std::string& name);

/// The rule of compute_axes: which candidate is AB, and why.
std::pair<std::string, std::string> choose_long_axis(const std::vector<AxisCandidate>& c, bool has_atria,
                                                     const AxesOptions& o);

} // namespace ecgtwin::axes_detail
