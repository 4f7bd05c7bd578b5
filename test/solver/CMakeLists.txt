radmesh_add_test(solver SOURCES hierarchical_mc_test.cpp DEPS radmesh::solver)
