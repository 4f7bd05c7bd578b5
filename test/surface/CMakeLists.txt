# surface tests: sRGB/exposure, triangulation (crack-free, area-preserving), the polygon fan, aspect ratios.
radmesh_add_test(surface
  SOURCES display_test.cpp triangulate_test.cpp polygon_fan_test.cpp conformity_test.cpp mesh_quality_test.cpp
  DEPS radmesh::surface)
