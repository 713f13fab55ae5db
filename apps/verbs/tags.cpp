// ecgtwin tags: writes the default tag table (or checks and rewrites a given one).
#include "common.h"
#include "geometry/tag_table.h"

#include "core/atomic_file.h"

#include <iostream>
#include <nlohmann/json.hpp>

namespace ecgtwin::cli {

void verb_tags(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto* sub = app.add_subcommand("tags", "Write the default tag table (tissue name -> tag numbers) as JSON");
  add_tags(sub, *c);
  add_output(sub, *c, "Output tag table JSON (stdout if absent)", false);
  add_quiet(sub, *c);
  add_unused_shared_flags(sub, *c, true, true, true);
  sub->callback([c] {
    const TagTable t = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    if (!c->output.empty()) {
      write_tag_table(c->output, t);
      log(*c, "tags", "wrote " + c->output);
      if (c->json) std::cout << read_file(c->output);
      return;
    }
    // Without -o the table goes to stdout, as the same JSON a file would hold.
    nlohmann::json j;
    j["units"] = "none";
    for (const auto& [name, list] : t.tags) j[name] = list;
    std::cout << j.dump(2) << '\n';
  });
}

} // namespace ecgtwin::cli
