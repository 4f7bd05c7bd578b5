# io tests: PLY/OBJ read back by independent parsers, glTF by tinygltf, the PLY reader round trip.
radmesh_add_test(io
  SOURCES writers_test.cpp gltf_test.cpp ply_reader_test.cpp
  DEPS radmesh::io TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
