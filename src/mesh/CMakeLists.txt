radmesh_add_library(mesh SOURCES radiosity_mesh.cpp DEPS radmesh::core radmesh::scene radmesh::surface OpenMeshCore)
