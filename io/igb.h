#pragma once
/// openCARP .igb time series: a 1024-byte text header of key:value pairs, then the
/// samples, one row of x·y·z values per time step.
#include <Eigen/Core>
#include <string>

namespace ecgtwin {

/// A regular time axis: sample s is at start + s·step.
struct TimeAxis {
  double start = 0; ///< first sample, ms
  double step = 1;  ///< ms (> 0)
  long count = 0;   ///< samples
};

/// Writes an .igb atomically (1024-byte text header: x = values per sample, t = samples,
/// float, little endian, org_t, dim_t, inc_t, units ms / mV; then the samples row by row).
/// Row s of `values` is sample s.
void write_igb(const std::string& path, const Eigen::MatrixXf& values, const TimeAxis& times);

/// An .igb time series as read back: #samples by #values (x·y·z per sample).
struct IgbSeries {
  Eigen::MatrixXf data;       ///< row s = sample s
  TimeAxis times;             ///< org_t, inc_t (dim_t / (t − 1) when inc_t is absent), count = t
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
