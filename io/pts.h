#pragma once
/// openCARP point lists (.pts), used for meshes' nodes and for electrode positions:
///   line 1: the number of points; then one "x y z" per point.
/// The numbers are returned as written (openCARP writes µm); the caller converts units.
#include "core/mesh.h"

#include <string>

namespace ecgtwin {

/// Reads a .pts file. Throws FormatError ("file:line: ...") on malformed input (a count
/// that does not match, a coordinate that is not a finite number, data after the points),
/// IoError if unreadable.
Points read_pts(const std::string& path);

} // namespace ecgtwin
