# The radmesh command: one file per subcommand.
add_executable(radmesh main.cpp cmd_refine.cpp cmd_batch.cpp cmd_reference.cpp pipeline.cpp scene_lookup.cpp terminal.cpp)
target_link_libraries(radmesh PRIVATE radmesh::solver radmesh::io radmesh::eval radmesh::lightmap CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(radmesh PRIVATE
  RADMESH_DATA_DIR="${RADMESH_DATA_DIR}" RADMESH_VERSION="${PROJECT_VERSION}")
radmesh_set_warnings(radmesh)
