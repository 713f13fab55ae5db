// ecgtwin sources: transmembrane potential V_m(x, t) from activation times and the AP
// template (ap.json), as an openCARP .igb time series (docs/forward_eikonal.md).
#include "common.h"
#include "forward/ecg_simulation.h"
#include "forward/sources.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/dat.h"
#include "io/read_mesh.h"

#include <sstream>

namespace ecgtwin::cli {

void verb_sources(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto act_path = std::make_shared<std::string>(), ap_path = std::make_shared<std::string>();
  auto heart = std::make_shared<std::string>();
  auto times = std::make_shared<forward::SourceTimes>();
  auto* sub = app.add_subcommand("sources", "Transmembrane potential V_m(x,t) (mV) from activation times and an "
                                            "AP template, as an openCARP .igb");
  add_input(sub, *act_path, "ACTIVATION", "Activation: a mesh with point data 'activation' (from eikonal) or a .dat");
  sub->add_option("--ap", *ap_path, "ap.json: AP template and APD rule (defaults if absent)")->check(CLI::ExistingFile);
  sub->add_option("--heart", *heart, "Heart mesh the sources are for (prescribed activation: the reference "
                                     "heart's activation reused node for node on a scaled heart; node counts must match)")
      ->check(CLI::ExistingFile);
  sub->add_option("--dt", times->step, "Time step, ms (default 1)");
  sub->add_option("--t0", times->start, "First sample, ms (default 0)");
  sub->add_option("--samples", times->count, "Number of samples (default: until the last repolarisation)");
  add_output(sub, *c, "Output .igb (x = nodes, t = samples, mV)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([=] {
    const auto threads = apply_threads(*c);
    if (extension_of(c->output) != "igb") throw UsageError(c->output + ": the output must be an .igb file");
    const forward::ApTemplate ap = ap_path->empty() ? forward::ApTemplate{} : forward::read_ap_template(*ap_path);
    Eigen::VectorXd act;
    forward::ApdCoordinates coords; // from the activation mesh; a .dat has none (the gradients must be 0)
    if (extension_of(*act_path) == "dat") {
      act = read_dat(*act_path);
    } else {
      const TetMesh m = read_mesh(*act_path);
      const auto it = m.point_data.find("activation");
      if (it == m.point_data.end() || it->second.cols() != 1)
        throw FormatError(*act_path, "no point data 'activation' (1 component); run `ecgtwin eikonal` first");
      act = it->second.col(0);
      coords = forward::apd_coordinates(m, act);
    }
    if (!heart->empty()) {
      const TetMesh h = read_mesh(*heart);
      if (h.V.rows() != act.size())
        throw FormatError(*act_path, std::to_string(act.size()) + " activation values but " + *heart + " has " +
                                         std::to_string(h.V.rows()) + " nodes (prescribed activation needs the same mesh connectivity)");
    }
    forward::SourceTimes t = *times;
    const Eigen::MatrixXf vm = forward::transmembrane_sources(act, ap, t, coords);
    write_igb(c->output, vm, t);
    std::ostringstream m;
    m << "wrote " << c->output << ": " << vm.cols() << " nodes, " << t.count << " samples from " << t.start
      << " ms every " << t.step << " ms";
    log(*c, "sources", m.str());
  });
}

} // namespace ecgtwin::cli
