# End-to-end tests of the radmesh command line: runs the built executable in scratch directories.
radmesh_add_test(cli
  SOURCES cli_test.cpp batch_test.cpp failures_test.cpp conformity_test.cpp crack_test.cpp
    triangle_files.cpp crack_raster.cpp  # helpers: exported meshes read back; the GPU-like rasteriser
  DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF  # tinygltf reads .glb outputs back
    radmesh::scene  # the crack test's cameras and rim: Scene::cameras of the built-in scenes
  LABELS e2e)
target_compile_definitions(test_cli PRIVATE
  RADMESH_EXE="$<TARGET_FILE:radmesh>" RADMESH_EXPECTED_VERSION="${PROJECT_VERSION}")
add_dependencies(test_cli radmesh)
# docs/options.md is generated from --help (tools/options_doc.sh): this test fails when the help
# changed and the page was not regenerated (run the script; the failure prints the diff).
add_test(NAME Docs.OptionsReferenceIsTheHelpOfTheBuiltBinary
  COMMAND bash -c "\"$1\" \"$2\" \"$3\" && diff -u \"$4\" \"$3\"" options_doc
    ${PROJECT_SOURCE_DIR}/tools/options_doc.sh $<TARGET_FILE:radmesh> ${CMAKE_CURRENT_BINARY_DIR}/options.md
    ${PROJECT_SOURCE_DIR}/docs/options.md)
set_tests_properties(Docs.OptionsReferenceIsTheHelpOfTheBuiltBinary PROPERTIES LABELS e2e)
