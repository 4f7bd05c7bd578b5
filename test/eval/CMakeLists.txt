radmesh_add_test(eval SOURCES reference_test.cpp DEPS radmesh::eval radmesh::solver radmesh::scene)
