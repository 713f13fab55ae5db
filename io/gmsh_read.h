#pragma once
/// Parsing of Gmsh MSH 4.1 files (ASCII and binary, either endianness) into raw blocks;
/// gmsh.cpp turns them into meshes. Internal to io/.
#include "core/mesh.h"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ecgtwin::io {

/// One $Elements block that the caller chose to keep.
struct MshBlock {
  int dim = 0, entity = 0, type = 0;
  std::vector<uint64_t> element_tags; ///< one per element
  std::vector<uint64_t> node_tags;    ///< nodes_per_element per element, Gmsh node tags
};

struct MshData {
  Points V;                                  ///< in file order
  std::vector<uint64_t> node_tags;           ///< one per row of V
  std::vector<MshBlock> blocks;              ///< kept blocks, in file order
  std::map<std::pair<int, int>, int> physical; ///< (dim, entity) -> first physical tag
};

/// Nodes per element of a Gmsh element type and its dimension; {0, -1} if unknown.
std::pair<int, int> msh_element_info(int type);
/// "4-node tetrahedron (type 4)" etc.
std::string msh_element_name(int type);

/// What to do with a block of elements of `type` (dimension `dim` from the type):
/// return true to keep it, false to skip it; set `refusal` to refuse it (the parser then
/// throws FormatError naming the block and the reason).
using MshBlockFilter = std::function<bool(int dim, int type, std::string& refusal)>;

/// Parses the whole file (ASCII or binary). Throws FormatError with file:line (ASCII) or
/// byte offset (binary) on anything malformed; $NodeData/$ElementData and unknown sections
/// are skipped.
MshData parse_msh(const std::string& path, const std::string& data, const MshBlockFilter& keep);

} // namespace ecgtwin::io
