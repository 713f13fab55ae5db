#pragma once
/// The LV–RV coordinate of a ventricular mesh, for the left–right APD difference of the
/// source model (ap.json `lvrv_ms`, docs/source_model.md).
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <Eigen/Core>

namespace ecgtwin::forward {

/// Per node v = d_L / (d_L + d_R), d_L and d_R the shortest edge-path lengths (mm, along
/// the edges of the ventricular cells: myocardium, endocardium and the two ventricular
/// blood pools) to the nearest node of a cell of the LV and of the RV blood pool: 0 in and
/// on the LV cavity, 1 in and on the RV's, about ½ in the middle of the septum. NaN on
/// nodes of no ventricular cell (torso, atria) and where neither pool is reachable. Empty
/// when the mesh has no cell of one of the two pools (`lv_blood`, `rv_blood` of `tags`).
Eigen::VectorXd ventricle_coordinate(const TetMesh& mesh, const TagTable& tags);

} // namespace ecgtwin::forward
