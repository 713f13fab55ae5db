#pragma once
/// Flags shared by every verb, added by one helper each so that they mean the same
/// everywhere (docs/architecture.md, conventions), and the stderr logger the verbs use.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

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
/// -o/--output; `required` makes it mandatory.
CLI::Option* add_output(CLI::App* sub, Common& c, const std::string& what, bool required = true);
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

/// Limits TBB to c.threads (when > 0) for as long as the returned object lives.
std::unique_ptr<tbb::global_control> apply_threads(const Common& c);

/// A line on stderr ("ecgtwin <verb>: message") unless -q.
void log(const Common& c, const std::string& verb, const std::string& message);

} // namespace ecgtwin::cli
