// ecgtwin axes: the cardiac eigenaxes and torso axes of a model or heart submesh.
#include "common.h"
#include "core/atomic_file.h"
#include "geometry/axes.h"
#include "io/read_mesh.h"

#include <cstdio>
#include <iostream>

namespace ecgtwin::cli {

void verb_axes(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto input = std::make_shared<std::string>();
  auto frame = std::make_shared<std::string>("model");
  auto opt = std::make_shared<AxesOptions>();
  auto* sub = app.add_subcommand("axes", "Cardiac eigenaxes (AB, RL, PA, LV origin) and torso axes of a model, as axes.json");
  add_input(sub, *input, "MODEL", "Model or heart submesh (heart tissues and lv_blood, rv_blood tagged)");
  add_tags(sub, *c);
  add_output(sub, *c, "Output axes.json");
  sub->add_option("--torso-frame", *frame, "Torso axes from the model frame (x left, y anterior, z superior) or from the torso's PCA")
      ->check(CLI::IsMember({"model", "pca"}))
      ->capture_default_str();
  sub->add_option("--min-eigen-gap", opt->min_eigen_gap, "Refuse when (l1 - l2)/l1 is below this")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--long-axis", opt->long_axis, "Long-axis rule: auto, or one candidate (pca, base_normal, lv_cavity, apex_base)")
      ->check(CLI::IsMember({"auto", "pca", "base_normal", "lv_cavity", "apex_base"}))
      ->capture_default_str();
  add_json(sub, *c);
  add_quiet(sub, *c);
  add_threads(sub, *c);
  sub->callback([c, input, frame, opt] {
    const auto threads = apply_threads(*c);
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    opt->torso = *frame == "pca" ? TorsoFrame::pca : TorsoFrame::model;
    require_axes_tags(table);
    const TetMesh m = read_mesh(*input);
    CardiacAxes a = compute_axes(m, table, *opt);
    // The library says "requested by the caller"; here the request is the flag.
    if (opt->long_axis != "auto") a.long_axis_rule = "requested (--long-axis " + opt->long_axis + ")";
    write_axes(c->output, a);
    char line[256];
    std::snprintf(line, sizeof line,
                  "AB (%.4f, %.4f, %.4f; %s), origin (%.2f, %.2f, %.2f) mm, eigenvalues %.1f %.1f %.1f mm^2; wrote %s",
                  a.ab.x(), a.ab.y(), a.ab.z(), a.long_axis.c_str(), a.origin.x(), a.origin.y(), a.origin.z(), a.eigenvalues[0],
                  a.eigenvalues[1], a.eigenvalues[2], c->output.c_str());
    log(*c, "axes", line);
    if (c->json) std::cout << read_file(c->output);
  });
}

} // namespace ecgtwin::cli
