#include "forward/ecg_leads.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>

namespace ecgtwin::forward {

Eigen::MatrixXd electrode_potentials(const RowMatrix& W, const VmAt& vm, double duration_ms, double dt_ms) {
  if (!(dt_ms > 0) || !(duration_ms > 0)) throw UsageError("duration and time step must be positive");
  const long n = long(std::floor(duration_ms / dt_ms + 1e-9)) + 1;
  Eigen::MatrixXd phi(n, W.rows());
  Eigen::VectorXd v(W.cols());
  for (long k = 0; k < n; ++k) {
    vm(double(k) * dt_ms, v);
    phi.row(k) = (W * v).transpose();
  }
  return phi;
}

Ecg twelve_leads(const std::vector<std::string>& names, const Eigen::MatrixXd& phi, double dt_ms) {
  auto col = [&](const std::string& name) -> Eigen::VectorXd {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw AlgorithmError("electrode " + name + " is missing for the 12-lead ECG");
    return phi.col(it - names.begin());
  };
  const Eigen::VectorXd R = col("R"), L = col("L"), F = col("F");
  const Eigen::VectorXd wct = (R + L + F) / 3.0;
  Ecg ecg;
  ecg.fs_hz = 1000.0 / dt_ms;
  ecg.leads = standard_leads();
  ecg.mv.resize(phi.rows(), 12);
  ecg.mv.col(0) = L - R;
  ecg.mv.col(1) = F - R;
  ecg.mv.col(2) = F - L;
  ecg.mv.col(3) = R - (L + F) / 2.0;
  ecg.mv.col(4) = L - (R + F) / 2.0;
  ecg.mv.col(5) = F - (R + L) / 2.0;
  for (int i = 1; i <= 6; ++i) ecg.mv.col(5 + i) = col("V" + std::to_string(i)) - wct;
  return ecg;
}

} // namespace ecgtwin::forward
