# End-to-end test of `radmesh compare --quick` (runs the built executable).
radmesh_add_test(compare SOURCES compare_test.cpp DEPS nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(test_compare PRIVATE RADMESH_EXE="$<TARGET_FILE:radmesh>"
  RADMESH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")  # results_section.py
add_dependencies(test_compare radmesh)
