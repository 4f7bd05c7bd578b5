# render: ray-cast images of a lit mesh (wireframe over flat colours, Gouraud) and writing them as
# PNG (through io, the one module that uses libpng).
radmesh_add_library(render
  SOURCES render.cpp png_writer.cpp
  DEPS radmesh::core radmesh::scene radmesh::visibility radmesh::surface radmesh::io)
