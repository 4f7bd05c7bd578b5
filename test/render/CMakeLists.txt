# render tests: a hand-built scene with a known camera, PNG read back by libpng's reader, PLY reader round trip.
radmesh_add_test(render
  SOURCES render_test.cpp ply_reader_test.cpp
  DEPS radmesh::render radmesh::io PNG::PNG)
