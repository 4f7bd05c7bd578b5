# Scene module: OBJ/MTL reading into planar patches and materials.
radmesh_add_library(scene SOURCES scene.cpp obj_reader.cpp DEPS radmesh::core)
