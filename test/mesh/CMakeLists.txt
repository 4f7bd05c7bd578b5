radmesh_add_test(mesh SOURCES radiosity_mesh_test.cpp DEPS radmesh::mesh)
