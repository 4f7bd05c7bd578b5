# Oracle tests: eq. 1/2/15 values and invariants, decisions, shared-edge behaviour (uses formfactor).
radmesh_add_test(oracle SOURCES oracle_test.cpp DEPS radmesh::oracle radmesh::formfactor)
