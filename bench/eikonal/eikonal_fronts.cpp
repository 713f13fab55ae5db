// Generated multi-stimulus verification (forward/eikonal_verification.h, fronts_case):
// homogeneous anisotropic Kuhn block, random frame, fibre/normal ratio up to --ratio,
// 1-8 point stimuli with random onsets 0-40 ms, scored against the exact
// min_i t0_i + |x - x0_i|_{D^-1}; with --min-property also against the minimum of the
// single-stimulus runs. Prints one JSON document. Usage:
//   eikonal_fronts [--size X Y Z] [--h H...] [--seeds FIRST COUNT] [--stimuli K]
//                  [--ratio R] [--scheme factored|plain] [--min-property] [--threads K]
#include "forward/eikonal_activation.h"
#include "forward/eikonal_verification.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace ecgtwin;

namespace {

Eigen::VectorXd activate(const forward::FrontsCase& c, const std::vector<int>& which, bool factored, forward::EikonalStats* st) {
  const forward::Activation a = forward::activate_fronts_case(c, which, factored);
  if (st) *st = a.stats;
  return a.time;
}

nlohmann::json bands_json(const std::vector<forward::BandError>& bands) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& b : bands)
    j.push_back({{"lo", b.lo}, {"hi", b.hi < 0 ? "all" : (std::isinf(b.hi) ? "inf" : std::to_string(int(b.hi)))},
                 {"count", b.count}, {"max_rel", b.max_rel}, {"mean_rel", b.mean_rel}, {"max_abs", b.max_abs},
                 {"min_signed_rel", b.count ? b.min_signed_rel : 0.0}});
  return j;
}

} // namespace

int main(int argc, char** argv) {
  Eigen::Vector3d size(40, 30, 20);
  std::vector<double> hs;
  long first = 1, count = 1;
  int stimuli = 0, threads = 0;
  double ratio = 5;
  bool factored = true, min_property = false;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    auto next = [&]() -> std::string {
      if (a + 1 >= argc) throw std::runtime_error("missing value after " + k);
      return argv[++a];
    };
    if (k == "--size") size.x() = std::stod(next()), size.y() = std::stod(next()), size.z() = std::stod(next());
    else if (k == "--h") while (a + 1 < argc && argv[a + 1][0] != '-') hs.push_back(std::stod(argv[++a]));
    else if (k == "--seeds") first = std::stol(next()), count = std::stol(next());
    else if (k == "--stimuli") stimuli = std::stoi(next());
    else if (k == "--ratio") ratio = std::stod(next());
    else if (k == "--scheme") factored = next() != "plain";
    else if (k == "--min-property") min_property = true;
    else if (k == "--threads") threads = std::stoi(next());
    else {
      std::cerr << "eikonal_fronts: unknown argument " << k << '\n';
      return 2;
    }
  }
  if (hs.empty()) hs = {1.0};
  std::unique_ptr<tbb::global_control> gc;
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  nlohmann::json out;
  out["units"] = {{"h", "mm"}, {"time", "ms"}, {"rel", "(T - exact) / travel time"}, {"bands", "edge lengths"}};
  out["scheme"] = factored ? "factored" : "plain";
  out["size"] = {size.x(), size.y(), size.z()};
  for (long seed = first; seed < first + count; ++seed)
    for (double h : hs) {
      const int ns = stimuli > 0 ? stimuli : int(1 + seed % 8);
      const forward::FrontsCase c = forward::fronts_case(std::uint64_t(seed), size, h, ns, ratio);
      const forward::FrontsExact e = forward::fronts_exact(c);
      std::vector<int> all(ns);
      for (int k = 0; k < ns; ++k) all[k] = k;
      forward::EikonalStats st;
      const auto w0 = std::chrono::steady_clock::now();
      const Eigen::VectorXd t = activate(c, all, factored, &st);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      const forward::FrontsScore s = forward::fronts_score(c, e, t);
      nlohmann::json j = {{"seed", seed}, {"h", h}, {"nodes", s.nodes}, {"stimuli", ns},
                          {"ratio", c.vf / c.vn}, {"velocities", {c.vf, c.vs, c.vn}},
                          {"onsets", c.onsets}, {"early", s.early}, {"worst_early_rel", s.worst_early_rel},
                          {"worst_early_ms", s.worst_early_ms}, {"max_abs_beyond3", s.max_abs},
                          {"bands", bands_json(s.bands)}, {"rounds", st.rounds}, {"wall", wall}};
      if (min_property && ns > 1) {
        Eigen::VectorXd mn = Eigen::VectorXd::Constant(t.size(), std::numeric_limits<double>::infinity());
        for (int k = 0; k < ns; ++k) mn = mn.cwiseMin(activate(c, {k}, factored, nullptr));
        long later = 0, earlier = 0;
        double max_later = 0, max_earlier = 0;
        for (long i = 0; i < t.size(); ++i) {
          const double d = t[i] - mn[i], tol = 1e-9 * mn[i] + 1e-9;
          if (d > tol) ++later, max_later = std::max(max_later, d);
          if (d < -tol) ++earlier, max_earlier = std::max(max_earlier, -d);
        }
        j["min_property"] = {{"later", later}, {"max_later_ms", max_later}, {"earlier", earlier},
                             {"max_earlier_ms", max_earlier}};
      }
      std::cerr << j.dump() << '\n';
      out["cases"].push_back(j);
    }
  std::cout << out.dump(1) << '\n';
  return 0;
}
