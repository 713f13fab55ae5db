#pragma once
/// A 64-bit fingerprint of a mesh's geometry and topology (FNV-1a over the raw bytes of
/// points, tets and tags), so that files derived from a mesh (lead weights, activation)
/// can refuse a different mesh. Not cryptographic.
#include "core/mesh.h"

#include <string>

namespace ecgtwin {

std::string mesh_hash(const TetMesh& mesh); ///< 16 hex digits

} // namespace ecgtwin
