#pragma once
/// Rule-based myocardial fibres and sheets from a transmural coordinate (after Streeter
/// and Bayer et al. 2012, simplified): per wall tet, with t = grad(phi)/|grad(phi)| the
/// transmural direction (endo -> epi), a the long axis (base -> apex), l the unit
/// projection of -a onto the plane normal to t (towards the base) and c = l × t (the
/// circumferential direction, counterclockwise seen from the base):
///   helix alpha = alpha_endo + (alpha_epi - alpha_endo) · phi_tet,
///   fibre f = cos(alpha) c + sin(alpha) l,  sheet s = t.
#include "core/mesh.h"

#include <vector>

namespace ecgtwin::anatomy {

struct FibreOptions {
  double helix_endo_deg = 60;   ///< helix angle at phi = 0
  double helix_epi_deg = -60;   ///< helix angle at phi = 1
};

/// The local frame of the rule for tet t (columns c, l, t), from the nodal transmural
/// coordinate `phi` and the long axis `axis`; shared with the tests that measure angles.
Eigen::Matrix3d fibre_frame(const TetMesh& mesh, Eigen::Index t, const Eigen::VectorXd& phi,
                            const Eigen::Vector3d& axis);

/// Fills mesh.fibre and mesh.sheet (#T by 3): unit vectors on the `wall` tets, zero
/// vectors on every other tet.
void rule_based_fibres(TetMesh& mesh, const std::vector<bool>& wall, const Eigen::VectorXd& phi,
                       const Eigen::Vector3d& axis, const FibreOptions& options = {});

} // namespace ecgtwin::anatomy
