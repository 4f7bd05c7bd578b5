# render: ray-cast images of a lit mesh (wireframe over flat colours, Gouraud) and the PNG writer (libpng).
radmesh_add_library(render
  SOURCES render.cpp png_writer.cpp
  DEPS radmesh::core radmesh::scene radmesh::visibility radmesh::surface)
# Only png_writer.cpp includes png.h; users of render need not see it.
target_link_libraries(radmesh_render PRIVATE PNG::PNG)
