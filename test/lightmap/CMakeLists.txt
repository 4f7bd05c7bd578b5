# lightmap tests: layout, bake against closed forms, seams, dilation, UVs; EXR read back by OpenEXR.
radmesh_add_test(lightmap
  SOURCES lightmap_test.cpp
  DEPS radmesh::lightmap radmesh::io radmesh::scene OpenEXR::OpenEXR)
