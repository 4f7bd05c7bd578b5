radmesh_add_test(mesh SOURCES radiosity_mesh_test.cpp simplify_test.cpp DEPS radmesh::mesh)
