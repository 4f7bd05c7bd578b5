# Form factors: kernel, Lambert point-to-polygon, disc estimate, rectangle closed forms.
radmesh_add_library(formfactor SOURCES formfactor.cpp DEPS radmesh::core)
