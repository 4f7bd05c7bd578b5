// Tests for the Assimp reader and readScene on tiny glTF and PLY files written into a temp dir.
#include "scene/assimp_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/error.h"
#include "scene/scene_reader.h"

namespace radmesh {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned v = bytes[i] << 16 | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) | (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

/// One glTF mesh: float positions and uint16 indices, an optional material, placed by `node`
/// (the JSON members of the mesh's node, e.g. "\"translation\": [1, 2, 3]"). `extra` is added
/// to the top-level object (materials, cameras, more nodes).
std::string gltf(const std::vector<float>& positions, const std::vector<std::uint16_t>& indices, const std::string& node,
                 const std::string& primitiveExtra = "", const std::string& extra = "", const std::string& moreNodes = "") {
  const std::size_t indexOffset = positions.size() * 4;
  // One allocation of the whole buffer, padded to 4 bytes (buffer views align to 4).
  std::vector<unsigned char> buffer((indexOffset + indices.size() * 2 + 3) / 4 * 4, 0);
  std::memcpy(buffer.data(), positions.data(), indexOffset);
  std::memcpy(buffer.data() + indexOffset, indices.data(), indices.size() * 2);
  // glTF requires min and max on a POSITION accessor.
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], positions[i]);
    hi[i % 3] = std::max(hi[i % 3], positions[i]);
  }
  auto f = [](float v) { return std::isfinite(v) ? std::to_string(v) : std::string("0"); };
  return std::string("{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0") +
         (moreNodes.empty() ? "" : ", 1") + "]}],\n\"nodes\": [{\"mesh\": 0" + (node.empty() ? "" : ", " + node) + "}" +
         (moreNodes.empty() ? "" : ", " + moreNodes) + "],\n\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}, \"indices\": 1" +
         primitiveExtra + "}]}],\n\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"count\": " +
         std::to_string(positions.size() / 3) + ", \"type\": \"VEC3\", \"min\": [" + f(lo[0]) + "," + f(lo[1]) + "," + f(lo[2]) +
         "], \"max\": [" + f(hi[0]) + "," + f(hi[1]) + "," + f(hi[2]) +
         "]},\n {\"bufferView\": 1, \"componentType\": 5123, \"count\": " + std::to_string(indices.size()) +
         ", \"type\": \"SCALAR\"}],\n\"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": " + std::to_string(indexOffset) +
         "}, {\"buffer\": 0, \"byteOffset\": " + std::to_string(indexOffset) + ", \"byteLength\": " + std::to_string(indices.size() * 2) +
         "}],\n\"buffers\": [{\"byteLength\": " + std::to_string(buffer.size()) + ", \"uri\": \"data:application/octet-stream;base64," +
         base64(buffer) + "\"}]" + (extra.empty() ? "" : ",\n" + extra) + "}\n";
}

const std::vector<float> kTrianglePositions = {0, 0, 0, 1, 0, 0, 0, 1, 0};  // counter-clockwise seen from +z
const char* kEmissive =
    "\"materials\": [{\"name\": \"lamp\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [0.2, 0.4, 0.6, 1]},"
    " \"emissiveFactor\": [0.5, 0.25, 1]}]";

class AssimpReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("radmesh-assimp-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string errorOf(const fs::path& p, const SceneLighting& lighting = {}) {
    try {
      readScene(p, lighting);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      return e.what();
    }
    ADD_FAILURE() << p << " was read, an InputError was expected";
    return {};
  }
  fs::path dir_;
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(AssimpReaderTest, AppliesTheNodeTransformAndReadsColoursAsReflectanceAndEmission) {
  const fs::path p =
      write("lamp.gltf", gltf(kTrianglePositions, {0, 1, 2}, "\"translation\": [1, 2, 3], \"scale\": [2, 2, 2]", ", \"material\": 0", kEmissive));
  const Scene s = readScene(p);
  ASSERT_EQ(s.patches.size(), 1u);
  const Patch& t = s.patches[0];
  ASSERT_EQ(t.cornerCount, 3);
  // World = translation + 2 × local, exactly representable. The triangle lies farther from the
  // origin than its size, so the reader moved it near the origin (Scene::origin, as for OBJ).
  EXPECT_EQ(s.origin, Vec3(2, 3, 3));  // its bounding-box centre
  EXPECT_EQ(s.corner(t, 0) + s.origin, Vec3(1, 2, 3));
  EXPECT_EQ(s.corner(t, 1) + s.origin, Vec3(3, 2, 3));
  EXPECT_EQ(s.corner(t, 2) + s.origin, Vec3(1, 4, 3));
  EXPECT_EQ(t.normal, Vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(t.area, 2.0);  // half of 2 × 2
  const Material& m = s.materials[t.material];
  EXPECT_EQ(m.name, "lamp");
  // float → double: the factors are within a float's rounding (6e-8 relative) of the decimals.
  EXPECT_NEAR(m.reflectance.r, 0.2, 1e-7);
  EXPECT_NEAR(m.reflectance.g, 0.4, 1e-7);
  EXPECT_NEAR(m.reflectance.b, 0.6, 1e-7);
  // emissiveFactor is the emitted radiance Le, as MTL Ke: E = π·Le.
  EXPECT_NEAR(m.emission.r, 0.5 * std::numbers::pi, 1e-6);
  EXPECT_NEAR(m.emission.g, 0.25 * std::numbers::pi, 1e-6);
  EXPECT_NEAR(m.emission.b, 1.0 * std::numbers::pi, 1e-6);
  ASSERT_TRUE(s.unit.has_value());
  EXPECT_EQ(s.unit->name, "m");  // glTF is metres
  EXPECT_EQ(s.name, "lamp");
}

// A 2×1 24-bit BMP, one white and one black pixel: its mean linear colour is 0.5 grey.
std::vector<unsigned char> whiteBlackBmp() {
  std::vector<unsigned char> b(14 + 40 + 8, 0);
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<unsigned char>(v >> (8 * k));
  };
  b[0] = 'B';
  b[1] = 'M';
  put32(2, static_cast<std::uint32_t>(b.size()));
  put32(10, 54);  // pixel data offset
  put32(14, 40);  // BITMAPINFOHEADER
  put32(18, 2);   // width
  put32(22, 1);   // height
  b[26] = 1;      // planes
  b[28] = 24;     // bits per pixel
  put32(34, 8);   // image size: one row of 6 bytes padded to 8
  for (int k = 0; k < 3; ++k) b[54 + k] = 255;  // first pixel white (BGR), second black
  return b;
}

TEST_F(AssimpReaderTest, EmbeddedBaseColorTextureMultipliesTheFactorByItsMean) {
  const std::string image = "\"images\": [{\"uri\": \"data:image/bmp;base64," + base64(whiteBlackBmp()) +
                            "\"}], \"textures\": [{\"source\": 0}],\n"
                            "\"materials\": [{\"name\": \"paint\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [0.8, 0.6, 0.4, 1], "
                            "\"baseColorTexture\": {\"index\": 0}}, \"emissiveFactor\": [1, 1, 1]}]";
  const Scene s = readScene(write("textured.gltf", gltf(kTrianglePositions, {0, 1, 2}, "", ", \"material\": 0", image)));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  // ρ = factor × mean(linear(255), linear(0)) = factor × 0.5; float factors within 1e-7.
  EXPECT_NEAR(s.materials[0].reflectance.r, 0.4, 1e-7);
  EXPECT_NEAR(s.materials[0].reflectance.g, 0.3, 1e-7);
  EXPECT_NEAR(s.materials[0].reflectance.b, 0.2, 1e-7);
}

TEST_F(AssimpReaderTest, EmissiveStrengthScalesTheEmissiveFactor) {
  const fs::path p = write("strong.gltf", gltf(kTrianglePositions, {0, 1, 2}, "", ", \"material\": 0",
                                               "\"extensionsUsed\": [\"KHR_materials_emissive_strength\"],\n"
                                               "\"materials\": [{\"name\": \"lamp\", \"emissiveFactor\": [0.5, 0.25, 1], "
                                               "\"extensions\": {\"KHR_materials_emissive_strength\": {\"emissiveStrength\": 4}}}]"));
  const Scene s = readScene(p);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_NEAR(s.materials[0].emission.r, 4 * 0.5 * std::numbers::pi, 1e-6);
  EXPECT_NEAR(s.materials[0].emission.b, 4 * 1.0 * std::numbers::pi, 1e-6);
}

TEST_F(AssimpReaderTest, MirroringTransformKeepsTheNormalOnTheLitSide) {
  // scale x by -1: the corners land at (0,0,0), (-1,0,0), (0,1,0), clockwise seen from +z; the
  // mirrored surface still faces +z, so the reader must reverse the winding.
  const fs::path p = write("mirror.gltf", gltf(kTrianglePositions, {0, 1, 2}, "\"scale\": [-1, 1, 1]", ", \"material\": 0", kEmissive));
  const Scene s = readScene(p);
  ASSERT_EQ(s.patches.size(), 1u);
  EXPECT_EQ(s.patches[0].normal, Vec3(0, 0, 1));
  const Vec3 n = (s.corner(s.patches[0], 1) - s.corner(s.patches[0], 0)).cross(s.corner(s.patches[0], 2) - s.corner(s.patches[0], 0));
  EXPECT_GT(n.z(), 0) << "the corners are counter-clockwise seen from the normal's side";
}

TEST_F(AssimpReaderTest, SharesVerticesWithinAFlatSurfaceButNotAcrossACrease) {
  // A unit square as two triangles with six vertices, as exporters write split vertices.
  const std::vector<float> flat = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0};
  const Scene square = readScene(write("square.gltf", gltf(flat, {0, 1, 2, 3, 4, 5}, "", ", \"material\": 0", kEmissive)));
  ASSERT_EQ(square.patches.size(), 2u);
  EXPECT_EQ(square.positions.size(), 4u);  // the diagonal's two corners are shared
  // Folded along the x axis by 90°: the same edge, two surfaces.
  const std::vector<float> folded = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0};
  const Scene crease = readScene(write("crease.gltf", gltf(folded, {0, 1, 2, 3, 4, 5}, "", ", \"material\": 0", kEmissive)));
  ASSERT_EQ(crease.patches.size(), 2u);
  EXPECT_EQ(crease.positions.size(), 6u);
}

TEST_F(AssimpReaderTest, NoMaterialGetsTheDefaultAndWhiteIsClamped) {
  SceneLighting sky;
  sky.sky = Rgb::grey(1);
  const Scene none = readScene(write("plain.gltf", gltf(kTrianglePositions, {0, 1, 2}, "")), sky);
  ASSERT_EQ(none.materials.size(), 1u);
  EXPECT_EQ(none.materials[0].name, "radmesh-default");
  EXPECT_EQ(none.materials[0].reflectance, Rgb::grey(0.5));
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_TRUE(has(none.warnings[0], "1 mesh(es) have no material")) << none.warnings[0];

  const Scene white = readScene(write("white.gltf", gltf(kTrianglePositions, {0, 1, 2}, "", ", \"material\": 0",
                                                         "\"materials\": [{\"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 1]}}]")),
                                sky);
  ASSERT_EQ(white.materials.size(), 1u);
  EXPECT_EQ(white.materials[0].name, "materials[0]");  // unnamed: named by its index
  EXPECT_EQ(white.materials[0].reflectance, Rgb::grey(0.95));
  ASSERT_EQ(white.warnings.size(), 1u);
  EXPECT_TRUE(has(white.warnings[0], "clamped to 0.95")) << white.warnings[0];
}

TEST_F(AssimpReaderTest, EmissionAndSkyOptionsApplyToItsMaterials) {
  const fs::path p = write("dark.gltf", gltf(kTrianglePositions, {0, 1, 2}, "", ", \"material\": 0",
                                             "\"materials\": [{\"name\": \"panel\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [0.5, 0.5, 0.5, 1]}}]"));
  const std::string unlit = errorOf(p);
  EXPECT_TRUE(has(unlit, "scene has no emitter")) << unlit;
  EXPECT_TRUE(has(unlit, "--emission NAME=R,G,B")) << unlit;
  EXPECT_TRUE(has(unlit, "--sky R,G,B")) << unlit;
  SceneLighting lighting;
  lighting.emission.push_back({"panel", Rgb{1, 2, 3}});
  const Scene s = readScene(p, lighting);
  EXPECT_NEAR(s.materials[0].emission.g, 2 * std::numbers::pi, 1e-12);
  SceneLighting typo;
  typo.emission.push_back({"panle", Rgb{1, 1, 1}});
  EXPECT_TRUE(has(errorOf(p, typo), "the scene's materials are 'panel'"));
}

TEST_F(AssimpReaderTest, CameraFollowsItsNode) {
  const std::string camera = "{\"camera\": 0, \"translation\": [0, 0, 5]}";
  const fs::path p = write("cam.gltf", gltf(kTrianglePositions, {0, 1, 2}, "", ", \"material\": 0",
                                            std::string(kEmissive) + ",\n\"cameras\": [{\"type\": \"perspective\", \"perspective\": "
                                                                     "{\"yfov\": 0.6, \"aspectRatio\": 1.5, \"znear\": 0.1}}]",
                                            camera));
  const Scene s = readScene(p);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].position, Vec3(0, 0, 5));
  EXPECT_EQ(s.cameras[0].direction, Vec3(0, 0, -1));
  EXPECT_EQ(s.cameras[0].up, Vec3(0, 1, 0));
  // yfov 0.6 rad; float rounding of 0.6 and 1.5 (6e-8 relative) stays far below 1e-5 degrees.
  EXPECT_NEAR(s.cameras[0].verticalFovDegrees, 0.6 * 180 / std::numbers::pi, 1e-5);
}

TEST_F(AssimpReaderTest, RefusesBrokenFilesNamingThem) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::string infinite = errorOf(write("inf.gltf", gltf({0, 0, 0, inf, 0, 0, 0, 1, 0}, {0, 1, 2}, "", ", \"material\": 0", kEmissive)));
  EXPECT_TRUE(has(infinite, "non-finite coordinate")) << infinite;
  const std::string range = errorOf(write("range.gltf", gltf(kTrianglePositions, {0, 1, 7}, "", ", \"material\": 0", kEmissive)));
  EXPECT_TRUE(has(range, "range.gltf: ")) << range;
  const std::string bad = errorOf(write("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"scene\": \"zero\"}"));
  EXPECT_TRUE(has(bad, "cannot read it as glTF 2.0")) << bad;
  const std::string truncated = errorOf(write("cut.glb", "glTF\x02"));
  EXPECT_TRUE(has(truncated, "cannot read it as glTF 2.0")) << truncated;
  const std::string missing = errorOf(dir_ / "nothing.glb");
  EXPECT_TRUE(has(missing, "no such file")) << missing;
  const std::string format = errorOf(write("model.stl", "solid x\nendsolid x\n"));
  EXPECT_TRUE(has(format, "unknown scene format '.stl'; radmesh reads Wavefront OBJ (.obj), glTF 2.0 (.gltf, .glb)")) << format;
}

TEST_F(AssimpReaderTest, PlyVertexColoursBecomeTheMeanLinearReflectance) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  SceneLighting sky;
  sky.sky = Rgb::grey(1);
  // Two corners red 255, two black: the mean of the decoded values is (0.5, 0, 0); averaging the
  // sRGB codes first (127.5) would give 0.212 instead.
  const Scene s = readScene(write("quad.ply", header + "0 0 0 255 0 0\n1 0 0 255 0 0\n1 1 0 0 0 0\n0 1 0 0 0 0\n4 0 1 2 3\n"), sky);
  ASSERT_EQ(s.patches.size(), 2u);  // the quad, triangulated
  EXPECT_EQ(s.positions.size(), 4u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "vertex-colours");
  EXPECT_DOUBLE_EQ(s.materials[0].reflectance.r, 0.5);
  EXPECT_EQ(s.materials[0].reflectance.g, 0);
  EXPECT_FALSE(s.unit.has_value());  // PLY does not say
  const std::string points = errorOf(write("points.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                                         "property float z\nend_header\n0 0 0\n1 0 0\n"),
                                     sky);
  EXPECT_TRUE(has(points, "scene has no faces")) << points;
}

}  // namespace
}  // namespace radmesh
