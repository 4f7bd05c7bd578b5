# libFuzzer targets (RADMESH_BUILD_FUZZERS, the "fuzz" preset): clang only. Libraries get
# -fsanitize=fuzzer-no-link from the preset's flags; the targets link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RADMESH_BUILD_FUZZERS needs clang (cmake --preset fuzz); got ${CMAKE_CXX_COMPILER_ID}")
endif()

add_executable(fuzz_obj_reader obj_reader_fuzzer.cpp)
target_link_libraries(fuzz_obj_reader PRIVATE radmesh::scene)
target_compile_options(fuzz_obj_reader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_obj_reader PRIVATE -fsanitize=fuzzer)
radmesh_set_warnings(fuzz_obj_reader)

# The manifest parser and the settings schema it checks against (src/app).
add_executable(fuzz_manifest manifest_fuzzer.cpp)
target_link_libraries(fuzz_manifest PRIVATE radmesh::app)
target_compile_options(fuzz_manifest PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_manifest PRIVATE -fsanitize=fuzzer)
radmesh_set_warnings(fuzz_manifest)

# The glTF 2.0 path through Assimp (readScene on a .gltf/.glb written to a scratch directory).
add_executable(fuzz_gltf_reader gltf_reader_fuzzer.cpp)
target_link_libraries(fuzz_gltf_reader PRIVATE radmesh::scene)
target_compile_options(fuzz_gltf_reader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_gltf_reader PRIVATE -fsanitize=fuzzer)
radmesh_set_warnings(fuzz_gltf_reader)

# `cmake --build --preset fuzz --target fuzzers` builds only what the fuzzers need.
add_custom_target(fuzzers DEPENDS fuzz_obj_reader fuzz_manifest fuzz_gltf_reader)
