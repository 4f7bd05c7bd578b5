# app: the refine pipeline as a library (typed job and result, JSON report), the settings
# schema, batch manifests, scene lookup and count notation. tools/radmesh binds it to a
# command line.
radmesh_add_library(app
  SOURCES settings.cpp manifest.cpp pipeline.cpp report.cpp scene_lookup.cpp scene_preparation.cpp count_notation.cpp
  DEPS radmesh::core radmesh::scene radmesh::oracle radmesh::mesh radmesh::visibility radmesh::solver radmesh::display radmesh::surface radmesh::io radmesh::eval radmesh::lightmap nlohmann_json::nlohmann_json)
# The built-in scenes: scene_lookup.cpp falls back to the source tree's data/.
target_compile_definitions(radmesh_app PRIVATE RADMESH_DATA_DIR="${RADMESH_DATA_DIR}")
