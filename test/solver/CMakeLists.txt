radmesh_add_test(solver SOURCES hierarchical_mc_test.cpp gathering_test.cpp face_budget_test.cpp element_budget_test.cpp options_test.cpp sky_test.cpp DEPS radmesh::solver)
