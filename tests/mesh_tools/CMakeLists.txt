# Mesh tools: quality, validation, submeshes, boundaries (unit tests) and the verbs
# info / convert / extract / surface (CLI tests on meshes written at test time).
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ecgtwin_add_gtest(test_mesh_tools SOURCES ${sources} LIBS ecgtwin::core ecgtwin::io ecgtwin::geometry TBB::tbb)

# The fixture: block.vtu, inverted.vtu, block_surface.vtp in data/ (see make_test_meshes.cpp).
add_executable(mesh_tools_make_test_meshes make_test_meshes.cpp)
target_link_libraries(mesh_tools_make_test_meshes PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry)
set(data "${CMAKE_CURRENT_BINARY_DIR}/data")
file(MAKE_DIRECTORY "${data}")
add_test(NAME mesh_tools_make_data COMMAND mesh_tools_make_test_meshes "${data}")
set_tests_properties(mesh_tools_make_data PROPERTIES FIXTURES_SETUP mesh_tools_data)

set(cli_tests "")
macro(mt_cli name)
  ecgtwin_add_cli_test(NAME mesh_tools_${name} ${ARGN})
  list(APPEND cli_tests mesh_tools_${name})
endmacro()

# info: valid 0 (stdout only), inverted 1 naming the defect, bad flag 2, missing file 3.
mt_cli(info_valid ARGS info "${data}/block.vtu" -q EMPTY_STDERR)
mt_cli(info_valid_json ARGS info "${data}/block.vtu" --json --threads 1 EMPTY_STDERR)
mt_cli(info_surface ARGS info "${data}/block_surface.vtp" -q EMPTY_STDERR)
mt_cli(info_inverted ARGS info "${data}/inverted.vtu" -q EXIT 1 STDERR_REGEX "inverted.vtu: inverted_tets: 1 [(]tet 17[)]")
mt_cli(info_bad_flag ARGS info "${data}/block.vtu" --no-such-flag EXIT 2)
mt_cli(info_bad_units ARGS info "${data}/block.vtu" --units furlong EXIT 2 STDERR_REGEX "furlong")
mt_cli(info_missing ARGS info no_such_mesh.vtu EXIT 3 STDERR_REGEX "no_such_mesh.vtu")
# convert: volume and surface round trips, errors.
mt_cli(convert_vtu_msh ARGS convert "${data}/block.vtu" out.msh -q EMPTY_STDERR)
mt_cli(convert_vtu_carp ARGS convert "${data}/block.vtu" out.elem --out-units um -q EMPTY_STDERR)
mt_cli(convert_surface_stl ARGS convert "${data}/block_surface.vtp" out.stl -q EMPTY_STDERR)
mt_cli(convert_missing ARGS convert no_such_mesh.vtu out.vtu EXIT 3 STDERR_REGEX "no_such_mesh" ABSENT out.vtu)
mt_cli(convert_bad_flag ARGS convert "${data}/block.vtu" out.vtu --frobnicate EXIT 2 ABSENT out.vtu)
mt_cli(convert_bad_ext ARGS convert "${data}/block.vtu" out.xyz EXIT 2 ABSENT out.xyz)
# extract: by tissue and by tag; nothing selected 1 and no output; unknown tissue 2.
mt_cli(extract_tissue ARGS extract "${data}/block.vtu" --tissues lv_blood -o sub.vtu -q EMPTY_STDERR)
mt_cli(extract_empty ARGS extract "${data}/block.vtu" --tags-keep 9 -o sub.vtu -q EXIT 1
       STDERR_REGEX "no cell has tag 9" ABSENT sub.vtu sub.nod sub.eidx sub.json)
mt_cli(extract_unknown_tissue ARGS extract "${data}/block.vtu" --tissues spleen -o sub.vtu EXIT 2
       STDERR_REGEX "spleen" ABSENT sub.vtu)
mt_cli(extract_both_selectors ARGS extract "${data}/block.vtu" --tissues lv_blood --tags-keep 1 -o sub.vtu EXIT 2)
mt_cli(extract_missing ARGS extract no_such_mesh.vtu --tags-keep 1 -o sub.vtu EXIT 3 STDERR_REGEX "no_such_mesh")
# surface: boundary, interface, no shared face 1.
mt_cli(surface_boundary ARGS surface "${data}/block.vtu" --tissues myocardium -o surf.vtp -q EMPTY_STDERR)
mt_cli(surface_interface ARGS surface "${data}/block.vtu" --tags-keep 1 --interface-with lv_blood -o mid.vtp -q EMPTY_STDERR)
mt_cli(surface_no_interface ARGS surface "${data}/block.vtu" --tags-keep 1 --interface-with 7 -o mid.vtp -q EXIT 1
       STDERR_REGEX "share no face" ABSENT mid.vtp mid.nod)
mt_cli(surface_bad_format ARGS surface "${data}/block.vtu" --tags-keep 1 -o surf.vtu EXIT 2 ABSENT surf.vtu)
set_tests_properties(${cli_tests} PROPERTIES FIXTURES_REQUIRED mesh_tools_data)

# Outputs checked by an external client (meshio, numpy): info JSON values, convert round
# trips, extract maps reproduce the parent, surface parent_id and mid plane.
ecgtwin_add_python_test(NAME mesh_tools_outputs SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.py"
  ARGS "${data}")
set_tests_properties(mesh_tools_outputs PROPERTIES FIXTURES_REQUIRED mesh_tools_data)
