// Speed of the activation on a heart mesh (e.g. the paper preset's halo/heart.vtu with
// its heart_stimuli.json, generated, not committed): the same computation as
// `ecgtwin eikonal` (compute_activation, default tags and velocities), timed apart from
// reading the mesh. Prints one JSON document: process CPU and wall seconds of the whole
// activation and of the solver's set-up and rounds, rounds, updates and changes per
// active node, meeting fronts, total activation. Usage:
//   eikonal_heart HEART.vtu STIMULI.json [--scheme factored|plain] [--threads K] [--repeat N]
//                 [--window-scale S] [--meeting-rings R] [--meeting-margin M]   (EikonalOptions; defaults as the CLI)
#include "forward/eikonal_activation.h"
#include "io/read_mesh.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>

using namespace ecgtwin;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: eikonal_heart HEART.vtu STIMULI.json [--scheme factored|plain] [--threads K] [--repeat N]\n";
    return 2;
  }
  int threads = 0, repeat = 1;
  const forward::EikonalOptions defaults;
  double window_scale = defaults.window_scale;
  int meeting_rings = defaults.meeting_rings;
  double meeting_margin = defaults.meeting_margin;
  bool factored = true;
  for (int a = 3; a < argc; ++a) {
    const std::string k = argv[a];
    if (a + 1 >= argc) {
      std::cerr << "eikonal_heart: missing value after " << k << '\n';
      return 2;
    }
    if (k == "--threads") threads = std::stoi(argv[++a]);
    else if (k == "--repeat") repeat = std::max(1, std::stoi(argv[++a]));
    else if (k == "--scheme") factored = std::string(argv[++a]) != "plain";
    else if (k == "--window-scale") window_scale = std::stod(argv[++a]);
    else if (k == "--meeting-rings") meeting_rings = std::stoi(argv[++a]);
    else if (k == "--meeting-margin") meeting_margin = std::stod(argv[++a]);
    else {
      std::cerr << "eikonal_heart: unknown argument " << k << '\n';
      return 2;
    }
  }
  std::unique_ptr<tbb::global_control> gc;
  if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  const TetMesh mesh = read_mesh(argv[1]);
  const auto sites = forward::read_stimuli(argv[2]);
  forward::ActivationOptions o;
  o.factored = factored;
  o.eikonal.window_scale = window_scale;
  o.eikonal.meeting_rings = meeting_rings;
  o.eikonal.meeting_margin = meeting_margin;
  nlohmann::json runs = nlohmann::json::array();
  for (int r = 0; r < repeat; ++r) {
    const std::clock_t c0 = std::clock();
    const auto w0 = std::chrono::steady_clock::now();
    const forward::Activation a = forward::compute_activation(mesh, default_tag_table(), forward::default_cv_table(), sites, o);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    const double n = double(std::max(1L, a.active_nodes));
    runs.push_back({{"activation_cpu", cpu}, {"activation_wall", wall}, {"setup_cpu", a.stats.setup_cpu},
                    {"solve_cpu", a.stats.solve_cpu}, {"setup_wall", a.stats.setup_wall},
                    {"solve_wall", a.stats.solve_wall}, {"rounds", a.stats.rounds},
                    {"updates_per_node", double(a.stats.updates) / n}, {"changes_per_node", double(a.stats.changes) / n},
                    {"meeting_fronts", a.stats.meeting_fronts}, {"window_ms", a.stats.window}, {"active_nodes", a.active_nodes},
                    {"total_ms", a.last - a.first}});
  }
  nlohmann::json out = {{"mesh", argv[1]}, {"scheme", factored ? "factored" : "plain"},
                        {"window_scale", window_scale}, {"meeting_rings", meeting_rings},
                        {"threads", threads}, {"units", {{"cpu", "process CPU s, all threads"}, {"wall", "s"}}},
                        {"runs", runs}};
  std::cout << out.dump(1) << '\n';
  return 0;
}
