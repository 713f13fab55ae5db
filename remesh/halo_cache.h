#pragma once
/// A binary copy of a halo folder's outer.vtu and heart.vtu (outer.bin, heart.bin), written by
/// `ecgtwin halo` and read by `ecgtwin remesh` instead of the VTU files: at paper size the
/// outer part is 5.4M tets, and the raw arrays are read about twice as fast as the VTU.
/// The copy is made from the VTU file as read back (read_mesh), so that a mesh read from
/// either is the same bit for bit, and it records the VTU file's size: a copy whose VTU no
/// longer has that size is not used (halo_io.cpp).
#include "core/huge_pages.h" // advise_huge_pages, used with these arrays
#include "core/mesh.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace ecgtwin::remesh {


/// Binary file (little-endian): "ECGTWIN-TETMESH1", int64 source_bytes, #V, #T, fibre rows,
/// sheet rows, #point arrays, #cell arrays; float64 V (#V by 3, row-major), int32 T (#T by 4),
/// int32 tags (#T), float64 fibres, sheets (rows by 3); then each point array, then each cell
/// array: int64 name length, the name, int64 columns, float64 values (rows by columns).
/// `source_bytes`: the size of the file it copies. Written atomically.
void write_mesh_cache(const std::string& path, const TetMesh& mesh, std::int64_t source_bytes);

/// The mesh of such a file; FormatError (naming the file) if it is not one, is truncated or
/// inconsistent; IoError if it cannot be read. `source_bytes` receives the recorded size.
TetMesh read_mesh_cache(const std::string& path, std::int64_t& source_bytes);

} // namespace ecgtwin::remesh
