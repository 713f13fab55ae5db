#pragma once
/// The ECG as a matrix product: electrode potentials φ(t) = W V_m(t), V_m generated one
/// instant at a time (never stored as nodes × time), and the 12 standard leads from the
/// nine electrodes R, L, F, V1..V6 with Wilson's central terminal.
#include "signal/ecg.h"
#include "io/npy.h"

#include <functional>
#include <string>
#include <vector>

namespace ecgtwin::forward {

/// Fills `vm` (#H, mV) with the transmembrane voltage at time t (ms).
using VmAt = std::function<void(double t_ms, Eigen::VectorXd& vm)>;

/// φ (#samples by #E, mV) at t = 0, dt, ..., duration (inclusive), φ(t) = W V_m(t).
/// Throws UsageError if dt or duration is not positive.
Eigen::MatrixXd electrode_potentials(const RowMatrix& W, const VmAt& vm, double duration_ms, double dt_ms);

/// The 12 leads: I = L−R, II = F−R, III = F−L, aVR = R−(L+F)/2, aVL = L−(R+F)/2,
/// aVF = F−(R+L)/2, Vi = φ(Vi) − (R+L+F)/3. `names` label the columns of φ; any other
/// columns are ignored. Throws AlgorithmError naming the first missing electrode.
Ecg twelve_leads(const std::vector<std::string>& names, const Eigen::MatrixXd& phi, double dt_ms);

} // namespace ecgtwin::forward
