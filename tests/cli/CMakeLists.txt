# CLI regression and bad-input tests of the foundation verbs.
ecgtwin_add_cli_test(NAME cli_help ARGS --help EMPTY_STDERR)
ecgtwin_add_cli_test(NAME cli_no_verb EXIT 2)
ecgtwin_add_cli_test(NAME cli_bad_flag ARGS tags --no-such-flag EXIT 2)
ecgtwin_add_cli_test(NAME cli_tags_write ARGS tags -o tags.json -q EMPTY_STDERR)

# Every defect listed in issue 20 ("no silently wrong result"), one named case each.
ecgtwin_add_python_test(NAME cli_issue20_defects SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/issue20_defects.py")
set_tests_properties(cli_issue20_defects PROPERTIES TIMEOUT 900)

# The libFuzzer targets run in tests/io_formats (fuzz_readers: every reader, PLY, JSON and
# WFDB included), one run at a time over the one fuzzer build.
