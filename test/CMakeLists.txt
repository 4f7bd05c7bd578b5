# One test binary per module, beside what it tests (test/<module> mirrors src/<module>, the same
# RADMESH_MODULES list), then the end-to-end tests of the command line.
include(GoogleTest)
foreach(module IN LISTS RADMESH_MODULES)
  add_subdirectory(${module})
endforeach()
if(RADMESH_BUILD_E2E_TESTS)
  # What the end-to-end run needs (tools/bootstrap.sh test builds just this in Release): the
  # executable and the e2e test executables (radmesh_add_test LABELS e2e adds each).
  add_custom_target(e2e_tests)
  add_dependencies(e2e_tests radmesh)
  add_subdirectory(cli)
  add_subdirectory(compare)
  add_subdirectory(catalogue)
endif()
if(RADMESH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
