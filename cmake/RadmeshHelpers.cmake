# Helpers: one static library per module with a namespaced alias, one test binary per module.

# Warnings for our own code only; never applied to dependencies.
function(radmesh_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
endfunction()

# radmesh_add_library(NAME SOURCES a.cpp ... DEPS target ...)
# Creates radmesh_NAME with alias radmesh::NAME; include paths are rooted at src/,
# so code includes "core/rgb.h", "scene/scene.h", ...
function(radmesh_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(radmesh_${name} STATIC ${ARG_SOURCES})
  add_library(radmesh::${name} ALIAS radmesh_${name})
  target_include_directories(radmesh_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(radmesh_${name} PUBLIC ${ARG_DEPS})
  target_compile_features(radmesh_${name} PUBLIC cxx_std_20)
  radmesh_set_warnings(radmesh_${name})
endfunction()

# radmesh_add_test(NAME SOURCES a_test.cpp ... DEPS target ... [LABELS label ...] [ONE_PROCESS])
# LABELS become every discovered test's CTest labels: "e2e" marks the tests that run the
# radmesh executable end to end (test/cli, test/compare, test/catalogue), which the test command
# runs once, in Release (their executables are what the target e2e_tests builds); the sanitizer
# run takes the unit tests. ONE_PROCESS registers the whole executable as one CTest test (named
# NAME) instead of one per discovered test: for a suite whose SetUpTestSuite fixture (e.g. a
# path-traced reference) costs more than its tests, which would otherwise compute it once per
# test, as CTest runs each discovered test in a process of its own.
function(radmesh_add_test name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE "${PROJECT_SOURCE_DIR}/test")  # support/*.h
  target_compile_definitions(test_${name} PRIVATE
    RADMESH_DATA_DIR="${RADMESH_DATA_DIR}" RADMESH_TEST_DIR="${PROJECT_SOURCE_DIR}/test")
  radmesh_set_warnings(test_${name})
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND test_${name})
    if(ARG_LABELS)
      set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
    endif()
  elseif(ARG_LABELS)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60)
  endif()
  if("e2e" IN_LIST ARG_LABELS)
    add_dependencies(e2e_tests test_${name})
  endif()
endfunction()
