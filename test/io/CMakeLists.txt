# io tests: sRGB/exposure, atomic files, PLY/OBJ read back by independent parsers, glTF by tinygltf, triangulation.
radmesh_add_test(io
  SOURCES display_test.cpp atomic_file_test.cpp writers_test.cpp triangulate_test.cpp gltf_test.cpp
  DEPS radmesh::io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
