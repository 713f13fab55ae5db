#pragma once
/// Transmembrane sources V_m(x, t) from activation times and the AP template, and their
/// openCARP .igb time series.
#include "forward/ap_template.h"

#include <Eigen/Core>
#include <string>

namespace ecgtwin {

struct SourceTimes {
  double start = 0; ///< first sample, ms
  double step = 1;  ///< ms (> 0)
  long count = 0;   ///< samples; 0 = up to the last repolarisation + 5 τ_rep
};

/// #samples by #V matrix of V_m (mV), row s at time start + s·step. Nodes with NaN
/// activation (passive) stay at rest. `coords` (per node) feed the APD gradients
/// (node_apds). Throws AlgorithmError naming the node if an APD
/// comes out ≤ 0 (APD₀ too short for the activation spread at this k) or a gradient lacks its
/// coordinate; UsageError on a
/// non-positive step or no activated node.
Eigen::MatrixXf transmembrane_sources(const Eigen::VectorXd& activation, const ApTemplate& ap,
                                      SourceTimes& times, const ApdCoordinates& coords = {});

/// Writes an openCARP .igb (1024-byte text header: x = nodes, t = samples, float,
/// little endian, org_t, dim_t, inc_t, units ms / mV; then the samples row by row).
void write_igb(const std::string& path, const Eigen::MatrixXf& vm, const SourceTimes& times);

/// An openCARP .igb time series as read back: #samples by #values (x·y·z per sample).
struct IgbSeries {
  Eigen::MatrixXf data;       ///< row s = sample s
  SourceTimes times;          ///< org_t, inc_t (dim_t / (t − 1) when inc_t is absent), count = t
  std::string units = "";     ///< "unites" of the values (e.g. mV), "" if absent
  std::string time_units = ""; ///< "unites_t" (e.g. ms), "" if absent
};

/// Reads an .igb: the 1024-byte text header (whitespace-separated key:value pairs; x, t
/// and type required, y, z default 1, systeme default little_endian), then t·x·y·z
/// values of type float, double, int or short (converted to float), either endianness.
/// Throws FormatError naming the file and key on a bad header, an unknown type, or a body
/// shorter than the header announces (a longer one is refused too).
IgbSeries read_igb(const std::string& path);

} // namespace ecgtwin
