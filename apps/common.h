#pragma once
/// Flags shared by every verb, added by one helper each so that they mean the same
/// everywhere (docs/architecture.md, conventions), and the stderr logger the verbs use.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "geometry/tag_table.h"

#include <tbb/global_control.h>

namespace ecgtwin::cli {

/// Options every verb may take. Stored by the subcommand's callback (shared_ptr).
struct Common {
  bool quiet = false;          ///< -q: no logs on stderr
  int threads = 0;             ///< --threads: 0 = all cores
  unsigned long long seed = 0; ///< --seed
  bool json = false;           ///< --json: machine-readable stdout
  std::string tags;            ///< --tags: tag table JSON ("" = default numbering)
  std::string output;          ///< -o/--output: the main output
};

void add_quiet(CLI::App* sub, Common& c);
void add_threads(CLI::App* sub, Common& c);
void add_seed(CLI::App* sub, Common& c);
void add_json(CLI::App* sub, Common& c);
void add_tags(CLI::App* sub, Common& c);
/// -o/--output; `required` makes it mandatory. A file output (not `folder`) is checked
/// up front: its directory must exist.
CLI::Option* add_output(CLI::App* sub, Common& c, const std::string& what, bool required = true,
                        bool folder = false);
/// A required positional input file (its absence is reported by the reader: exit 3).
CLI::Option* add_input(CLI::App* sub, std::string& path, const std::string& name,
                       const std::string& what);

/// The clearance flags of the verbs that move a heart (transform, cohort): what to keep
/// clear of (a halo sphere from halo.json or centre+radius, or a model's surfaces) and
/// the minimum distance.
struct ClearanceFlags {
  std::string halo, halo_centre, against;
  double halo_radius = 0, clearance = -1; ///< mm; clearance < 0: the default
};
void add_clearance_flags(CLI::App* sub, ClearanceFlags& f);

/// The help formatter of every verb: options shown with a plain value word (NUMBER,
/// INTEGER, TEXT, FILE), their choices and default in words, never parser internals.
std::shared_ptr<CLI::Formatter> plain_formatter();

/// A check for an option naming an output file: its directory must exist (exit 3 before
/// any work). Used by -o and every side-output option.
CLI::Validator output_file();

/// --threads, --seed and --json for a verb that has no use for them: accepted (so that
/// every verb takes the shared flags, as Makefiles pass them blindly) and documented as
/// having no effect there.
void add_unused_shared_flags(CLI::App* sub, Common& c, bool threads, bool seed, bool json);

/// The tissue names of a tag table (valid names in conductivity.json, cv.json ...).
std::vector<std::string> tissue_names(const TagTable& tags);

/// Limits TBB to c.threads (when > 0) for as long as the returned object lives.
std::unique_ptr<tbb::global_control> apply_threads(const Common& c);

/// A line on stderr ("ecgtwin <verb>: message") unless -q.
void log(const Common& c, const std::string& verb, const std::string& message);

} // namespace ecgtwin::cli
