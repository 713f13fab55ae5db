// ecgtwin: one entry point, one verb per file in apps/verbs/. The exit-code table of the
// project is enforced here and only here:
//   0  success
//   1  the algorithm could not do what was asked (AlgorithmError, out of memory)
//   2  usage: unknown verb or option, bad option value (one line, nearest name suggested)
//   3  input or output: a file missing, unreadable, malformed or unwritable
//   70 internal error (EX_SOFTWARE): a bug; the message asks for a report
// Every verb runs inside one OutputStaging: its outputs appear together or not at all.
#include "common.h"
#include "ecgtwin_version.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/process.h"
#include "verbs_generated.h"

#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>
#include <new>

namespace {

constexpr int exit_algorithm = 1, exit_usage = 2, exit_io = 3, exit_internal = 70;

std::vector<std::string> verb_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

std::vector<std::string> option_names(const CLI::App& sub) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

const CLI::App* find_verb(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->get_name() == name) return sub;
  return nullptr;
}

/// The first argument that is not an option: the verb ("" if none).
std::string verb_of(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (argv[i][0] != '-') return argv[i];
  return "";
}

/// CLI11's file checks on options ("--stimuli: File does not exist: x") are I/O errors.
bool is_file_error(const std::string& what) {
  for (const char* s : {"File does not exist", "Directory does not exist", "Path does not exist",
                        "File is actually a directory", "cannot write:", "is a directory"})
    if (what.find(s) != std::string::npos) return true;
  return false;
}

/// One line for a parse error, naming the verb and suggesting the nearest option.
int report_parse_error(const CLI::App& app, const std::string& verb, const CLI::ParseError& e) {
  std::string what = e.what();
  const std::string prefix = verb.empty() ? "ecgtwin: " : "ecgtwin " + verb + ": ";
  if (is_file_error(what)) {
    std::cerr << prefix << what << '\n';
    return exit_io;
  }
  const CLI::App* sub = nullptr;
  if (!verb.empty()) sub = find_verb(app, verb);
  const std::string extras = "The following argument was not expected: ";
  const std::string extras2 = "The following arguments were not expected: ";
  for (const std::string& head : {extras, extras2})
    if (sub && what.rfind(head, 0) == 0) {
      const std::string arg = what.substr(head.size(), what.find(' ', head.size()) - head.size());
      what = "unknown option or extra argument '" + arg + "'" + ecgtwin::suggest(arg, option_names(*sub));
    }
  std::cerr << prefix << what << " (see ecgtwin " << (verb.empty() ? "" : verb + " ") << "--help)\n";
  return exit_usage;
}

/// Runs the parsed verb's callback inside an output staging; maps errors to exit codes.
int run(CLI::App& app, int argc, char** argv) {
  const std::string verb = verb_of(argc, argv);
  if (!verb.empty() && !find_verb(app, verb)) {
    std::cerr << "ecgtwin: unknown verb '" << verb << "'" << ecgtwin::suggest(verb, verb_names(app))
              << " (see ecgtwin --help)\n";
    return exit_usage;
  }
  const std::string who = verb.empty() ? "ecgtwin: " : "ecgtwin " + verb + ": ";
  try {
    ecgtwin::OutputStaging staging;
    app.parse(argc, argv);
    staging.commit();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, verb, e);
  } catch (const ecgtwin::UsageError& e) {
    std::cerr << who << e.what() << '\n';
    return exit_usage;
  } catch (const ecgtwin::IoError& e) {
    std::cerr << who << e.what() << '\n';
    return exit_io;
  } catch (const ecgtwin::AlgorithmError& e) {
    std::cerr << who << e.what() << '\n';
    return exit_algorithm;
  } catch (const std::bad_alloc&) {
    std::cerr << who << "out of memory\n";
    return exit_algorithm;
  } catch (const std::exception& e) {
    std::cerr << who << "internal error (a bug in ecgtwin; please report it with the command line): "
              << e.what() << '\n';
    return exit_internal;
  }
  return 0;
}

/// Whether the call only prints help or the version (or nothing): no verb's work, so not
/// worth the ~10 ms of a restart with huge pages.
bool only_help(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help-all") ||
        !std::strcmp(argv[i], "--version"))
      return true;
  return verb_of(argc, argv).empty();
}

} // namespace

int main(int argc, char** argv) {
  if (!only_help(argc, argv)) ecgtwin::start_with_huge_pages(argv); // returns at once when they are on
  ecgtwin::initialise_process(); // BLAS on one thread, MPI defaults, exit handler
  CLI::App app{"ecgtwin: heart-torso anatomy cohorts and their 12-lead ECGs"};
  app.formatter(ecgtwin::cli::plain_formatter());
  app.require_subcommand(1);
  app.set_version_flag("--version", "ecgtwin " ECGTWIN_VERSION);
  ecgtwin::cli::add_all_verbs(app);
  return run(app, argc, argv);
}
