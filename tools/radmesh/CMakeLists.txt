# The radmesh command: one file per subcommand.
add_executable(radmesh main.cpp cmd_refine.cpp cmd_batch.cpp manifest.cpp cmd_reference.cpp cmd_render.cpp cmd_compare.cpp cmd_failures.cpp count_notation.cpp pipeline.cpp scene_lookup.cpp terminal.cpp)
target_link_libraries(radmesh PRIVATE radmesh::solver radmesh::io radmesh::eval radmesh::lightmap radmesh::render CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(radmesh PRIVATE
  RADMESH_DATA_DIR="${RADMESH_DATA_DIR}" RADMESH_VERSION="${PROJECT_VERSION}"
  RADMESH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")  # compare runs tools/charts.py
radmesh_set_warnings(radmesh)
