// ecgtwin stimuli: a model's stimuli.json renumbered onto a submesh through its .nod map
// (the stimuli of the heart that `ecgtwin halo` cuts out, for `eikonal` on that heart).
#include "common.h"
#include "forward/stimuli_submesh.h"
#include "core/atomic_file.h"
#include "geometry/submesh.h"

namespace ecgtwin::cli {

namespace {
/// "dir/heart.nod" -> "heart.vtu": the submesh written beside its map by halo and extract.
std::string submesh_name_of(const std::string& map_path) {
  const std::string base = map_path.substr(map_path.find_last_of('/') + 1);
  const std::string ext = extension_of(base);
  return (ext.empty() ? base : base.substr(0, base.size() - ext.size() - 1)) + ".vtu";
}
} // namespace

void verb_stimuli(CLI::App& app) {
  struct Args {
    std::string stimuli, map, refer_to;
  };
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "stimuli", "Renumber a model's stimuli.json onto a submesh through the submesh's .nod map (e.g. halo's "
                 "heart.nod): node ids not on the submesh are dropped, every other key is kept");
  add_input(sub, a->stimuli, "STIMULI", "stimuli.json whose node ids are the model's");
  sub->add_option("--map", a->map, "Index map SUB.nod: the model point id of each submesh point (halo, extract)")
      ->required();
  sub->add_option("--refer-to", a->refer_to, "Value of nodes_refer_to in the output (default: the map's name "
                                             "with .vtu, e.g. heart.vtu)");
  add_output(sub, *c, "Output stimuli.json with submesh node ids");
  add_quiet(sub, *c);
  add_unused_shared_flags(sub, *c, true, true, false);
  sub->callback([c, a] {
    check_input_file(a->stimuli);
    check_input_file(a->map);
    const Eigen::VectorXi point_parent = read_index_map(a->map);
    const std::string refer_to = a->refer_to.empty() ? submesh_name_of(a->map) : a->refer_to;
    const forward::StimuliOnSubmesh n = forward::stimuli_on_submesh(a->stimuli, point_parent, a->map, refer_to, c->output);
    log(*c, "stimuli", "wrote " + c->output + ": " + std::to_string(n.node_sites) + " of " +
                           std::to_string(n.sites) + " sites renumbered, " + std::to_string(n.nodes_kept) + " of " +
                           std::to_string(n.nodes_in) + " nodes on " + refer_to);
  });
}

} // namespace ecgtwin::cli
