# io tests: sRGB/exposure, atomic files, PLY/OBJ read back by independent parsers, triangulation.
radmesh_add_test(io
  SOURCES display_test.cpp atomic_file_test.cpp writers_test.cpp triangulate_test.cpp
  DEPS radmesh::io)
