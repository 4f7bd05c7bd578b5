# render: ray-cast images of a lit mesh (wireframe over flat colours, Gouraud), the path-traced
# truth from the same camera (through eval's path tracer), image differences, and writing them as
# PNG (through io, the one module that uses libpng).
radmesh_add_library(render
  SOURCES render.cpp reference_image.cpp image_metrics.cpp png_writer.cpp
  DEPS radmesh::core radmesh::scene radmesh::visibility radmesh::surface radmesh::eval radmesh::io)
