// End-to-end conformity test: the triangle meshes radmesh writes (.glb, --triangulate PLY/OBJ)
// of both built-in scenes have no T-junction anywhere, across surfaces included.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "triangle_files.h"

namespace {

namespace fs = std::filesystem;
using namespace radmesh::test;

/// Tolerance of the count: 1e-6 of the scene's size, far above float rounding of the stored
/// positions (~6e-8 of a coordinate) and far below the smallest element either scene gets.
constexpr double kRelativeTolerance = 1e-6;

TEST(TJunctionCounter, FindsAVertexInsideAnotherTrianglesEdgeAndNothingInAConformingFan) {
  // Two triangles sharing the edge (0,0,0)-(2,0,0) on one side and split at (1,0,0) on the other.
  Triangles cracked{{{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, -1, 0}, {2, -1, 0}},
                    {{{0, 1, 2}}, {{0, 4, 3}}, {{3, 4, 5}}, {{3, 5, 1}}}};
  std::string example;
  EXPECT_EQ(countTJunctions(cracked, kRelativeTolerance, example), 1u) << example;
  Triangles conforming = cracked;
  conforming.faces[0] = {0, 3, 2};
  conforming.faces.push_back({3, 1, 2});
  EXPECT_EQ(countTJunctions(conforming, kRelativeTolerance, example), 0u) << example;
}

class BuiltinSceneConformity : public ::testing::TestWithParam<const char*> {};

TEST_P(BuiltinSceneConformity, GlbTriangulatedPlyAndObjAndLightmappedGlbHaveNoTJunction) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("radmesh-conformity-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  // The default solver settings, as a user runs them; --rays only bounds the test's run time.
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "-o", "m.glb"}, err), 0) << err;
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "--triangulate", "-o", "t.ply", "-o", "t.obj"}, err),
            0)
      << err;
  std::string example;
  const Triangles glb = readGlbTriangles(dir / "m.glb");
  const Triangles ply = readPlyTriangles(dir / "t.ply");
  const Triangles obj = readObjTriangles(dir / "t.obj");
  ASSERT_GT(glb.faces.size(), 100u);
  EXPECT_EQ(countTJunctions(glb, kRelativeTolerance, example), 0u) << "glb, e.g. " << example;
  EXPECT_EQ(countTJunctions(ply, kRelativeTolerance, example), 0u) << "triangulated PLY, e.g. " << example;
  EXPECT_EQ(countTJunctions(obj, kRelativeTolerance, example), 0u) << "triangulated OBJ, e.g. " << example;
  // The lightmapped glb holds the lightmap's chart-split triangles: conforming as well.
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "--lightmap", "l.exr", "-o", "l.glb"}, err), 0)
      << err;
  EXPECT_EQ(countTJunctions(readGlbTriangles(dir / "l.glb"), kRelativeTolerance, example), 0u)
      << "lightmapped glb, e.g. " << example;
  fs::remove_all(dir);
}

TEST_P(BuiltinSceneConformity, SimplifiedGlbAndPlyHaveNoTJunctionAndDoNotDependOnTheThreads) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("radmesh-conformity-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "-o", "m.glb"}, err), 0) << err;
  for (const char* threads : {"1", "2"}) {
    const std::string t(threads);
    ASSERT_EQ(runRadmesh(dir,
                         {"refine", GetParam(), "-q", "--rays", "20000", "--threads", t, "--simplify", "2", "-o",
                          "s" + t + ".glb", "-o", "s" + t + ".ply"},
                         err),
              0)
        << err;
  }
  std::string example;
  const Triangles full = readGlbTriangles(dir / "m.glb");
  const Triangles glb = readGlbTriangles(dir / "s1.glb");
  const Triangles ply = readPlyTriangles(dir / "s1.ply");
  EXPECT_LT(glb.faces.size(), full.faces.size());
  EXPECT_EQ(ply.faces.size(), glb.faces.size()) << "every output takes the same simplified triangles";
  EXPECT_EQ(countTJunctions(glb, kRelativeTolerance, example), 0u) << "simplified glb, e.g. " << example;
  EXPECT_EQ(countTJunctions(ply, kRelativeTolerance, example), 0u) << "simplified PLY, e.g. " << example;
  EXPECT_EQ(readFile(dir / "s1.glb"), readFile(dir / "s2.glb")) << "1 and 2 threads differ";
  EXPECT_EQ(readFile(dir / "s1.ply"), readFile(dir / "s2.ply")) << "1 and 2 threads differ";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BuiltinSceneConformity, ::testing::Values("cornell-box", "cube-room"), [](const auto& param) {
  std::string n = param.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

}  // namespace
