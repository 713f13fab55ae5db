// ecgtwin: one entry point, one verb per file in apps/verbs/. Maps library errors to
// the exit codes of docs/architecture.md: 0 ok, 1 algorithm could not do it, 2 usage, 3 I/O/format.
#include "ecgtwin_version.h"
#include "geometry/errors.h"
#include "verbs_generated.h"

#include <CLI/CLI.hpp>
#include <dlfcn.h>
#include <iostream>
#include <new>

namespace {
// CHOLMOD's supernodal factorisation calls BLAS; a multi-threaded OpenBLAS splits its
// sums differently with the thread count (lead weights moved by ~6e-16), which breaks
// "same output at any --threads". BLAS therefore always runs on one thread; our own
// parallelism (TBB) is deterministic. Looked up at run time, because libblas.so.3 may be
// another implementation (reference BLAS is single-threaded anyway).
void pin_blas_to_one_thread() {
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}
}  // namespace

int main(int argc, char** argv) {
  pin_blas_to_one_thread();
  CLI::App app{"ecgtwin: heart-torso anatomy cohorts and their 12-lead ECGs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ecgtwin " ECGTWIN_VERSION);
  ecgtwin::cli::add_all_verbs(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const ecgtwin::UsageError& e) {
    std::cerr << "ecgtwin: " << e.what() << '\n';
    return 2;
  } catch (const ecgtwin::IoError& e) {
    std::cerr << "ecgtwin: " << e.what() << '\n';
    return 3;
  } catch (const ecgtwin::AlgorithmError& e) {
    std::cerr << "ecgtwin: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "ecgtwin: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ecgtwin: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
