// Heterogeneous verification: a slab 16 x 8 x 8 mm with a fast endocardial layer
// (z < 2 mm, 2.0/1.0/0.5 m/s) under slow myocardium (0.6/0.4/0.2 m/s), fibres along a
// fixed oblique frame, one point stimulus in the myocardium at (2, 4, 5) mm: the front
// dives into the fast layer, runs ahead in it and re-emerges (a head wave). No closed form
// is used; the reference is the same problem on the finest mesh (h_ref), compared at the
// nodes of each coarser mesh (nested Kuhn grids share their nodes). Prints JSON.
// Usage: eikonal_layers [--h H...] [--ref H] [--scheme factored|plain] [--threads K]
#include "forward/eikonal_activation.h"
#include "geometry/make_block.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace ecgtwin;

namespace {

const Eigen::Vector3d kSize(16, 8, 8);

struct Solved {
  int nx, ny, nz;
  Eigen::VectorXd t;
};

Solved solve(double h, bool factored) {
  BlockOptions bo;
  bo.nx = int(std::lround(kSize.x() / h)), bo.ny = int(std::lround(kSize.y() / h)), bo.nz = int(std::lround(kSize.z() / h));
  bo.size = kSize;
  TetMesh m = make_block(bo);
  const Eigen::Vector3d f = Eigen::Vector3d(1, 0.3, 0.2).normalized(), s0(0, 1, 0.4);
  const Eigen::Vector3d s = (s0 - s0.dot(f) * f).normalized();
  m.fibre = f.transpose().replicate(m.T.rows(), 1);
  m.sheet = s.transpose().replicate(m.T.rows(), 1);
  for (long t = 0; t < m.T.rows(); ++t) {
    double z = 0;
    for (int k = 0; k < 4; ++k) z += m.V(m.T(t, k), 2) / 4;
    m.tag[t] = z < 2 ? 14 : 1; // endocardium : myocardium (default tag table)
  }
  const long i = std::lround(2 / h), j = std::lround(4 / h), k = std::lround(5 / h);
  forward::StimulusSite site;
  site.name = "point";
  site.nodes = {i + long(bo.nx + 1) * (j + long(bo.ny + 1) * k)};
  forward::ActivationOptions o;
  o.factored = factored;
  return {bo.nx, bo.ny, bo.nz, forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), {site}, o).time};
}

} // namespace

int main(int argc, char** argv) {
  std::vector<double> hs;
  double ref = 0.125;
  bool factored = true;
  int threads = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (k == "--h") while (a + 1 < argc && argv[a + 1][0] != '-') hs.push_back(std::stod(argv[++a]));
    else if (k == "--ref" && a + 1 < argc) ref = std::stod(argv[++a]);
    else if (k == "--scheme" && a + 1 < argc) factored = std::string(argv[++a]) != "plain";
    else if (k == "--threads" && a + 1 < argc) threads = std::stoi(argv[++a]);
    else {
      std::cerr << "eikonal_layers: unknown argument " << k << '\n';
      return 2;
    }
  }
  if (hs.empty()) hs = {1, 0.5, 0.25};
  std::unique_ptr<tbb::global_control> gc;
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  const Solved r = solve(ref, factored);
  nlohmann::json out;
  out["units"] = {{"h", "mm"}, {"time", "ms"}};
  out["scheme"] = factored ? "factored" : "plain";
  out["reference_h"] = ref;
  out["reference_total_ms"] = r.t.maxCoeff();
  double prev = 0, prev_h = 0;
  for (double h : hs) {
    const Solved c = solve(h, factored);
    const int q = int(std::lround(h / ref));
    double max_abs = 0, sum = 0, max_rel = 0;
    long n = 0;
    for (int k = 0; k <= c.nz; ++k)
      for (int j = 0; j <= c.ny; ++j)
        for (int i = 0; i <= c.nx; ++i) {
          const double tc = c.t[i + long(c.nx + 1) * (j + long(c.ny + 1) * k)];
          const double tr = r.t[q * i + long(r.nx + 1) * (q * j + long(r.ny + 1) * q * k)];
          const double e = tc - tr;
          max_abs = std::max(max_abs, std::abs(e)), sum += std::abs(e), ++n;
          if (tr > 1) max_rel = std::max(max_rel, std::abs(e) / tr);
        }
    nlohmann::json j = {{"h", h}, {"nodes", n}, {"max_abs", max_abs}, {"mean_abs", sum / double(n)},
                        {"max_rel_beyond_1ms", max_rel}, {"total_ms", c.t.maxCoeff()}};
    if (prev > 0) j["order_max_abs"] = std::log(prev / max_abs) / std::log(prev_h / h);
    prev = max_abs, prev_h = h;
    out["levels"].push_back(j);
    std::cerr << j.dump() << '\n';
  }
  std::cout << out.dump(1) << '\n';
  return 0;
}
