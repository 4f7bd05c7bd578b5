radmesh_add_test(eval SOURCES reference_test.cpp regions_test.cpp discretisation_test.cpp failure_metrics_test.cpp sky_test.cpp DEPS radmesh::eval radmesh::solver radmesh::scene)
