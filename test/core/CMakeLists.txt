# core: thread counts, usage errors and cancellation; atomic files (commit, failures leave the old file and no debris).
radmesh_add_test(core SOURCES core_test.cpp atomic_file_test.cpp DEPS radmesh::core)
