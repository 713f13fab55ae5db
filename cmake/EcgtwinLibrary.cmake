# ecgtwin_library(NAME LIBS ...): one library per library folder, made of every .cpp
# below it, exported as ecgtwin::NAME (an INTERFACE target while a folder has no
# sources yet). Include paths are from the project root: #include "geometry/mesh.h",
# both in the build tree and once installed (headers under include/ecgtwin/).
# Every library is installed with its headers and exported in ecgtwinTargets.cmake
# (cmake/EcgtwinInstall.cmake), so find_package(ecgtwin) gives the same ecgtwin::NAME.
function(ecgtwin_library name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  set(includes "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>"
               "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ecgtwin>")
  if(sources)
    add_library(ecgtwin_${name} STATIC ${sources})
    target_include_directories(ecgtwin_${name} PUBLIC ${includes})
    target_link_libraries(ecgtwin_${name} PUBLIC ${ARG_LIBS})
  else()
    add_library(ecgtwin_${name} INTERFACE)
    target_include_directories(ecgtwin_${name} INTERFACE ${includes})
    target_link_libraries(ecgtwin_${name} INTERFACE ${ARG_LIBS})
  endif()
  set_target_properties(ecgtwin_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(ecgtwin::${name} ALIAS ecgtwin_${name})
  install(TARGETS ecgtwin_${name} EXPORT ecgtwinTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT development)
  file(GLOB_RECURSE headers RELATIVE "${PROJECT_SOURCE_DIR}" CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
  foreach(header ${headers})
    get_filename_component(dir "${header}" DIRECTORY)
    install(FILES "${PROJECT_SOURCE_DIR}/${header}" COMPONENT development
            DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ecgtwin/${dir}")
  endforeach()
endfunction()
