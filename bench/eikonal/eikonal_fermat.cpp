// Heterogeneous verification against Fermat's principle (forward/eikonal_verification.h,
// layered_case): a 12 x 8 x 6 mm slab, an isotropic fast layer z < 2 mm (2.0 m/s) under
// slow tissue (0.6 m/s), a point stimulus in the layer at (3, 4, 1) mm. The exact time in
// the slow tissue is the refracted path, computed per node by a 1-D minimisation. Prints
// one JSON document: per h the error over the nodes >= 1 mm from the source and its order.
// Usage: eikonal_fermat [--h H...] [--scheme factored|plain] [--threads K]
#include "forward/eikonal_verification.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace ecgtwin;

int main(int argc, char** argv) {
  std::vector<double> hs;
  bool factored = true;
  int threads = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--h") while (a + 1 < argc && argv[a + 1][0] != '-') hs.push_back(std::stod(argv[++a]));
    else if (k == "--scheme" && a + 1 < argc) factored = std::string(argv[++a]) != "plain";
    else if (k == "--threads" && a + 1 < argc) threads = std::stoi(argv[++a]);
    else {
      std::cerr << "eikonal_fermat: unknown argument " << k << '\n';
      return 2;
    }
  }
  if (hs.empty()) hs = {1, 0.5, 0.25, 0.125};
  std::unique_ptr<tbb::global_control> gc;
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  nlohmann::json out = {{"units", {{"h", "mm"}, {"time", "ms"}}}, {"scheme", factored ? "factored" : "plain"},
                        {"problem", "12 x 8 x 6 mm, isotropic 2.0 m/s for z < 2 mm, 0.6 m/s above, point stimulus at (3, 4, 1) mm"}};
  double prev = 0, prev_h = 0;
  for (const double h : hs) {
    const forward::LayeredCase c = forward::layered_case({12, 8, 6}, h, 2, 2.0, 0.6, {3, 4, 1});
    forward::EikonalStats st;
    const forward::LayeredError e = forward::layered_error(c, forward::solve_layered_case(c, factored, &st), forward::layered_exact(c));
    nlohmann::json j = {{"h", h}, {"nodes", e.nodes}, {"slow_nodes", e.slow_nodes}, {"max_abs", e.max_abs},
                        {"max_rel", e.max_rel}, {"slow_max_abs", e.slow_max_abs}, {"min_signed", e.min_signed},
                        {"solve_cpu", st.solve_cpu}};
    if (prev > 0) j["order_max_abs"] = std::log(prev / e.max_abs) / std::log(prev_h / h);
    prev = e.max_abs, prev_h = h;
    out["levels"].push_back(j);
  }
  std::cout << out.dump(1) << '\n';
  return 0;
}
