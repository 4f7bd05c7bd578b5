# Scene module: OBJ/MTL reading (own reader) and glTF/FBX/COLLADA/3DS/PLY reading (Assimp) into planar
# patches and materials.
# stb_image (Debian libstb-dev: a shared libstb and /usr/include/stb) reads map_Kd textures.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
add_library(radmesh_stb INTERFACE IMPORTED)
target_include_directories(radmesh_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(radmesh_stb INTERFACE ${STB_LIBRARY})
radmesh_add_library(scene SOURCES scene.cpp obj_reader.cpp obj_lexer.cpp mtl_reader.cpp polygon_triangulation.cpp vertex_sharing.cpp
  texture_mean.cpp lighting.cpp contact_cuts.cpp assimp_reader.cpp gltf_index_check.cpp scene_reader.cpp DEPS radmesh::core)
# Assimp (Debian libassimp-dev, CMake package assimp-5.2) reads every scene format but OBJ.
find_package(assimp REQUIRED CONFIG)
target_link_libraries(radmesh_scene PRIVATE radmesh_stb assimp::assimp nlohmann_json::nlohmann_json)
