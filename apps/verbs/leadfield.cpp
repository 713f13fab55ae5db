// ecgtwin leadfield: lead weights of a model (one factorisation for all electrodes).
#include "common.h"
#include "forward/lead_weights.h"
#include "io/read_mesh.h"

#include "core/errors.h"

#include <algorithm>

namespace ecgtwin::cli {

namespace {
/// A heart tet needs a fibre for its anisotropic conductivity: a zero or non-finite one is
/// a defect of the model file (exit 3 naming it, as eikonal does), found before the solve.
void check_heart_fibres(const TetMesh& model, const TagTable& tags, const std::string& path) {
  const std::vector<int> heart = tags.of(std::vector<std::string>{"myocardium", "endocardium"});
  for (Eigen::Index t = 0; t < model.T.rows(); ++t) {
    if (!std::binary_search(heart.begin(), heart.end(), model.tag[t])) continue;
    if (model.fibre.rows() != model.T.rows())
      throw FormatError(path, "heart tets need fibres (cell data 'fibre') for anisotropic conductivity");
    if (!model.fibre.row(t).allFinite() || !(model.fibre.row(t).norm() > 0))
      throw FormatError(path, "tet " + std::to_string(t) + ": fibre is zero or not finite");
  }
}
} // namespace

void verb_leadfield(CLI::App& app) {
  auto c = std::make_shared<Common>();
  struct Opts {
    std::string model, electrodes, table = "study-a", file, reference;
    std::vector<std::string> remove;
    std::string save_conductivity;
    std::string solver = "auto";
    double tol = forward::SolverOptions{}.rel_tol, memory_gib = 0;
    std::vector<std::pair<std::string, std::string>> sets;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("leadfield", "Lead weights W (electrodes x heart nodes, phi = W Vm) of a model");
  add_input(sub, o->model, "MODEL", "Heart-torso model (tets with tissue tags; fibres in the heart)");
  sub->add_option("--electrodes", o->electrodes, "electrodes.json (names, xyz in mm, model nodes)")
      ->required();
  sub->add_option("--table", o->table, "Conductivity table: study-a or study-b")->capture_default_str();
  sub->add_option("--conductivity", o->file, "conductivity.json overriding the table");
  sub->add_option("--remove-tissue", o->remove, "Give this tissue the torso conductivity (repeatable)");
  sub->add_option("--reference", o->reference, "Electrode grounded as reference (default: the first)");
  sub->add_option("--save-conductivity", o->save_conductivity, "Also write the conductivities used (JSON)")->check(output_file());
  sub->add_option("--solver", o->solver,
                  "Linear solver: cholmod (direct), amg (hypre BoomerAMG + CG), auto (amg from 100000 nodes)")
      ->check(CLI::IsMember({"auto", "cholmod", "amg"}))
      ->capture_default_str();
  sub->add_option("--solver-tol", o->tol, "amg: relative residual per lead field")
      ->check(CLI::Range(1e-16, 1e-6))
      ->capture_default_str();
  sub->add_option("--memory-limit", o->memory_gib, "GiB the solver may use (0: the memory available); exit 1 above")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--set", o->sets, "Another electrode set and its output: ELECTRODES.json LF.json (repeatable; one "
                                    "solver set-up for all sets)");
  add_tags(sub, *c);
  add_output(sub, *c, "Lead weights metadata lf.json (W goes beside it as lf.npy)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, o] {
    const auto limit = apply_threads(*c);
    const TagTable tags = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    forward::Conductivities cond = forward::conductivity_table(o->table);
    if (!o->file.empty()) cond = forward::read_conductivities(o->file, cond, tissue_names(tags));
    forward::remove_tissues(cond, o->remove);
    const TetMesh model = read_mesh(o->model);
    check_heart_fibres(model, tags, o->model);
    const auto sites = forward::read_electrode_sites(o->electrodes);
    forward::LeadFieldOptions lo;
    lo.reference = o->reference;
    lo.solver.kind = forward::parse_solver_kind(o->solver);
    lo.solver.rel_tol = o->tol;
    lo.solver.memory_limit_bytes = o->memory_gib * 1073741824.0;
    std::vector<std::vector<forward::ElectrodeSite>> sets = {sites};
    for (const auto& [electrodes, output] : o->sets) sets.push_back(forward::read_electrode_sites(electrodes));
    log(*c, "leadfield", std::to_string(model.V.rows()) + " nodes, " + std::to_string(sites.size()) + " electrodes");
    const std::vector<forward::LeadWeights> all = forward::compute_lead_weight_sets(model, tags, cond, sets, lo);
    const forward::LeadWeights& lw = all.front();
    log(*c, "leadfield", "solver " + lw.solver);
    for (size_t s = 1; s < all.size(); ++s) forward::write_lead_weights(o->sets[s - 1].second, all[s]);
    forward::write_lead_weights(c->output, lw);
    if (!o->save_conductivity.empty()) forward::write_conductivities(o->save_conductivity, cond);
    log(*c, "leadfield", "wrote " + c->output + " (" + std::to_string(lw.W.rows()) + " x " +
                             std::to_string(lw.W.cols()) + ")");
  });
}

} // namespace ecgtwin::cli
