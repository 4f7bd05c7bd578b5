# Visibility module: the only place Embree 3 is used (closest hits and shadow rays).
radmesh_add_library(visibility SOURCES visibility.cpp inside_solids.cpp DEPS radmesh::core radmesh::scene embree)
