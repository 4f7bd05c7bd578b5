radmesh_add_library(mesh SOURCES radiosity_mesh.cpp DEPS radmesh::scene radmesh::surface OpenMeshCore)
