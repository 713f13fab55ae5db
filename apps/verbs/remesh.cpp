// ecgtwin remesh: builds the halo between the fixed halo boundary of a halo folder and a moved
// heart, and writes the assembled model and a quality report (docs/remesh.md).
#include "common.h"
#include "core/atomic_file.h"
#include "core/parse_number.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "remesh/remesh.h"

#include <tbb/parallel_invoke.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace ecgtwin::cli {

namespace {
struct Args {
  std::string halo, heart, quality;
  remesh::RemeshOptions options;
  std::string algorithm = "delaunay", initial = "auto";
  std::vector<std::string> gmsh_set;
};

// remesh_variant, its errors worded with this verb's flags.
TetMesh remesh(remesh::HaloDir&& halo, const TetMesh& heart, const TagTable& table, const remesh::RemeshOptions& o, remesh::RemeshReport& r) {
  try {
    return remesh::remesh_variant(std::move(halo), heart, table, o, r);  // the outer part is not copied
  } catch (const remesh::NoReferenceError& e) {
    throw UsageError("remesh: --initial morph needs a halo folder with a reference mesh (ecgtwin halo without --no-reference): " + e.halo_json);
  } catch (const remesh::QualityFloorError& e) {
    throw AlgorithmError(e.message("--min-dihedral"));
  }
}
} // namespace

void verb_remesh(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("remesh", "Mesh the halo between the fixed halo boundary and a moved heart; write the assembled model and its quality");
  sub->add_option("--halo", a->halo, "halo.json written by `ecgtwin halo`")->required();
  sub->add_option("--heart", a->heart, "Moved heart (ecgtwin transform of the halo folder's heart.vtu)")->required();
  sub->add_option("--json", a->quality, "Write the quality report to this JSON file (without a file: print it on stdout)")->expected(0, 1);
  sub->add_option("--initial", a->initial, "Initial halo mesh: morph (of the halo folder's reference mesh), gmsh, or auto: morph if the folder has a reference, Gmsh if not or if the morph fails (default auto)")->check(CLI::IsMember({"auto", "morph", "gmsh"}));
  sub->add_option("--morph-steps", a->options.morph.max_steps, "Morph: at most this many displacement solves (fractions tried, accepted or halved) (default 12)");
  sub->add_option("--morph-floor", a->options.morph.step_floor_deg, "Morph: a fraction of the displacement is accepted if every tet keeps this minimum dihedral angle, deg (default 4)");
  sub->add_option("--morph-step-target", a->options.morph.step_target_deg, "Morph: the optimiser's target between fractions, deg; 0: --optimize-target (default 0)");
  sub->add_option("--iterations", a->options.iterations, "CGAL tetrahedral_isotropic_remeshing iterations before the optimiser; 0: none (default 0)");
  sub->add_option("--min-dihedral-goal", a->options.min_dihedral_goal, "Below this minimum dihedral angle (deg) after the optimiser, the other Gmsh algorithm (+ optimiser) is tried too; 0: never (default 0; HXT is not byte-deterministic)");
  sub->add_option("--min-dihedral", a->options.min_dihedral, "Refuse (exit 1, nothing written) when the best halo mesh's minimum dihedral angle is below this (deg); 0: accept any valid mesh (default 12)");
  sub->add_option("--algorithm", a->algorithm, "Gmsh 3D algorithm: delaunay (default) or hxt")->check(CLI::IsMember({"delaunay", "hxt"}));
  sub->add_option("--clearance", a->options.clearance, "Minimum heart-to-halo-boundary distance, mm (default: halo.json's)");
  sub->add_option("--outer-rings", a->options.outer_rings, "CGAL pass: outer cells within this many vertex rings of the halo boundary are loaded around the halo (default 2, at least 1)");
  sub->add_option("--heart-rings", a->options.heart_rings, "CGAL pass: heart cells within this many vertex rings of the heart surface are loaded; 0: the whole heart (default 0)");
  sub->add_option("--gmsh-seconds", a->options.fill.seconds, "Time bound of the Gmsh run, s (default 600)");
  sub->add_option("--cgal-seconds", a->options.cgal_seconds, "Time bound of the CGAL run, s (default 120)");
  sub->add_option("--optimize-target", a->options.optimize.target_deg, "Tet optimiser (flips, smoothing, insertion; boundary frozen): works on the tets below this minimum dihedral angle, deg; 0: off (default 18)");
  sub->add_option("--optimize-passes", a->options.optimize.max_passes, "Tet optimiser: at most this many passes (default 12)");
  sub->add_flag("!--no-insert", a->options.optimize.insert, "Tet optimiser: no point insertion (flips and smoothing only)");
  sub->add_option("--optimize-seconds", a->options.optimize_seconds, "Time bound of each optimiser run, s: no new pass is started after it (cooperative, in process; default 120)");
  sub->add_option("--gmsh-set", a->gmsh_set, "Set a Gmsh option before meshing, NAME=VALUE (repeatable), e.g. Mesh.OptimizeNetgen=1");
  add_tags(sub, *c);
  add_output(sub, *c, "Output assembled model (.vtu, .elem/.pts (+.lon), .vtk, .msh, .mesh)");
  add_quiet(sub, *c);
  add_threads(sub, *c);
  auto* json_opt = sub->get_option("--json");
  sub->callback([c, a, json_opt] {
    const auto threads = apply_threads(*c);
    a->options.fill.algorithm = a->algorithm == "hxt" ? 10 : 1;
    a->options.initial = a->initial == "morph" ? remesh::InitialMesh::morph : a->initial == "gmsh" ? remesh::InitialMesh::gmsh : remesh::InitialMesh::automatic;
    if (a->options.morph.max_steps < 1) throw UsageError("--morph-steps must be >= 1");
    if (a->options.iterations < 0) throw UsageError("--iterations must be >= 0");
    for (const auto& kv : a->gmsh_set) {
      const size_t eq = kv.find('=');
      const std::optional<double> v = eq == std::string::npos ? std::nullopt : parse_double(kv.substr(eq + 1));
      if (eq == 0 || !v || !std::isfinite(*v))
        throw UsageError("--gmsh-set: expected NAME=NUMBER, got '" + kv + "'");
      a->options.fill.set.emplace_back(kv.substr(0, eq), *v);
    }
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [](std::chrono::steady_clock::time_point t) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); };
    remesh::HaloDir halo;
    TetMesh heart;
    // The halo folder and the moved heart at once (one after the other at --threads 1).
    tbb::parallel_invoke([&] { halo = remesh::read_halo_dir(a->halo); }, [&] { heart = read_mesh(a->heart); });
    remesh::RemeshReport r;
    r.seconds_read = seconds(t0);
    const TetMesh m = remesh(std::move(halo), heart, table, a->options, r);
    const auto t1 = std::chrono::steady_clock::now();
    write_mesh(c->output, m);
    r.seconds_write = seconds(t1);
    const auto j = remesh::report_json(r);
    if (!a->quality.empty()) write_atomically(a->quality, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    else if (json_opt->count()) std::cout << j.dump(2) << '\n';
    char line[300];
    std::snprintf(line, sizeof line, "halo %ld tets, min dihedral %.2f deg (initial %.2f), %s, %.2f s; clearance %.3f mm; wrote %s",
                  r.halo_tets, r.final.min_dihedral, r.initial.min_dihedral, r.method.c_str(), r.seconds_total, r.clearance.distance, c->output.c_str());
    log(*c, "remesh", line);
  });
}

} // namespace ecgtwin::cli
