# One static library per module (radmesh::<module>), in the order of RADMESH_MODULES (top-level
# CMakeLists.txt; the dependency chain is documented in docs/layout.md).
foreach(module IN LISTS RADMESH_MODULES)
  add_subdirectory(${module})
endforeach()
