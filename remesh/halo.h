#pragma once
/// `ecgtwin halo`: the ball around the heart, and the split of a model into the outer part
/// (cells outside the ball, plus a conforming layer that ends on a clean triangulated
/// sphere), the heart, and the halo region in between (docs/remesh.md). Units: mm, deg.
#include "geometry/clearance.h"
#include "geometry/mesh.h"
#include "geometry/mesh_quality.h"
#include "geometry/tag_table.h"
#include "remesh/fill.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ecgtwin {

struct HaloOptions {
  double radius = 0;            ///< mm; > 0: the sphere radius given, else chosen (below)
  double max_translation = 30;  ///< mm, largest translation of the study
  double max_rotation = 10;     ///< deg, largest rotation (about axes through the LV centre)
  double max_scale = 1.1;       ///< largest scaling factor about the centre of mass
  double margin = 5;            ///< mm added to the needed radius
  double clearance = -1;        ///< mm; < 0: twice the heart surface's mean edge length
  /// The carve: non-heart cells with a vertex closer than radius + gap·h to the centre are
  /// cut (h = the sphere's edge length); the layer between them and the sphere is meshed.
  double gap = 0.5;
  FillOptions fill;             ///< the layer's Gmsh run
};

/// A tissue the ball cuts: its cells inside the carve become halo tissue.
struct HaloCut {
  int tag = 0;
  std::string tissue;  ///< "" if the table does not name the tag
  long cells = 0;
  double volume = 0;   ///< mm³
};

/// The parts of a model. Point/cell parents are model ids, -1 for what the layer added.
struct HaloParts {
  TetMesh outer, heart;
  Eigen::VectorXi outer_point_parent, outer_cell_parent;
  Eigen::VectorXi heart_point_parent, heart_cell_parent;
  Eigen::VectorXi sphere_points;    ///< outer point ids of the sphere's vertices
  Tris sphere_triangles;            ///< in outer point ids
  HaloSphere sphere;                ///< centre and inscribed radius (the clearance sphere)
  double vertex_radius = 0;         ///< the sphere vertices' distance to the centre, mm
  double carve_radius = 0, sphere_edge = 0, clearance = 0, needed_radius = 0;
  double heart_radius = 0, lv_offset = 0; ///< heart extent from the centre; |LV centre − centre|
  std::string why;                  ///< how the radius was chosen
  std::vector<HaloCut> cut;
  int halo_tag = 0;
  QualitySummary layer_quality;     ///< of the conforming layer's tets
  long layer_tets = 0;
};

/// Splits `model` (tags named by `table`, which must have "halo"). Throws UsageError for
/// bad options, AlgorithmError if the ball does not fit inside the model (naming the
/// radius that would), if the heart is within the clearance of the sphere, or if the
/// layer cannot be meshed.
HaloParts carve_halo(const TetMesh& model, const TagTable& table, const HaloOptions& options);

/// Writes DIR/outer.vtu, heart.vtu, the index maps (.nod/.eidx: int32 little-endian,
/// meshtool style, -1 for added points/cells), sphere.nod, and DIR/halo.json (returned).
nlohmann::ordered_json write_halo(const std::string& dir, const HaloParts& parts,
                                  const std::string& model_path, const TagTable& table);

/// What `ecgtwin remesh` reads back from a halo directory.
struct HaloDir {
  std::string json_path;
  TetMesh outer, heart;          ///< heart = the reference heart (its connectivity)
  Eigen::VectorXi sphere_points; ///< outer ids
  Tris sphere_triangles;         ///< outer ids
  HaloSphere sphere;
  double clearance = 0, sphere_edge = 0;
  int halo_tag = 0;
};
/// Reads halo.json and the files it names (relative to its folder). FormatError naming
/// the file and key.
HaloDir read_halo_dir(const std::string& halo_json);

} // namespace ecgtwin
