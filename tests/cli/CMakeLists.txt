# CLI regression and bad-input tests of the foundation verbs.
ecgtwin_add_cli_test(NAME cli_help ARGS --help EMPTY_STDERR)
ecgtwin_add_cli_test(NAME cli_no_verb EXIT 2)
ecgtwin_add_cli_test(NAME cli_bad_flag ARGS tags --no-such-flag EXIT 2)
ecgtwin_add_cli_test(NAME cli_tags_write ARGS tags -o tags.json -q EMPTY_STDERR)

# Every defect listed in issue 20 ("no silently wrong result"), one named case each.
ecgtwin_add_python_test(NAME cli_issue20_defects SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/issue20_defects.py")
set_tests_properties(cli_issue20_defects PROPERTIES TIMEOUT 900)

# The libFuzzer targets (fuzz/), built with clang and run for a few seconds each, when
# clang++ is there; skipped (77) otherwise.
find_program(ECGTWIN_CLANGXX NAMES clang++-14 clang++)
if(ECGTWIN_CLANGXX)
  add_test(NAME fuzz_readers_short COMMAND bash "${PROJECT_SOURCE_DIR}/fuzz/run.sh" 5)
  set_tests_properties(fuzz_readers_short PROPERTIES TIMEOUT 1800 LABELS fuzz
    ENVIRONMENT "CXX_FUZZ=${ECGTWIN_CLANGXX};ECGTWIN_FUZZ_BUILD=${PROJECT_BINARY_DIR}/fuzz")
endif()
