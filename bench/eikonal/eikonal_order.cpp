// Error at a fixed physical distance (4-5 mm from the source, 10 mm block) under refinement,
// the point-source problem of eikonal_block, for both schemes; prints one JSON document
// (docs/forward_eikonal.md). Usage: eikonal_order [N...] (default 16 32 64).
#include "forward/eikonal_verification.h"
#include "geometry/make_block.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace ecgtwin;

int main(int argc, char** argv) {
  std::vector<int> levels;
  for (int a = 1; a < argc; ++a) levels.push_back(std::stoi(argv[a]));
  if (levels.empty()) levels = {16, 32, 64};
  const double size = 10;
  forward::PointSource p;
  p.x0 = Eigen::Vector3d::Constant(5);
  p.fibre = Eigen::Vector3d(1, 2, 3).normalized();
  p.sheet = Eigen::Vector3d(-2, 1, 0.5);
  nlohmann::json j;
  j["units"] = {{"h", "mm"}, {"max_abs", "ms"}, {"distance", "mm"}};
  j["problem"] = "point source at the centre of a 10 mm Kuhn block, 0.6/0.4/0.2 m/s, fibres along (1,2,3); "
                 "errors over nodes 4-5 mm from x0; exact times within 2.5 edge lengths";
  for (const std::string scheme : {"plain", "factored"}) {
    double prev_mean = 0, prev_max = 0;
    for (int n : levels) {
      BlockOptions o;
      o.nx = o.ny = o.nz = n;
      o.size = Eigen::Vector3d::Constant(size);
      const TetMesh m = make_block(o);
      const double h = size / n;
      const Eigen::VectorXd init = forward::point_source_initial(m.V, p, 2.5 * h);
      const forward::EikonalOptions eo = scheme == "plain" ? forward::EikonalOptions{} : forward::point_source_factored(p, init);
      const Eigen::VectorXd t = forward::solve_eikonal(m.V, m.T, forward::uniform_metrics(m.T.rows(), p), init, eo);
      const Eigen::VectorXd ex = forward::exact_point_source(m.V, p);
      double sum = 0, mx = 0, ab = 0;
      long c = 0;
      for (long i = 0; i < m.V.rows(); ++i) {
        const double d = (m.V.row(i).transpose() - p.x0).norm();
        if (d < 4 || d >= 5) continue;
        const double e = std::abs(t[i] - ex[i]) / ex[i];
        sum += e, mx = std::max(mx, e), ab = std::max(ab, std::abs(t[i] - ex[i])), ++c;
      }
      const double mean = sum / double(c);
      nlohmann::json r = {{"scheme", scheme}, {"n", n}, {"h", h}, {"nodes", c}, {"mean_rel", mean},
                          {"max_rel", mx}, {"max_abs", ab}};
      if (prev_mean > 0) r["order_mean"] = std::log2(prev_mean / mean), r["order_max"] = std::log2(prev_max / mx);
      j["levels"].push_back(r);
      prev_mean = mean, prev_max = mx;
    }
  }
  std::cout << j.dump(1) << '\n';
  return 0;
}
