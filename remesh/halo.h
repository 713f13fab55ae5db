#pragma once
/// `ecgtwin halo`: the ball around the heart, and the split of a model into the outer part
/// (the model's cells outside the halo, unchanged), the heart, and the halo region between
/// them: the model's cells with a point in the ball and whose tissue is not kept
/// (skin and fat by default), cleaned so that its boundary is a closed 2-manifold without
/// thin notches (remesh/carve.h). The halo may thus leave the torso where the ball does:
/// its boundary is then the kept tissues' inner surface (docs/remesh.md). Units: mm, deg.
#include "geometry/clearance.h"
#include "core/mesh.h"
#include "geometry/tag_table.h"
#include "remesh/carve.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ecgtwin::remesh {

struct HaloOptions {
  double radius = 0;            ///< mm; > 0: the ball radius given, else chosen (below)
  double max_translation = 30;  ///< mm, largest translation of the study
  double max_rotation = 10;     ///< deg, largest rotation (about axes through the LV centre)
  double max_scale = 1.1;       ///< largest scaling factor about the centre of mass
  double margin = 5;            ///< mm added to the needed radius
  double clearance = -1;        ///< mm; < 0: twice the heart surface's mean edge length
  /// Tissues (names or tags of the table) that never become halo tissue.
  std::vector<std::string> keep_tissues{"skin", "fat"};
  CarveOptions carve;           ///< the cleaning of the carved region
};

/// A HaloOptions value out of its range (UsageError): `field` is the member's name, e.g.
/// "max_translation", and `requirement` what it must be, e.g. ">= 0".
struct HaloOptionError : UsageError {
  HaloOptionError(const std::string& field, const std::string& requirement);
  std::string field, requirement;
};

/// A tissue whose cells become halo tissue.
struct HaloCut {
  int tag = 0;
  std::string tissue;  ///< "" if the table does not name the tag
  long cells = 0;
  double volume = 0;   ///< mm³
};

/// The parts of a model; parents are model ids.
struct HaloParts {
  TetMesh outer, heart;
  Eigen::VectorXi outer_point_parent, outer_cell_parent;
  Eigen::VectorXi heart_point_parent, heart_cell_parent;
  SurfaceMesh boundary;             ///< the halo boundary: outer points (point_data "outer_id"), faces out of the halo
  Eigen::VectorXi boundary_points;  ///< outer id of each boundary point
  HaloSphere ball;                  ///< centre (heart centre of mass) and radius of the ball, mm
  double clearance = 0, needed_radius = 0, boundary_edge = 0;
  double heart_radius = 0, lv_offset = 0; ///< heart extent from the centre; |LV centre − centre|
  Clearance reference;              ///< the unmoved heart against the boundary
  std::string why;                  ///< how the radius was chosen
  std::vector<HaloCut> cut;         ///< tissues that become halo tissue
  std::vector<int> kept_tags;
  int halo_tag = 0;
  long halo_cells = 0;              ///< model cells that become halo (cut)
  CarveStats carve;
};

/// Splits `model` (tags named by `table`, which must have "halo"). Throws HaloOptionError for
/// a bad option (keep_tissues naming a heart tissue included), UsageError for a table
/// without "halo" or a model with halo cells already, AlgorithmError if the halo cannot be cleaned (carve.h), or if the unmoved
/// heart is within the clearance of the halo boundary.
HaloParts carve_halo(const TetMesh& model, const TagTable& table, const HaloOptions& options);

/// Writes DIR/outer.vtu, heart.vtu, their binary copies outer.bin, heart.bin (remesh/halo_cache.h),
/// the index maps (.nod/.eidx: int32 little-endian, meshtool style), boundary.vtp (the halo
/// boundary, point_data "outer_id"), and DIR/halo.json (returned).
nlohmann::ordered_json write_halo(const std::string& dir, const HaloParts& parts,
                                  const std::string& model_path, const TagTable& table);

/// What `ecgtwin remesh` reads back from a halo directory.
struct HaloDir {
  std::string json_path;
  TetMesh outer, heart;            ///< heart = the reference heart (its connectivity)
  SurfaceMesh boundary;            ///< the halo boundary (boundary.vtp)
  Eigen::VectorXi boundary_points; ///< outer id of each boundary point
  Tris boundary_triangles;         ///< in outer ids
  HaloSphere ball;
  double clearance = 0, boundary_edge = 0;
  int halo_tag = 0;
  std::string reference;           ///< the reference halo mesh file (remesh/morph.h), "" if none
};
/// Reads halo.json and the files it names (relative to its folder; the outer part and heart
/// from their binary copies when those match the VTU files' sizes); checks that the
/// boundary's points are outer points bit for bit. FormatError naming the file and key.
HaloDir read_halo_dir(const std::string& halo_json);

} // namespace ecgtwin::remesh
