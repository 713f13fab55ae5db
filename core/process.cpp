#include "core/process.h"

#include <cstdlib>
#include <dlfcn.h>
#include <mutex>
#include <string>
#include <unistd.h>
#include <vector>

namespace ecgtwin {
namespace {

std::mutex& exit_mutex() {
  static std::mutex m;
  return m;
}

std::vector<void (*)()>& exit_shutdowns() {
  static std::vector<void (*)()> shutdowns; // never destroyed before run_exit_shutdowns
  return shutdowns;
}

void run_exit_shutdowns() {
  std::vector<void (*)()> todo;
  {
    std::lock_guard<std::mutex> lock(exit_mutex());
    todo.swap(exit_shutdowns());
  }
  for (auto it = todo.rbegin(); it != todo.rend(); ++it) (*it)();
}

// OpenBLAS starts its thread pool when it is loaded, from OPENBLAS_NUM_THREADS (default:
// one thread per core, whose idle workers spin). The ecgtwin binary opens CHOLMOD, and
// with it OpenBLAS, only when a verb first needs it (apps/cholmod_on_demand.cpp), so the
// variable set here keeps OpenBLAS to the calling thread from the start; where BLAS is
// already loaded, openblas_set_num_threads pins it. The user's own value is overridden
// on purpose: more threads would change the results (core/process.h).
void pin_loaded_blas() {
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}

void set_environment() {
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  setenv("OMPI_MCA_btl", "self", 0);
  setenv("OMPI_MCA_btl_base_warn_component_unused", "0", 0);
  setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
  // Open MPI's hwloc prints "[hwloc/linux] failed to find sysfs cpu topology" on stderr
  // where /sys is not mounted (containers, chroots); the topology is not used here.
  setenv("HWLOC_HIDE_ERRORS", "2", 0);
}

} // namespace

void initialise_process() {
  // The environment is set once (setenv is not safe once other threads read it); BLAS is
  // pinned at each call, as a library may have loaded OpenBLAS since.
  static std::once_flag once;
  std::call_once(once, [] {
    set_environment();
    exit_mutex(); // both constructed before the handler is registered: destroyed after it runs
    exit_shutdowns();
    std::atexit(run_exit_shutdowns);
  });
  pin_loaded_blas();
}

void start_with_huge_pages(char** argv) {
  const char* set = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = set ? set : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string with = (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", with.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Not restarted (no /proc): the variable stays for child processes, which is harmless.
}

void at_process_exit(void (*shutdown)()) {
  initialise_process();
  std::lock_guard<std::mutex> lock(exit_mutex());
  exit_shutdowns().push_back(shutdown);
}

} // namespace ecgtwin
