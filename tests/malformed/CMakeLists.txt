# The malformed-input corpus: every file below tests/malformed/<format>/ must make
# `ecgtwin convert FILE out.<ext>` exit 3 with one line on stderr that names the file
# (its name up to the first dot: openCARP sets share it)
# and leave no output (nor a temporary) behind. Files are grouped by format; a file
# named *.surface.<ext> is read as a surface (written to out.vtp), others as volumes.
file(GLOB_RECURSE cases CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*")
list(SORT cases)
foreach(f ${cases})
  get_filename_component(name "${f}" NAME)
  get_filename_component(fmt_dir "${f}" DIRECTORY)
  get_filename_component(fmt "${fmt_dir}" NAME)
  string(REGEX REPLACE "\\..*$" "" base "${name}")
  if(name MATCHES "\\.surface\\.")
    set(out out.vtp)
  else()
    set(out out.vtu)
  endif()
  string(REGEX REPLACE "[^A-Za-z0-9_.-]" "_" stem "${name}")
  ecgtwin_add_cli_test(NAME malformed_${fmt}_${stem} ARGS convert "${f}" ${out}
    EXIT 3 STDERR_REGEX "${base}" ABSENT ${out})
endforeach()

# The hostile-input suite (hostile.py): malformed inputs generated at run time for every
# reader and JSON input, each checked for exit code, one stderr line naming the file, no
# signal, no leftover output and bounded peak RSS. One test per group of readers.
foreach(group volume surface json wfdb csv special options)
  ecgtwin_add_python_test(NAME hostile_${group} SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/hostile.py" ARGS ${group})
  set_tests_properties(hostile_${group} PROPERTIES TIMEOUT 900 LABELS hostile)
endforeach()
