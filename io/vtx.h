#pragma once
/// openCARP vertex lists (.vtx), used for electrodes and stimuli:
///   line 1: the number of ids; line 2: "intra" or "extra" (the domain the ids index);
///   then one 0-based point id per line.
#include <string>
#include <vector>

namespace ecgtwin {

struct VertexList {
  std::vector<int> ids;          ///< 0-based point ids, in file order
  std::string domain = "extra";  ///< "intra" or "extra"
};

/// Reads a .vtx file. When `num_points` ≥ 0 every id must be in [0, num_points).
/// Throws FormatError ("file:line: ...") on malformed input, IoError if unreadable.
VertexList read_vtx(const std::string& path, long long num_points = -1);

/// Writes atomically. Throws UsageError if the domain is not intra/extra or (when
/// `num_points` ≥ 0) an id is out of range.
void write_vtx(const std::string& path, const VertexList& list, long long num_points = -1);

} // namespace ecgtwin
