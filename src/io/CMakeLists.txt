# io: file formats only — mesh writers (PLY, OBJ, OBJ + lightmap MTL, glTF binary), EXR and PNG
# images, the PLY reader.
radmesh_add_library(io
  SOURCES ply_writer.cpp ply_reader.cpp obj_writer.cpp gltf_writer.cpp exr_writer.cpp png_writer.cpp
  DEPS radmesh::core radmesh::surface)
# Only gltf_writer.cpp includes tiny_gltf.h; users of io need not see it.
target_link_libraries(radmesh_io PRIVATE TinyGLTF::TinyGLTF)
# Only exr_writer.cpp uses OpenEXR (the one module that includes it).
target_link_libraries(radmesh_io PRIVATE OpenEXR::OpenEXR)
# Only png_writer.cpp uses libpng (lightmap PNGs, the glb's embedded texture, render's images).
target_link_libraries(radmesh_io PRIVATE PNG::PNG)
