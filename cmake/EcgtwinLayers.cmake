# The layer table: which ecgtwin library may use (include the headers of, and link) which.
# ecgtwin_library() refuses a link outside it at configure time, each library sees only
# the headers of the libraries it links (per-target include roots), and the test
# `layering_tree` (tests/layering) fails on any `#include "LIB/..."` outside it, so a
# forbidden dependency cannot come in unnoticed. docs/architecture.md explains the layers.
#
# Entry "NAME:USES" (USES comma-separated, empty for none). apps/ may use every library; a
# library may never include apps/ or the CLI (CLI11).
set(ECGTWIN_LAYERS
  "core:"
  "io:core"
  "geometry:core,io"
  "signal:core"
  "cohort:core,geometry"
  "analysis:core,signal"
  "anatomy:core,io,geometry"
  "remesh:core,io,geometry"
  "coords:core,io,geometry"
  "forward:core,io,geometry,signal")

# ecgtwin_layer_uses(OUT name): the libraries `name` may use (a list), or NOTFOUND when
# `name` is not in the table.
function(ecgtwin_layer_uses out name)
  set(${out} NOTFOUND PARENT_SCOPE)
  foreach(entry IN LISTS ECGTWIN_LAYERS)
    string(REGEX REPLACE ":.*" "" lib "${entry}")
    if(lib STREQUAL name)
      string(REGEX REPLACE "^[^:]*:" "" uses "${entry}")
      string(REPLACE "," ";" uses "${uses}")
      set(${out} "${uses}" PARENT_SCOPE)
    endif()
  endforeach()
endfunction()
