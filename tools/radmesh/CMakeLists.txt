# The radmesh command: argument binding and console output only (the work is in src/app);
# one file per subcommand.
add_executable(radmesh main.cpp cmd_refine.cpp cmd_batch.cpp cmd_reference.cpp cmd_render.cpp cmd_compare.cpp cmd_failures.cpp
  setting_options.cpp console.cpp terminal.cpp)
target_link_libraries(radmesh PRIVATE radmesh::app radmesh::render CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(radmesh PRIVATE
  RADMESH_VERSION="${PROJECT_VERSION}"
  RADMESH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")  # compare runs tools/charts.py
radmesh_set_warnings(radmesh)
