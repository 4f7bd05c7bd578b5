# Visibility tests: hand-built scenes with known hits, leaks and occlusions.
radmesh_add_test(visibility SOURCES visibility_test.cpp DEPS radmesh::visibility Threads::Threads)
