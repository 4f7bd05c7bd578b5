# Scene module: OBJ/MTL reading into planar patches and materials.
radmesh_add_library(scene SOURCES scene.cpp obj_reader.cpp obj_lexer.cpp mtl_reader.cpp polygon_triangulation.cpp vertex_sharing.cpp DEPS radmesh::core)
