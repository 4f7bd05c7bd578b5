# render tests: a hand-built scene with a known camera, PNG read back by libpng's reader; the
# path-traced truth on the furnace cube; image metrics against closed forms.
radmesh_add_test(render
  SOURCES render_test.cpp reference_image_test.cpp image_metrics_test.cpp
  DEPS radmesh::render radmesh::scene PNG::PNG)
