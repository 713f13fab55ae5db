# Runs the layering check on the fixture (a tree with wrong includes, never compiled) and
# requires it to fail with exactly these lines: each forbidden direction is found, the
# permitted includes (io -> core; geometry -> core, io; forward -> core, signal;
# analysis -> core, signal; cohort -> geometry) are not.
execute_process(COMMAND "${CMAKE_COMMAND}" "-DROOT=${FIXTURE}" -P "${CHECK}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(APPEND out "${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the check passed the fixture:\n${out}")
endif()
set(expected
  "core/mesh.h:4: includes geometry/: core may use no other library"
  "io/vtx.cpp:5: includes geometry/: io may use core"
  "geometry/quality.h:5: includes forward/: geometry may use core, io"
  "forward/uses_remesh.cpp:6: includes remesh/: forward may use core, io, geometry, signal"
  "forward/uses_remesh.cpp:7: includes apps/: a library knows nothing of the CLI"
  "forward/uses_remesh.cpp:8: includes CLI11: a library knows nothing of the CLI"
  "cohort/plan.cpp:4: includes forward/: cohort may use core, geometry"
  "7 forbidden include(s) in 6 files")
foreach(line IN LISTS expected)
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "missing from the check's output: ${line}\n--- output:\n${out}")
  endif()
endforeach()
message("fixture refused as expected")
