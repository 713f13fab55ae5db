// ecgtwin convert: any volume mesh format to any other, any surface format to any other.
#include "common.h"
#include "io/read_mesh.h"

#include <iostream>
#include <nlohmann/json.hpp>

namespace ecgtwin::cli {
namespace {

bool surface_only(const std::string& path) { return is_surface_format(path) && !is_volume_format(path); }

} // namespace

void verb_convert(CLI::App& app) {
  struct Args {
    std::string in, out, units, out_units;
    bool ascii = false, compress = false;
  };
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "convert", "Convert a volume mesh to another volume format, or a surface to another surface "
                 "format (surface mode when IN or OUT is .vtp .stl .obj .ply .off)");
  // Positional IN OUT (the one verb whose input and output are positional). Not add_input: a missing IN must
  // be exit 3, reported by the reader, not a parse error (exit 2).
  sub->add_option("IN", a->in, "Input mesh or surface")->required();
  sub->add_option("OUT", a->out, "Output mesh or surface; the extension picks the format")->required()->check(output_file());
  sub->add_option("--units", a->units, "Unit of IN's coordinates (mm, um, cm, m); default: IN's format's own");
  sub->add_option("--out-units", a->out_units, "Unit of OUT's coordinates; default: OUT's format's own");
  sub->add_flag("--ascii", a->ascii, "Write text where the format has text and binary");
  sub->add_flag("--compress", a->compress, "zlib-compress where the format allows (VTU, VTP)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  add_unused_shared_flags(sub, *c, false, true, true);
  sub->callback([c, a] {
    const auto threads = apply_threads(*c);
    for (const std::string* u : {&a->units, &a->out_units})
      if (!u->empty()) mm_per_unit(*u);  // unknown unit -> UsageError before any work
    ReadOptions ro;
    ro.units = a->units;
    WriteOptions wo;
    wo.units = a->out_units;
    wo.binary = !a->ascii;
    wo.compress = a->compress;
    if (surface_only(a->in) || surface_only(a->out)) {
      const SurfaceMesh s = read_surface(a->in, ro);
      write_surface(a->out, s, wo);
      log(*c, "convert", "wrote " + a->out + " (" + std::to_string(s.V.rows()) + " points, " +
                             std::to_string(s.F.rows()) + " triangles)");
      if (c->json)
        std::cout << nlohmann::json{{"input", a->in}, {"output", a->out}, {"points", s.V.rows()}, {"triangles", s.F.rows()}}.dump(2) << '\n';
    } else {
      const TetMesh m = read_mesh(a->in, ro);
      write_mesh(a->out, m, wo);
      log(*c, "convert", "wrote " + a->out + " (" + std::to_string(m.V.rows()) + " points, " +
                             std::to_string(m.T.rows()) + " tets)");
      if (c->json)
        std::cout << nlohmann::json{{"input", a->in}, {"output", a->out}, {"points", m.V.rows()}, {"tets", m.T.rows()}}.dump(2) << '\n';
    }
  });
}

} // namespace ecgtwin::cli
