# radmesh — hierarchical radiosity meshing with pluggable refinement oracles.
cmake_minimum_required(VERSION 3.25)
project(radmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RADMESH_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(RADMESH_BUILD_BENCHMARKS "Build the Google Benchmark suite under test/bench" ON)
option(RADMESH_BUILD_TOOLS "Build the radmesh command line (tools/)" ON)
option(RADMESH_BUILD_E2E_TESTS "Build the end-to-end tests (test/cli, test/compare, test/catalogue: the executable on whole scenes; ctest label e2e)" ON)
option(RADMESH_BUILD_FUZZERS "Build the libFuzzer targets under test/fuzz (needs clang; see the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RadmeshDependencies)
include(RadmeshHelpers)

# Where the built-in scenes live; the command line also looks next to the executable.
set(RADMESH_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# The modules, in dependency order (docs/layout.md): src/<module> is the library
# radmesh::<module>, test/<module> its tests. One list, so src/ and test/ cannot drift apart;
# add_subdirectory fails on a missing folder, so a misnamed module is a configure error.
set(RADMESH_MODULES core scene formfactor oracle surface mesh visibility solver display io eval lightmap render app)

add_subdirectory(src)
if(RADMESH_BUILD_TOOLS)
  add_subdirectory(tools)
elseif(RADMESH_BUILD_TESTS AND RADMESH_BUILD_E2E_TESTS)
  message(FATAL_ERROR "RADMESH_BUILD_E2E_TESTS needs RADMESH_BUILD_TOOLS: the end-to-end tests run the radmesh executable")
endif()

if(RADMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(RADMESH_BUILD_FUZZERS)
  add_subdirectory(test/fuzz)
endif()
