# src/app: the settings schema, manifests and the refine pipeline as a library.
radmesh_add_test(app SOURCES settings_test.cpp pipeline_test.cpp DEPS radmesh::app)
