#pragma once
/// The in-memory mesh model of ecgtwin. Plain data: Eigen matrices with fixed names and
/// shapes (libigl style); every algorithm takes these by const reference.
///
/// Units: points in mm everywhere inside the library (openCARP's µm is converted at I/O).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>

namespace ecgtwin {

/// #V by 3 point coordinates, mm, row-major so that x,y,z of a point are contiguous.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #T by 4 tetrahedra, 0-based point ids.
using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
/// #F by 3 triangles, 0-based point ids.
using Tris = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// #T by 3 (or #V by 3) unit vectors, e.g. fibres and sheets per tet.
using Vectors = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// n by k data array (k components per point or cell), row-major.
using DataArray = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Named data arrays; the rows of each equal the point or cell count.
using DataArrays = std::map<std::string, DataArray>;

/// A tetrahedral mesh with tissue tags and optional fibres.
struct TetMesh {
  Points V;            ///< #V by 3, mm
  Tets T;              ///< #T by 4; positive orientation: (v1-v0)·((v2-v0)×(v3-v0)) > 0
  Eigen::VectorXi tag; ///< #T tissue tags (meaning from a TagTable)
  Vectors fibre;       ///< #T by 3 unit fibre directions, or empty (0 rows)
  Vectors sheet;       ///< #T by 3 unit sheet directions, or empty (0 rows)
  DataArrays point_data; ///< each #V rows
  DataArrays cell_data;  ///< each #T rows (tags and fibres are not repeated here)
};

/// A triangle surface with optional labels.
struct SurfaceMesh {
  Points V;              ///< #V by 3, mm
  Tris F;                ///< #F by 3
  Eigen::VectorXi label; ///< #F labels, or empty
  DataArrays point_data; ///< each #V rows
  DataArrays cell_data;  ///< each #F rows (labels are not repeated here)
};

/// Checks that every array's row count matches its mesh (ids are not checked here; see
/// validate_mesh). Throws FormatError naming `where` and the offending array.
void check_shapes(const TetMesh& m, const std::string& where);
void check_shapes(const SurfaceMesh& m, const std::string& where);

} // namespace ecgtwin
