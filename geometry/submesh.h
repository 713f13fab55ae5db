#pragma once
/// Submeshes cut out of a tetrahedral mesh by tag, with the index maps back to the parent
/// (meshtool's `.nod` and `.eidx`), and the reader/writer of those maps.
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <string>
#include <vector>

namespace ecgtwin {

/// A submesh and where each of its points and cells came from.
struct Submesh {
  TetMesh mesh;                ///< points, tets, tags, fibres and data arrays of the kept cells
  Eigen::VectorXi point_parent;///< #V_sub parent point id of each submesh point (ascending)
  Eigen::VectorXi cell_parent; ///< #T_sub parent cell id of each submesh cell (ascending)
};

/// Keeps the cells with keep[t] != 0 (#T entries) and the points they use, in parent
/// order. Fibres, sheets and every point/cell data array are carried over.
/// Precondition: ids in range. Throws AlgorithmError if nothing is kept.
Submesh extract_cells(const TetMesh& m, const std::vector<char>& keep);

/// The cells whose tag is in `tags` (extract_cells). Throws AlgorithmError naming the tags
/// if no cell has one of them.
Submesh extract_submesh(const TetMesh& m, const std::vector<int>& tags);

/// Tag numbers from a list of items, each an integer tag ("3") or a tissue name of the
/// table ("lv_blood"); sorted, unique. Throws UsageError naming an unknown tissue or a
/// tissue without tags.
std::vector<int> resolve_tags(const std::vector<std::string>& items, const TagTable& table);

/// Writes an index map as meshtool does (`extract mesh` -> .nod/.eidx): a headerless array
/// of 32-bit signed integers in little-endian byte order, one per entry, nothing else.
/// The file size is 4·n bytes. Written atomically.
void write_index_map(const std::string& path, const Eigen::VectorXi& ids);

/// Reads such a map; throws FormatError if the size is not a multiple of 4.
Eigen::VectorXi read_index_map(const std::string& path);

} // namespace ecgtwin
