# lightmap: one chart per patch in an atlas, baked from the refined mesh's vertex radiosity.
radmesh_add_library(lightmap
  SOURCES lightmap.cpp
  DEPS radmesh::core radmesh::mesh radmesh::surface TBB::tbb)
