#include "forward/sources.h"

#include "core/errors.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ecgtwin::forward {

Eigen::MatrixXf transmembrane_sources(const Eigen::VectorXd& act, const ApTemplate& ap, SourceTimes& times,
                                      const ApdCoordinates& coords) {
  if (!(times.step > 0)) throw UsageError("sources: the time step must be positive");
  std::vector<int> active;
  for (long i = 0; i < act.size(); ++i)
    if (std::isfinite(act[i])) active.push_back(int(i));
  if (active.empty()) throw UsageError("sources: no node has an activation time");
  Eigen::VectorXd T(Eigen::Index(active.size()));
  for (size_t a = 0; a < active.size(); ++a) T[Eigen::Index(a)] = act[active[a]];
  const Eigen::VectorXd apd_active = node_apds(ap, T, coords, active);
  std::vector<double> apd(act.size(), 0);
  double tend = -std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < active.size(); ++a) {
    apd[size_t(active[a])] = apd_active[Eigen::Index(a)];
    tend = std::max(tend, T[Eigen::Index(a)] + apd_active[Eigen::Index(a)]);
  }
  if (times.count <= 0) times.count = long(std::ceil((tend + 5 * ap.tau_rep - times.start) / times.step)) + 1;
  Eigen::MatrixXf vm(times.count, act.size());
  tbb::parallel_for(long(0), long(act.size()), [&](long i) {
    for (long s = 0; s < times.count; ++s) {
      const double t = times.start + double(s) * times.step;
      vm(s, i) = float(std::isfinite(act[i]) ? ap.value(t - act[i], apd[i]) : ap.rest);
    }
  });
  return vm;
}

} // namespace ecgtwin::forward
