// ecgtwin eikonal: activation times (ms) of a heart mesh from stimuli and conduction
// velocities (docs/forward_eikonal.md).
#include "common.h"
#include "forward/eikonal_activation.h"
#include "forward/eikonal_breakthrough.h"
#include "io/dat.h"
#include "io/read_mesh.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <sstream>

namespace ecgtwin::cli {

namespace {
forward::Activation activation_or_hint(const TetMesh& mesh, const TagTable& tags, const forward::CvTable& cv,
                              const std::vector<forward::StimulusSite>& sites, const forward::ActivationOptions& o) {
  try {
    return forward::compute_activation(mesh, tags, cv, sites, o);
  } catch (const forward::UnreachedNodesError& e) {
    throw AlgorithmError(std::string(e.what()) + " (--allow-unreached)");
  }
}
} // namespace

void verb_eikonal(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto mesh_path = std::make_shared<std::string>();
  auto stimuli = std::make_shared<std::string>(), cv = std::make_shared<std::string>();
  auto dat = std::make_shared<std::string>();
  auto allow = std::make_shared<bool>(false);
  auto scheme = std::make_shared<std::string>("factored");
  auto* sub = app.add_subcommand("eikonal", "Activation times (ms) on the heart's tets: anisotropic Eikonal "
                                            "equation, fast iterative method");
  add_input(sub, *mesh_path, "HEART", "Heart mesh (tags, fibres and sheets per tet)");
  sub->add_option("--stimuli", *stimuli, "stimuli.json: sites (node ids or centre/radius) with onset_ms")
      ->required()->check(CLI::ExistingFile);
  sub->add_option("--cv", *cv, "cv.json: velocities (m/s) per tissue along fibre/sheet/normal; "
                               "default myocardium 0.6/0.4/0.2, endocardium 2.0/1.0/0.5")
      ->check(CLI::ExistingFile);
  add_tags(sub, *c);
  add_output(sub, *c, "Output mesh with point data 'activation' (ms, NaN where passive)");
  sub->add_option("--dat", *dat, "Also write activation as an openCARP .dat (-1 where none)")->check(output_file());
  sub->add_flag("--allow-unreached", *allow, "Leave active regions no stimulus reaches as NaN instead of failing");
  sub->add_option("--scheme", *scheme, "Local update: 'factored' (default; T = T0 + u near each stimulated node) "
                                      "or 'plain' (linear interpolation of T, the scheme of fim-python)")
      ->check(CLI::IsMember({"factored", "plain"}));
  add_threads(sub, *c);
  add_json(sub, *c);
  add_quiet(sub, *c);
  sub->callback([=] {
    const auto threads = apply_threads(*c);
    const TagTable tags = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const forward::CvTable table = cv->empty() ? forward::default_cv_table() : forward::read_cv_table(*cv, tissue_names(tags));
    const auto sites = forward::read_stimuli(*stimuli);
    TetMesh mesh = read_mesh(*mesh_path);
    forward::ActivationOptions o;
    o.allow_unreached = *allow;
    o.mesh_name = *mesh_path;
    o.stimuli_name = *stimuli;
    o.factored = *scheme == "factored";
    const auto start = std::chrono::steady_clock::now();
    const forward::Activation a = activation_or_hint(mesh, tags, table, sites, o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto sites_epi = forward::breakthrough_sites(mesh, tags, a.time);
    mesh.point_data["activation"] = a.time;
    write_mesh(c->output, mesh);
    if (!dat->empty()) write_dat(*dat, a.time);
    std::ostringstream m;
    m << "total activation time " << a.last - a.first << " ms (" << a.first << " to " << a.last
      << " ms); last activated: node " << a.last_node << " in " << a.last_region << "; " << a.active_nodes
      << " nodes activated, " << a.passive_nodes << " passive, " << a.unreached_nodes << " unreached; "
      << a.stats.rounds << " rounds, " << secs << " s; " << sites_epi.size() << " epicardial breakthrough sites";
    log(*c, "eikonal", m.str());
    for (const auto& b : sites_epi) {
      std::ostringstream l;
      l << "breakthrough at " << b.time_ms << " ms: node " << b.node << " (" << b.xyz.x() << ", " << b.xyz.y() << ", "
        << b.xyz.z() << ") mm";
      log(*c, "eikonal", l.str());
    }
    if (c->json) {
      nlohmann::json j = {{"units", {{"time", "ms"}, {"position", "mm"}, {"wall", "s"}}},
                          {"first_ms", a.first}, {"last_ms", a.last}, {"total_ms", a.last - a.first},
                          {"last_node", a.last_node}, {"last_region", a.last_region},
                          {"last_position", {mesh.V(a.last_node, 0), mesh.V(a.last_node, 1), mesh.V(a.last_node, 2)}},
                          {"active_nodes", a.active_nodes}, {"passive_nodes", a.passive_nodes},
                          {"unreached_nodes", a.unreached_nodes}, {"rounds", a.stats.rounds}, {"scheme", *scheme},
                          {"wall", secs}};
      j["breakthroughs"] = nlohmann::json::array();
      for (const auto& b : sites_epi)
        j["breakthroughs"].push_back({{"node", b.node}, {"time_ms", b.time_ms}, {"xyz", {b.xyz.x(), b.xyz.y(), b.xyz.z()}}});
      std::cout << j.dump(1) << '\n';
    }
  });
}

} // namespace ecgtwin::cli
