#pragma once
/// openCARP's binary mesh files (.bpts, .belem, .blon), the layout meshtool reads and
/// writes: a 1024-byte ASCII header, NUL padded ("<count> <endianness> <checksum>", with
/// endianness 0 = little, 1 = big; the checksum is written as 666 and not checked; .blon:
/// "<vectors per element> <count> <endianness> <checksum>"), then records:
///   .bpts   float32 x, y, z per point (µm);
///   .belem  int32 type (0 = tetrahedron; 1 hexahedron, 2 octahedron, 3 pyramid, 4 prism,
///           5 quad, 6 triangle, 7 line are refused), int32 node ids, int32 tag;
///   .blon   float32 fibre (and sheet) per element.
/// Coordinates and fibres are single precision in these files.
#include "core/mesh.h"

#include <ostream>
#include <string>

namespace ecgtwin::io {

Points read_bpts(const std::string& path);
/// Fills T and tag; ids are checked against `num_points`.
void read_belem(const std::string& path, long long num_points, TetMesh& mesh);
/// Fills fibre (and sheet when the file has two vectors per element).
void read_blon(const std::string& path, long long num_elements, TetMesh& mesh);

/// Throw UsageError if a value does not fit a float32.
void write_bpts(std::ostream& os, const Points& V);
void write_belem(std::ostream& os, const TetMesh& mesh);
void write_blon(std::ostream& os, const TetMesh& mesh);

} // namespace ecgtwin::io
