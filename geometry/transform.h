#pragma once
/// Rigid perturbations of the heart (docs/axes_transform.md): translations along torso axes,
/// rotations about cardiac eigenaxes through the LV centre, scaling about the heart's
/// centre of mass, composed in a given order, as one 4×4 matrix; their JSON file
/// transform.json (schema in docs/axes_transform.md). Units: mm, degrees.
#include "geometry/axes.h"
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace ecgtwin {

enum class StepOp { translate, rotate, scale };

/// One named step.
/// - translate: `value` mm along the torso axis `axis` ("rl" → subject's left, "pa" →
///   anterior, "si" → superior);
/// - rotate: `value` degrees about the cardiac axis `axis` ("ab", "rl", "pa"), right-hand
///   rule, through the heart's current LV centre;
/// - scale: isotropic factor `value` (> 0) about the heart's current centre of mass;
///   `axis` is empty.
struct TransformStep {
  StepOp op = StepOp::translate;
  std::string axis;
  double value = 0;
};

/// Parses a step's text: "rl=30" (translate), "pa=-10" (rotate), "1.1" (scale). Throws
/// UsageError, its message starting with the step ("rotate: ..."), for an unknown axis
/// name (a translation needs a torso axis rl/pa/si, a rotation a cardiac axis ab/rl/pa),
/// a non-finite number or a non-positive scale.
TransformStep parse_step(StepOp op, const std::string& text);
/// {"op": "rotate", "axis": "pa", "deg": 10} / {"op": "translate", "axis": "rl", "mm": 30} /
/// {"op": "scale", "factor": 1.1}: one entry of transform.json's "steps".
nlohmann::ordered_json step_to_json(const TransformStep& step);
/// "translate rl +30 mm", for messages and logs.
std::string describe(const TransformStep& step);
/// Short name of a step for file names: "tra-rl+30", "rot-pa-10", "sca+10" (per cent).
std::string short_name(const TransformStep& step);

/// A composed transformation: x' = matrix · [x; 1].
struct Transform {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  std::vector<TransformStep> steps; ///< the steps that made `matrix` (or its inverse)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); ///< the heart's origin (LV centre) before, mm
  bool inverse = false;             ///< true: matrix is the inverse of compose(steps)
};

/// The matrix of one step given the heart's current axes.
Eigen::Matrix4d step_matrix(const TransformStep& step, const CardiacAxes& axes);
/// Composes steps in order. Each rotation is about the heart's axis as moved by the steps
/// before it, through its moved LV centre; each scaling about its moved centre of mass;
/// translations are along the fixed torso axes. Throws UsageError if a translation is
/// asked and `axes` has no torso axes.
Transform compose(const std::vector<TransformStep>& steps, const CardiacAxes& axes);
/// The inverse transformation (matrix inverted, `inverse` flipped, steps kept).
Transform inverse(const Transform& t);

/// The axes moved by a similarity matrix (torso axes unchanged, eigenvalues scaled).
CardiacAxes transform_axes(const CardiacAxes& axes, const Eigen::Matrix4d& matrix);

/// Checks that `matrix` is finite, has last row (0 0 0 1) and a linear part s·R (R a
/// rotation, s > 0) within 1e-9 relative; returns s. Throws UsageError naming `where`.
double check_similarity(const Eigen::Matrix4d& matrix, const std::string& where);

/// Moves the mesh in place: points by the matrix, fibres and sheets by its rotation only
/// (never scaled, so they stay unit vectors). Connectivity, tags, node order and data
/// arrays are untouched. Parallel over points and cells; the result is independent of the
/// thread count. Throws UsageError if the matrix is not a similarity (check_similarity).
void transform_mesh(TetMesh& mesh, const Eigen::Matrix4d& matrix);

/// Throws UsageError if `mesh` has a cell whose tag is not a heart tissue (naming the
/// tissue, tag and count): a whole model cannot have its heart moved without remeshing
/// (the caller says how to move it whole instead).
void require_heart_only(const TetMesh& mesh, const TagTable& table);

/// transform.json: written atomically; read back with FormatError naming file and key.
void write_transform(const std::string& path, const Transform& t);
Transform read_transform(const std::string& path);

} // namespace ecgtwin
