// core/process.h: the process-wide settings every ecgtwin program starts with.
#include "core/process.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <gtest/gtest.h>

using namespace ecgtwin;

// The settings are made once, at start-up (the test main calls initialise_process()), so
// they are checked in a fresh process: the "threadsafe" death-test style re-executes this
// binary, which runs main() and its start-up again with the environment given here.
TEST(Process, SetsTheEnvironmentAtStartUpWithoutOverridingTheUsersMpiChoices) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // The re-executed child runs this body again: the user's environment is made in the
  // parent only (the child is the one told which death test to run).
  if (GTEST_FLAG_GET(internal_run_death_test).empty()) {
    setenv("OMPI_MCA_mpi_warn_on_fork", "1", 1); // the user's choice
    setenv("OPENBLAS_NUM_THREADS", "2", 1);      // overridden on purpose (determinism)
    unsetenv("OMPI_MCA_btl");
  }
  EXPECT_EXIT(
      {
        const char* btl = std::getenv("OMPI_MCA_btl");
        const char* fork = std::getenv("OMPI_MCA_mpi_warn_on_fork");
        const char* blas = std::getenv("OPENBLAS_NUM_THREADS");
        std::fprintf(stderr, "btl=%s fork=%s blas=%s hwloc=%s\n", btl ? btl : "-", fork ? fork : "-",
                     blas ? blas : "-", std::getenv("HWLOC_HIDE_ERRORS") ? "set" : "-");
        std::exit(0);
      },
      testing::ExitedWithCode(0), "btl=self fork=1 blas=1 hwloc=set");
}

TEST(Process, PinsOpenBlasToOneThreadWhenLoaded) {
  void* blas = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_GLOBAL);
  if (blas == nullptr) GTEST_SKIP() << "OpenBLAS is not installed (reference BLAS is single-threaded)";
  using Get = int (*)();
  using Set = void (*)(int);
  auto get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  auto set = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  ASSERT_TRUE(get && set);
  set(2);
  ASSERT_EQ(get(), 2) << "this OpenBLAS ignores openblas_set_num_threads";
  initialise_process();
  EXPECT_EQ(get(), 1);
}

TEST(Process, RunsTheRegisteredShutdownsAtExitLastFirst) {
  EXPECT_EXIT(
      {
        at_process_exit([] { std::fputs("first registered\n", stderr); });
        at_process_exit([] { std::fputs("second registered\n", stderr); });
        std::exit(0);
      },
      testing::ExitedWithCode(0), "second registered\nfirst registered\n");
}
