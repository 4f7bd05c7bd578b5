# src/display: the point gather, the vertex fit, the display refinement and their parallel loop.
radmesh_add_test(display SOURCES vertex_gather_test.cpp vertex_fit_test.cpp parallel_blocks_test.cpp
  DEPS radmesh::display radmesh::scene radmesh::eval)
