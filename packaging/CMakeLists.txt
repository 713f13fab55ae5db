# Man pages (one per verb, generated from the binary's --help by help2man) and bash
# completion; installed by cmake/EcgtwinInstall.cmake.
set(ECGTWIN_MAN_DIR "${CMAKE_CURRENT_BINARY_DIR}/man" PARENT_SCOPE)
set(ECGTWIN_HAVE_MANPAGES FALSE PARENT_SCOPE)
if(ECGTWIN_BUILD_MANPAGES)
  find_program(HELP2MAN_EXECUTABLE help2man)
  if(HELP2MAN_EXECUTABLE)
    set(stamp "${CMAKE_CURRENT_BINARY_DIR}/man/ecgtwin.1")
    add_custom_command(OUTPUT "${stamp}"
      COMMAND "${CMAKE_COMMAND}" "-DEXE=$<TARGET_FILE:ecgtwin>"
              "-DHELP2MAN=${HELP2MAN_EXECUTABLE}" "-DVERSION=${PROJECT_VERSION}"
              "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/man"
              -P "${PROJECT_SOURCE_DIR}/cmake/EcgtwinManPages.cmake"
      DEPENDS ecgtwin "${PROJECT_SOURCE_DIR}/cmake/EcgtwinManPages.cmake"
      COMMENT "Generating man pages with help2man" VERBATIM)
    add_custom_target(manpages ALL DEPENDS "${stamp}")
    set(ECGTWIN_HAVE_MANPAGES TRUE PARENT_SCOPE)
  else()
    message(STATUS "help2man not found: no man pages (apt install help2man)")
  endif()
endif()
