radmesh_add_library(eval SOURCES reference.cpp error.cpp reference_cache.cpp discretisation.cpp failure_metrics.cpp surface_means.cpp
  DEPS radmesh::core radmesh::scene radmesh::mesh radmesh::visibility radmesh::formfactor radmesh::surface nlohmann_json::nlohmann_json TBB::tbb)
