#pragma once
/// Conduction velocities per tissue (cv.json) and the per-tet metrics of the Eikonal
/// solver built from them, the tag table and the mesh's fibres.
///
/// cv.json: {"units": "m/s", "tissues": {"myocardium": {"fibre": 0.6, "sheet": 0.4,
/// "normal": 0.2}, "endocardium": {...}}}. m/s = mm/ms. A partial cv.json merges with
/// the defaults (as conductivity.json does): a tissue it leaves out keeps its default
/// velocities; `"NAME": null` makes a tissue passive. Tissues without velocities (blood
/// pools, torso) are passive: no front crosses them.
#include "forward/eikonal.h"
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <map>
#include <string>
#include <vector>

namespace ecgtwin::forward {

struct Velocities {
  double fibre = 0.6, sheet = 0.4, normal = 0.2; ///< mm/ms (= m/s), each > 0
  bool isotropic() const { return fibre == sheet && sheet == normal; }
};

struct CvTable {
  std::map<std::string, Velocities> tissues; ///< tissue name -> velocities
};

/// Defaults (docs/forward_eikonal.md): myocardium 0.6 / 0.4 / 0.2 m/s along fibre / sheet /
/// sheet-normal (the study's values); endocardium (the fast conducting endocardial layer)
/// 2.0 / 1.0 / 0.5 m/s, an assumption of ecgtwin (faster along the fibre than across).
CvTable default_cv_table();

/// Reads cv.json over `base` (the defaults unless given): tissues given override, the
/// others keep base's velocities, null removes one. Strict: throws FormatError
/// "file: tissues.NAME.fibre: ..." on a missing, non-numeric, non-finite, zero or
/// negative velocity, an unknown key or tissue (valid: those of `base` and `known`, e.g.
/// the tag table's; the nearest is named), a wrong "units" or malformed JSON; IoError
/// when the file cannot be read.
CvTable read_cv_table(const std::string& path, const std::vector<std::string>& known = {},
                      CvTable base = default_cv_table());
void write_cv_table(const std::string& path, const CvTable& table);

/// #T by 6 metrics (TetMetrics) from the tissue of each tet: NaN rows for passive tets.
/// `mesh_name` names the mesh in errors. Throws FormatError naming the mesh when an
/// anisotropic tissue is present but the mesh has no fibres (or no sheets where sheet and
/// normal velocities differ), or a fibre of an active tet is zero or not finite;
/// AlgorithmError when no tet is active.
TetMetrics tet_metrics(const TetMesh& mesh, const TagTable& tags, const CvTable& cv,
                       const std::string& mesh_name);

} // namespace ecgtwin::forward
