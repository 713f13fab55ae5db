#pragma once
/// The report behind `ecgtwin info`: counts, bounding box, tags with cell counts, volumes
/// and tissue names, quality summary and every defect of a volume mesh; counts, labels,
/// closedness, orientation, area and enclosed volume of a surface. As JSON (schema in
/// docs/mesh_tools.md, lengths in mm, volumes in mm³, areas in mm², angles in degrees)
/// and as human-readable text made from that JSON.
#include "core/mesh.h"
#include "geometry/mesh_defects.h"
#include "geometry/mesh_quality.h"
#include "geometry/tag_table.h"

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace ecgtwin {

struct ReportOptions {
  QualityOptions quality;
  DefectOptions defects;
};

/// Report of a volume mesh; "valid" is false when validate_mesh found a defect and
/// "first_defect" then holds describe() of the first one.
nlohmann::json mesh_report(const TetMesh& m, const TagTable& tags, const ReportOptions& options = {});

/// Report of a triangle surface. A surface is invalid when it has non-finite points, ids
/// out of range, degenerate faces, non-manifold or inconsistently oriented edges; an open
/// surface (boundary edges) is valid and reported as "closed": false.
nlohmann::json surface_report(const SurfaceMesh& s, const TagTable& tags, int max_examples = 10);

/// The report as aligned text lines (for stdout).
std::string format_report(const nlohmann::json& report);

} // namespace ecgtwin
