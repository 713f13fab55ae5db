# `cmake --install` into a fresh prefix, the man pages, the bash completion and the CMake
# package config seen from a consumer project (install_check.py).
add_test(NAME install_prefix_and_consumer
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/install_check.py"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(install_prefix_and_consumer PROPERTIES LABELS install TIMEOUT 600
  ENVIRONMENT "ECGTWIN_BUILD_DIR=${PROJECT_BINARY_DIR};ECGTWIN_SOURCE_DIR=${PROJECT_SOURCE_DIR};ECGTWIN_VERSION=${PROJECT_VERSION}")
