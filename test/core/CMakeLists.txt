# core tests: atomic files (commit, failures leave the old file and no debris).
radmesh_add_test(core SOURCES atomic_file_test.cpp DEPS radmesh::core)
