#pragma once
/// NumPy .npy files (format 1.0, little-endian float64, C order) for dense matrices, so
/// that python/numpy reads lead weights and other large arrays with np.load directly.
#include <Eigen/Core>
#include <ostream>
#include <string>

namespace ecgtwin {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void write_npy(std::ostream& os, const RowMatrix& a);
/// Throws FormatError naming the file for anything but a 2-D (or 1-D) '<f8' C-order array.
RowMatrix read_npy(const std::string& path);

} // namespace ecgtwin
