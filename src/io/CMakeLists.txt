# io: display mapping, atomic files, mesh writers (PLY, OBJ) and triangulation for export.
radmesh_add_library(io
  SOURCES display.cpp atomic_file.cpp export_mesh_check.cpp ply_writer.cpp obj_writer.cpp triangulate.cpp
  DEPS radmesh::core)
