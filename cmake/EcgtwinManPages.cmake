# Writes one man page per verb, and ecgtwin.1, with help2man from the binary's own --help
# (so the pages always match the CLI definitions). Run by packaging/CMakeLists.txt:
#   cmake -DEXE=ecgtwin -DHELP2MAN=help2man -DVERSION=x.y.z -DOUT=dir -P EcgtwinManPages.cmake
execute_process(COMMAND "${EXE}" --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --help: exit ${rc}")
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/wrappers")
string(REPLACE "\n" ";" lines "${help}")
set(in_verbs FALSE)
set(verbs "")
foreach(line ${lines})
  if(line MATCHES "^Subcommands:")
    set(in_verbs TRUE)
  elseif(in_verbs AND line MATCHES "^  ([a-z][a-z0-9-]*) +(.*)$")
    list(APPEND verbs "${CMAKE_MATCH_1}")
    set(desc_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  elseif(in_verbs AND NOT line MATCHES "^ ")
    set(in_verbs FALSE)
  endif()
endforeach()
if(NOT verbs)
  message(FATAL_ERROR "${EXE} --help lists no subcommands")
endif()

# help2man runs `PROGRAM --help`; a verb becomes a program through a two-line wrapper
# whose name (ecgtwin-VERB) is the page's name.
function(run_help2man program name out extra)
  execute_process(COMMAND "${HELP2MAN}" --no-info --no-discard-stderr
    "--version-string=${VERSION}" "--name=${name}" "--section=1"
    "--source=ecgtwin ${VERSION}" "--manual=ecgtwin manual" ${extra}
    -o "${out}" "${program}" RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "help2man ${program}: exit ${rc}\n${err}")
  endif()
endfunction()

set(see_also "")
foreach(verb ${verbs})
  set(wrapper "${OUT}/wrappers/ecgtwin-${verb}")
  file(WRITE "${wrapper}" "#!/bin/sh\nexec \"${EXE}\" ${verb} \"$@\"\n")
  file(CHMOD "${wrapper}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  file(WRITE "${OUT}/wrappers/${verb}.h2m"
       "[SEE ALSO]\n.BR ecgtwin (1)\n.PP\nThe user guide: /usr/share/doc/ecgtwin/ (docs/ of the sources).\n")
  string(REPLACE "\\" "\\\\" desc "${desc_${verb}}")
  run_help2man("${wrapper}" "${desc}" "${OUT}/ecgtwin-${verb}.1"
               "--include=${OUT}/wrappers/${verb}.h2m")
  string(APPEND see_also ".BR ecgtwin-${verb} (1),\n")
endforeach()
file(WRITE "${OUT}/wrappers/ecgtwin.h2m"
     "[EXIT STATUS]\n0 success; 1 the algorithm could not do it; 2 usage error; 3 input/output or format error.\n"
     "[SEE ALSO]\n${see_also}\n.PP\nThe user guide: /usr/share/doc/ecgtwin/ (docs/ of the sources).\n")
run_help2man("${EXE}" "heart-torso anatomy cohorts and their 12-lead ECGs" "${OUT}/ecgtwin.1"
             "--include=${OUT}/wrappers/ecgtwin.h2m")
file(REMOVE_RECURSE "${OUT}/wrappers")
list(LENGTH verbs count)
message(STATUS "man pages: ecgtwin.1 and ${count} verbs")
