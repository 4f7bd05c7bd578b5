# surface: the hand-off from the solver's mesh to every output — ExportMesh and its check, the
# one polygon fan (the Gouraud reconstruction), triangulated(), and the display mapping
# (exposure, sRGB) the writers and render share; the faces' aspect ratios (mesh_quality.h).
radmesh_add_library(surface
  SOURCES export_mesh_check.cpp polygon_fan.cpp triangulate.cpp segment_points.cpp conformity.cpp display.cpp mesh_quality.cpp
  DEPS radmesh::core)
