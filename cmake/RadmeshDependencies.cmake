# One place that finds every third-party dependency as an imported target (Debian packages).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # Eigen3::Eigen
find_package(OpenMesh REQUIRED)                      # OpenMeshCore (Debian ships no version file)
find_package(embree 3 REQUIRED)                      # embree
find_package(OpenEXR 3 REQUIRED)                     # OpenEXR::OpenEXR
find_package(CLI11 REQUIRED)                         # CLI11::CLI11
find_package(nlohmann_json 3 REQUIRED)               # nlohmann_json::nlohmann_json
find_package(TBB REQUIRED)                           # TBB::tbb
find_package(TinyGLTF REQUIRED)                      # TinyGLTF::TinyGLTF (Debian: a shared library, no stb needed)
find_package(PNG REQUIRED)                           # PNG::PNG (libpng-dev; io's PNG writer)
find_package(Threads REQUIRED)
if(RADMESH_BUILD_TESTS)
  find_package(GTest REQUIRED)                       # GTest::gtest_main
endif()
if(RADMESH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                   # benchmark::benchmark
endif()
