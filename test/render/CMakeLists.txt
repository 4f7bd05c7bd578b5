# render tests: a hand-built scene with a known camera, PNG read back by libpng's reader.
radmesh_add_test(render
  SOURCES render_test.cpp
  DEPS radmesh::render PNG::PNG)
