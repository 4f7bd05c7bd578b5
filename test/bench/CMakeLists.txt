# Google Benchmark suite: one executable over every bench_*.cpp (listed explicitly).
add_executable(radmesh_bench
  bench_visibility.cpp
  bench_solver.cpp
  bench_simplify.cpp
)
target_link_libraries(radmesh_bench PRIVATE
  radmesh::solver radmesh::display radmesh::scene radmesh::visibility radmesh::app radmesh::mesh benchmark::benchmark_main)
target_compile_definitions(radmesh_bench PRIVATE
  RADMESH_DATA_DIR="${RADMESH_DATA_DIR}" RADMESH_TEST_DIR="${PROJECT_SOURCE_DIR}/test")
radmesh_set_warnings(radmesh_bench)
