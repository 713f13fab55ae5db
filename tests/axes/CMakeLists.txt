# Axes, transformations, clearance, cohort plans (issue 4). Verification tests say which
# analytic solution they check; CLI tests cover the bad-input exits of the three verbs.
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
# The cohort tests also check the CLI's Makefile writer (apps/cohort_makefile.cpp).
ecgtwin_add_gtest(test_axes SOURCES ${sources} "${PROJECT_SOURCE_DIR}/apps/cohort_makefile.cpp"
  LIBS ecgtwin::core ecgtwin::io ecgtwin::geometry ecgtwin::cohort)
target_include_directories(test_axes PRIVATE "${PROJECT_SOURCE_DIR}")
# The long axis of geo1 and shapes made from it (needs anatomy's surface queries; skips
# without the shared geo1 surface).
ecgtwin_add_gtest(test_axes_geo1 SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/geo1_long_axis_verification.cpp"
  LIBS ecgtwin::anatomy)

set(data "${CMAKE_CURRENT_SOURCE_DIR}/data")
ecgtwin_add_python_test(NAME axes_pipeline SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/pipeline_test.py")

# Bad input: exit 2 (usage) or 3 (file), one line on stderr, no output left behind. The
# step errors are found before any mesh is read, so HEART can be any existing file.
ecgtwin_add_cli_test(NAME axes_cli_missing_rv_tag EXIT 2 STDERR_REGEX "no 'rv_blood'"
  ARGS axes ${data}/axes.json --tags ${data}/tags_no_rv.json -o a.json ABSENT a.json)
ecgtwin_add_cli_test(NAME axes_cli_no_model EXIT 3 ARGS axes no_such.vtu -o a.json ABSENT a.json)
ecgtwin_add_cli_test(NAME axes_cli_bad_long_axis EXIT 2 STDERR_REGEX "--long-axis: bogus not in \\{auto,pca,base_normal,lv_cavity,apex_base\\}"
  ARGS axes ${data}/axes.json --long-axis bogus -o a.json ABSENT a.json)
ecgtwin_add_cli_test(NAME transform_cli_unknown_axis EXIT 2 STDERR_REGEX "cardiac axis \\(ab, rl or pa\\), not 'xx'"
  ARGS transform ${data}/axes.json --axes ${data}/axes.json --rotate xx=10 -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_translate_cardiac_axis EXIT 2 STDERR_REGEX "torso axis \\(rl, pa or si\\), not 'ab'"
  ARGS transform ${data}/axes.json --axes ${data}/axes.json --translate ab=30 -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_nan EXIT 2 STDERR_REGEX "'nan' is not a finite number"
  ARGS transform ${data}/axes.json --axes ${data}/axes.json --translate rl=nan -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_nan_scale EXIT 2 STDERR_REGEX "not a finite number"
  ARGS transform ${data}/axes.json --axes ${data}/axes.json --scale nan -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_no_torso_axes EXIT 2 STDERR_REGEX "no torso axes"
  ARGS transform ${data}/axes.json --axes ${data}/axes_no_torso.json --translate rl=30 -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_bad_axes_file EXIT 3 STDERR_REGEX "tags_no_rv.json: missing key 'origin'"
  ARGS transform ${data}/axes.json --axes ${data}/tags_no_rv.json --rotate pa=10 -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME transform_cli_nothing_to_do EXIT 2 STDERR_REGEX "nothing to do"
  ARGS transform ${data}/axes.json --axes ${data}/axes.json -o h.vtu ABSENT h.vtu)
ecgtwin_add_cli_test(NAME cohort_cli_study EMPTY_STDERR
  ARGS cohort --axes ${data}/axes.json -o plan.json --make plan.mk -q)
ecgtwin_add_cli_test(NAME cohort_cli_bad_plan EXIT 2 ARGS cohort --axes ${data}/axes.json --plan foo -o p.json ABSENT p.json)
ecgtwin_add_cli_test(NAME cohort_cli_bad_bound EXIT 2 STDERR_REGEX "--bound 'tra-ab=3'"
  ARGS cohort --axes ${data}/axes.json --bound tra-ab=3 -o p.json ABSENT p.json)
ecgtwin_add_cli_test(NAME cohort_cli_clearance_needs_heart EXIT 2 STDERR_REGEX "needs the reference heart"
  ARGS cohort --axes ${data}/axes.json --halo-centre 0,0,0 --halo-radius 50 -o p.json ABSENT p.json)
ecgtwin_add_cli_test(NAME cohort_cli_bad_halo_centre EXIT 2 STDERR_REGEX "--halo-centre: expected three finite numbers"
  ARGS cohort --axes ${data}/axes.json --heart ${data}/axes.json --halo-centre 0,nan,0 --halo-radius 50 -o p.json ABSENT p.json)
ecgtwin_add_python_test(NAME axes_sample_anatomy SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/sample_anatomy_test.py")
# The generator's heart is long-axis dominant (base-apex 101 mm vs 87 mm wide, docs/anatomy.md),
# so AB lies within 5 degrees of the generator's long axis (1.37 degrees on meshes/tiny).
