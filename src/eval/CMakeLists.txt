radmesh_add_library(eval SOURCES reference.cpp error.cpp
  DEPS radmesh::mesh radmesh::visibility radmesh::formfactor TBB::tbb)
