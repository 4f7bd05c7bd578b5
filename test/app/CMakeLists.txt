# src/app: the settings schema, manifests and the refine pipeline as a library. The lightmap's
# files are read back with the libraries' own readers (OpenEXR, libpng, tinygltf).
radmesh_add_test(app SOURCES settings_test.cpp pipeline_test.cpp scene_preparation_test.cpp run_cost_test.cpp
  DEPS radmesh::app OpenEXR::OpenEXR PNG::PNG TinyGLTF::TinyGLTF)
