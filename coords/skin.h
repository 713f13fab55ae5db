#pragma once
/// The skin surface on which UTC live.
#include "io/read_mesh.h"
#include "geometry/tag_table.h"

#include <string>

namespace ecgtwin::coords {

/// The skin of a model: the outer boundary of the whole tet mesh (faces with no
/// neighbour, oriented outward), keeping only the faces of "skin" tets when the model has
/// any (so that the flat cuts of a truncated torso stay open ends). Point data
/// "parent_id" maps each surface point to its model node. Throws AlgorithmError if the
/// mesh has no boundary.
SurfaceMesh skin_of(const TetMesh& model, const TagTable& tags);

/// Reads a model (volume format: skin_of) or a skin surface (surface format) from a file.
/// Throws FormatError/IoError from the readers, UsageError for an unknown format.
SurfaceMesh load_skin(const std::string& path, const TagTable& tags);

} // namespace ecgtwin::coords
