#include "coords/skin.h"

#include "geometry/boundary.h"
#include "core/errors.h"

#include <algorithm>

namespace ecgtwin::coords {

SurfaceMesh skin_of(const TetMesh& m, const TagTable& tags) {
  std::vector<int> all(m.tag.data(), m.tag.data() + m.tag.size());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  Boundary b = boundary_of(m, all);
  std::vector<int> skin = tags.of("skin");
  std::sort(skin.begin(), skin.end());
  std::vector<Eigen::Index> keep;
  for (Eigen::Index f = 0; f < b.F.rows(); ++f)
    if (std::binary_search(skin.begin(), skin.end(), m.tag[b.tet[f]])) keep.push_back(f);
  if (!keep.empty() && Eigen::Index(keep.size()) < b.F.rows()) {
    Boundary k;
    k.F.resize(Eigen::Index(keep.size()), 3);
    k.tet.resize(Eigen::Index(keep.size()));
    k.neighbour.resize(Eigen::Index(keep.size()));
    for (size_t i = 0; i < keep.size(); ++i) {
      k.F.row(Eigen::Index(i)) = b.F.row(keep[i]);
      k.tet[Eigen::Index(i)] = b.tet[keep[i]];
      k.neighbour[Eigen::Index(i)] = b.neighbour[keep[i]];
    }
    b = std::move(k);
  }
  if (b.F.rows() == 0) throw AlgorithmError("skin: the model has no boundary faces");
  return to_surface(m, b);
}

SurfaceMesh load_skin(const std::string& path, const TagTable& tags) {
  if (!is_volume_format(path) && !is_surface_format(path))
    throw UsageError(path + ": not a mesh or surface format ecgtwin reads");
  ModelOrSurface read = read_model_or_surface(path);
  return read.model ? skin_of(*read.model, tags) : std::move(*read.surface);
}

} // namespace ecgtwin::coords
