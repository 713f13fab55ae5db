#include "core/mesh.h"

#include "core/errors.h"

namespace ecgtwin {
namespace {

void check_rows(const std::string& where, const std::string& what, Eigen::Index rows,
                Eigen::Index expected, bool optional) {
  if (optional && rows == 0) return;
  if (rows != expected)
    throw FormatError(where, what + " has " + std::to_string(rows) + " rows, expected " +
                                 std::to_string(expected));
}

void check_arrays(const std::string& where, const DataArrays& arrays, const char* kind,
                  Eigen::Index expected) {
  for (const auto& [name, a] : arrays)
    check_rows(where, std::string(kind) + " array '" + name + "'", a.rows(), expected, false);
}

} // namespace

void check_shapes(const TetMesh& m, const std::string& where) {
  check_rows(where, "tag", m.tag.size(), m.T.rows(), false);
  check_rows(where, "fibre", m.fibre.rows(), m.T.rows(), true);
  check_rows(where, "sheet", m.sheet.rows(), m.T.rows(), true);
  check_arrays(where, m.point_data, "point", m.V.rows());
  check_arrays(where, m.cell_data, "cell", m.T.rows());
}

void check_shapes(const SurfaceMesh& m, const std::string& where) {
  check_rows(where, "label", m.label.size(), m.F.rows(), true);
  check_arrays(where, m.point_data, "point", m.V.rows());
  check_arrays(where, m.cell_data, "cell", m.F.rows());
}

} // namespace ecgtwin
