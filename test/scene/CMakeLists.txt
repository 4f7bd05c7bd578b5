radmesh_add_test(scene SOURCES obj_reader_test.cpp builtin_scenes_test.cpp assimp_reader_test.cpp gltf_index_check_test.cpp contact_cuts_test.cpp
  DEPS radmesh::scene nlohmann_json::nlohmann_json)
