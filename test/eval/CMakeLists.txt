radmesh_add_test(eval SOURCES reference_test.cpp surface_means_test.cpp regions_test.cpp discretisation_test.cpp failure_metrics_test.cpp sky_test.cpp DEPS radmesh::eval radmesh::solver radmesh::scene)
# Every oracle in both solvers against one path-traced reference of the empty box (its
# SetUpTestSuite): in one process, so the reference is traced once, not once per case (12 × 9 s
# under the sanitizers).
radmesh_add_test(eval_empty_box SOURCES empty_box_test.cpp DEPS radmesh::eval radmesh::solver radmesh::scene ONE_PROCESS)
