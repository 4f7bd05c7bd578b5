# src/display: the display pass after the solve: the point gather at the mesh vertices
# (vertex_gather), the display refinement that splits where the shown surface is wrong
# (display_refine), and the least-squares vertex fit (vertex_fit).
radmesh_add_library(display SOURCES vertex_gather.cpp vertex_fit.cpp display_refine.cpp
  DEPS radmesh::core radmesh::mesh radmesh::surface radmesh::visibility radmesh::formfactor radmesh::solver TBB::tbb)
