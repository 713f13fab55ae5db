#pragma once
/// openCARP .dat files of per-node values (activation times): ASCII, one value per line,
/// one line per node in mesh order. For activation ecgtwin writes -1 where a node has no
/// activation (NaN in memory), the convention of openCARP's activation-time outputs.
#include <Eigen/Core>
#include <string>

namespace ecgtwin {

/// Writes atomically; NaN is written as `nan_value`. 9 significant digits.
void write_dat(const std::string& path, const Eigen::VectorXd& values, double nan_value = -1);
/// Reads one number per line (blank lines ignored); values equal to `nan_value` become
/// NaN. Throws FormatError "file:line: ..." on a bad number.
Eigen::VectorXd read_dat(const std::string& path, double nan_value = -1);

} // namespace ecgtwin
