#pragma once
/// Transmembrane sources V_m(x, t) from activation times and the AP template. Their
/// openCARP .igb time series are read and written by io/igb.h.
#include "forward/ap_template.h"
#include "io/igb.h"

#include <Eigen/Core>

namespace ecgtwin::forward {

/// The sampling of V_m: start and step in ms; count 0 = up to the last repolarisation
/// + 5 τ_rep.
using SourceTimes = TimeAxis;

/// #samples by #V matrix of V_m (mV), row s at time start + s·step. Nodes with NaN
/// activation (passive) stay at rest. `coords` (per node) feed the APD gradients
/// (node_apds). Throws AlgorithmError naming the node if an APD
/// comes out ≤ 0 (APD₀ too short for the activation spread at this k) or a gradient lacks its
/// coordinate; UsageError on a
/// non-positive step or no activated node.
Eigen::MatrixXf transmembrane_sources(const Eigen::VectorXd& activation, const ApTemplate& ap,
                                      SourceTimes& times, const ApdCoordinates& coords = {});

} // namespace ecgtwin::forward
