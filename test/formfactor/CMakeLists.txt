# Form factor tests: closed forms, Lambert against quadrature, kernel Monte Carlo.
radmesh_add_test(formfactor SOURCES formfactor_test.cpp DEPS radmesh::formfactor)
