# The tiny study through pipelines/profiles/slurm on a one-node SLURM cluster that the
# test starts on localhost (needs slurm-wlm and munge; skipped, saying why, without them).
ecgtwin_add_python_test(NAME pipeline_slurm_tiny SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/slurm_tiny.py")
set_tests_properties(pipeline_slurm_tiny PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
