# The how-to pages of docs/ run as written (docs/howto-own-model.md).
ecgtwin_add_python_test(NAME howto_own_model SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/own_model.py")
