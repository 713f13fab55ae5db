# What `cmake --install` puts in place (components: runtime = the tool, its man pages,
# completion and docs; development = libraries, headers and the CMake package config):
#   bin/ecgtwin                                     (apps/CMakeLists.txt)
#   share/man/man1/ecgtwin.1, ecgtwin-VERB.1        (packaging/, when help2man is found)
#   share/bash-completion/completions/ecgtwin
#   share/doc/ecgtwin/  README.md, docs/*.md
#   lib/libecgtwin_*.a, include/ecgtwin/<area>/*.h  (cmake/EcgtwinLibrary.cmake)
#   lib/cmake/ecgtwin/ecgtwinConfig.cmake           find_package(ecgtwin): ecgtwin::geometry, ...
include(CMakePackageConfigHelpers)

if(ECGTWIN_HAVE_MANPAGES)
  install(DIRECTORY "${ECGTWIN_MAN_DIR}/" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1"
          COMPONENT runtime FILES_MATCHING PATTERN "*.1")
endif()
install(FILES "${PROJECT_SOURCE_DIR}/completion/ecgtwin.bash" RENAME ecgtwin
        DESTINATION "${CMAKE_INSTALL_DATADIR}/bash-completion/completions" COMPONENT runtime)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/LICENSE"
        DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}/docs"
        COMPONENT runtime FILES_MATCHING PATTERN "*.md")
# The tiny model of the quick start and the pipelines, so that the installed tool can run
# the documented examples without the sources.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/meshes/" DESTINATION "${CMAKE_INSTALL_DATADIR}/ecgtwin/meshes"
        COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/pipelines/" DESTINATION "${CMAKE_INSTALL_DATADIR}/ecgtwin/pipelines"
        COMPONENT runtime PATTERN "__pycache__" EXCLUDE)

set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/ecgtwin")
install(EXPORT ecgtwinTargets NAMESPACE ecgtwin:: DESTINATION "${config_dir}"
        COMPONENT development)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/ecgtwinConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/ecgtwinConfig.cmake" INSTALL_DESTINATION "${config_dir}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ecgtwinConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ecgtwinConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/ecgtwinConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/EcgtwinFindCholmod.cmake"
        DESTINATION "${config_dir}" COMPONENT development)
