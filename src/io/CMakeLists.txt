# io: display mapping, atomic files, mesh writers (PLY, OBJ, OBJ + lightmap MTL, glTF binary), EXR images, triangulation, the PLY reader (render).
radmesh_add_library(io
  SOURCES display.cpp atomic_file.cpp export_mesh_check.cpp ply_writer.cpp ply_reader.cpp obj_writer.cpp triangulate.cpp gltf_writer.cpp
  exr_writer.cpp
  DEPS radmesh::core)
# Only gltf_writer.cpp includes tiny_gltf.h; users of io need not see it.
target_link_libraries(radmesh_io PRIVATE TinyGLTF::TinyGLTF)
# Only exr_writer.cpp uses OpenEXR (the one module that includes it).
target_link_libraries(radmesh_io PRIVATE OpenEXR::OpenEXR)
