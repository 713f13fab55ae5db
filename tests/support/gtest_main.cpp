// The main() of every GoogleTest executable: the process-wide settings first
// (core/process.h), as in the ecgtwin binary, so that tests see what users get.
// A test that cannot run in this build (e.g. it needs Gmsh and the build has none) gets
// ECGTWIN_SKIP_REASON from ctest (cmake/EcgtwinTesting.cmake): it prints the reason and
// exits 77, which ctest reports as skipped.
#include "core/process.h"

#include <cstdlib>
#include <gtest/gtest.h>
#include <iostream>

int main(int argc, char** argv) {
  ecgtwin::initialise_process();
  testing::InitGoogleTest(&argc, argv);
  if (const char* reason = std::getenv("ECGTWIN_SKIP_REASON"); reason && *reason) {
    std::cout << reason << '\n';
    return 77; // ctest: skipped (SKIP_RETURN_CODE)
  }
  return RUN_ALL_TESTS();
}
