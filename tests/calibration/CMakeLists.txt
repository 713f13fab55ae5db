# ecgtwin calibrate: the tiny model's own ECG fitted back from perturbed parameters.
ecgtwin_add_python_test(NAME calibration_self_fit SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/self_fit.py")
set_tests_properties(calibration_self_fit PROPERTIES TIMEOUT 400)
