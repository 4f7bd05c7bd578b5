# One test binary per module, beside what it tests (test/<module> mirrors src/<module>, the same
# RADMESH_MODULES list), then the end-to-end tests of the command line.
include(GoogleTest)
foreach(module IN LISTS RADMESH_MODULES)
  add_subdirectory(${module})
endforeach()
if(RADMESH_BUILD_E2E_TESTS)
  add_subdirectory(cli)
  add_subdirectory(compare)
  add_subdirectory(catalogue)
endif()
if(RADMESH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
