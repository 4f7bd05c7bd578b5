radmesh_add_library(mesh SOURCES radiosity_mesh.cpp simplify.cpp DEPS radmesh::core radmesh::scene radmesh::surface OpenMeshCore OpenMeshTools)
