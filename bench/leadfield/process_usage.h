#pragma once
// CPU time and peak memory of this process, for the lead-field benchmarks' JSON.
#include <sys/resource.h>

namespace ecgtwin::bench {

/// User + system CPU seconds used so far by this process.
inline double cpu() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Peak resident set size of this process so far, in GiB.
inline double peak_gib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / (1024.0 * 1024.0);
}

} // namespace ecgtwin::bench
