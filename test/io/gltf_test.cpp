// Tests of writeGlb: files are read back by tinygltf's loader (independent of the writer's
// model building) and the GLB container is checked byte by byte against the glTF 2.0 spec.
#include "io/gltf_writer.h"
#include "io/png_writer.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_dir.h"

namespace radmesh {
namespace {

using test::readFile;
using test::ScratchDirectory;

// A float holds a value in [0, 1] to within half an ulp, at most 2^-24 (ulp of [0.5, 1) is
// 2^-24, half of it 2^-25); the writer computes in double and rounds once, so |float − exact|
// <= 2^-25 < 6e-8. Normals are normalised in double, then each component rounded the same way.
constexpr double kFloatTolerance = 6e-8;

// Two surfaces: a unit square at z = 1 facing +z (two triangles sharing an edge), and a
// triangle in the plane x = 2 facing +x with its own three vertices. Radiosities cover the
// clamps: display value exposure·B/π above 1, below 0, NaN, and ordinary values in between.
ExportMesh twoSurfaces() {
  ExportMesh m;
  m.positions = {Vec3(0, 0, 1),     Vec3(1, 0, 1),     Vec3(1, 1, 1),    Vec3(0, 1, 1),
                 Vec3(2, 0.1, 0.2), Vec3(2, 0.9, 0.2), Vec3(2, 0.5, 0.8)};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.vertexRadiosity = {Rgb(0.2, 0.4, 0.6), Rgb(1.0, 0.5, 0.25), Rgb(10, 0.01, 0), Rgb(-1, nan, 0.3),
                       Rgb(0.7, 0.7, 0.7), Rgb(0.1, 0.2, 0.3),  Rgb(2, 1, 0.5)};
  m.faceVertices = {0, 1, 2, 0, 2, 3, 4, 5, 6};
  m.faceStart = {0, 3, 6, 9};
  m.faceRadiosity = {Rgb(0.5, 0.5, 0.5), Rgb(0.4, 0.4, 0.4), Rgb(0.3, 0.3, 0.3)};
  return m;
}

// Expected COLOR_0, computed here from the definition: linear exposure·B/π clamped to [0, 1]
// (no sRGB curve: glTF vertex colours are linear), NaN as 0.
double expectedLinear(double radiosity, double exposure) {
  const double v = exposure * radiosity / std::numbers::pi;
  if (std::isnan(v) || v < 0) return 0;
  return v > 1 ? 1 : v;
}

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  if (at + 4 > bytes.size()) throw std::runtime_error("read past the end of the file");
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(bytes[at + i])} << (8 * i);
  return v;
}

tinygltf::Model load(const std::filesystem::path& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromFile(&model, &err, &warn, path.string());
  EXPECT_TRUE(ok) << err;
  EXPECT_EQ(warn, "");
  if (!ok) throw std::runtime_error("tinygltf failed: " + err);
  return model;
}

// Reads accessor `index` as doubles (floats or uint32), honouring the buffer view's offset and
// stride; bytes decoded little-endian by hand.
std::vector<double> values(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& a = model.accessors.at(static_cast<std::size_t>(index));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const std::vector<unsigned char>& data = model.buffers.at(static_cast<std::size_t>(view.buffer)).data;
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const int stride = a.ByteStride(view);
  EXPECT_GT(stride, 0);
  std::vector<double> out;
  for (std::size_t i = 0; i < a.count; ++i) {
    for (int c = 0; c < components; ++c) {
      const std::size_t at = view.byteOffset + a.byteOffset + i * static_cast<std::size_t>(stride) + 4 * c;
      if (at + 4 > view.byteOffset + view.byteLength || at + 4 > data.size()) throw std::runtime_error("accessor overruns");
      std::uint32_t bits = 0;
      for (int b = 0; b < 4; ++b) bits |= std::uint32_t{data[at + b]} << (8 * b);
      if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        float f;
        std::memcpy(&f, &bits, 4);
        out.push_back(f);
      } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        out.push_back(bits);
      } else {
        throw std::runtime_error("unexpected component type");
      }
    }
  }
  return out;
}

const tinygltf::Accessor& attribute(const tinygltf::Model& model, const std::string& name) {
  const auto& attributes = model.meshes.at(0).primitives.at(0).attributes;
  const auto it = attributes.find(name);
  if (it == attributes.end()) throw std::runtime_error("no attribute " + name);
  return model.accessors.at(static_cast<std::size_t>(it->second));
}
int attributeIndex(const tinygltf::Model& model, const std::string& name) {
  return model.meshes.at(0).primitives.at(0).attributes.at(name);
}

TEST(Glb, TinygltfReadsBackStructurePositionsLinearColoursNormalsAndIndices) {
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  const ExportMesh mesh = twoSurfaces();
  const DisplayMapping display{2.5, ToneCurve::Clip};
  writeGlb(path, mesh, display);
  const tinygltf::Model model = load(path);

  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.defaultScene, 0);
  ASSERT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].mesh, 0);
  EXPECT_EQ(model.scenes[0].nodes, std::vector<int>{0});
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  const tinygltf::Primitive& primitive = model.meshes[0].primitives[0];
  EXPECT_EQ(primitive.mode, TINYGLTF_MODE_TRIANGLES);
  EXPECT_EQ(primitive.attributes.size(), 3u);  // POSITION, NORMAL, COLOR_0; no TEXCOORD_1
  EXPECT_EQ(primitive.attributes.count("TEXCOORD_1"), 0u);

  for (const char* name : {"POSITION", "NORMAL", "COLOR_0"}) {
    SCOPED_TRACE(name);
    const tinygltf::Accessor& a = attribute(model, name);
    EXPECT_EQ(a.count, mesh.positions.size());
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC3);
    EXPECT_FALSE(a.normalized);
    EXPECT_EQ(model.bufferViews.at(static_cast<std::size_t>(a.bufferView)).target, TINYGLTF_TARGET_ARRAY_BUFFER);
  }

  // Positions are exactly the float roundings of the input; min/max exactly those floats'.
  const std::vector<double> p = values(model, attributeIndex(model, "POSITION"));
  ASSERT_EQ(p.size(), 3 * mesh.positions.size());
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int i = 0; i < 3; ++i) {
      const double expected = static_cast<float>(mesh.positions[v][i]);
      EXPECT_EQ(p[3 * v + i], expected) << "vertex " << v << " component " << i;
      lo[i] = std::min(lo[i], expected);
      hi[i] = std::max(hi[i], expected);
    }
  }
  const tinygltf::Accessor& position = attribute(model, "POSITION");
  EXPECT_EQ(position.minValues, lo);
  EXPECT_EQ(position.maxValues, hi);
  EXPECT_EQ(lo, (std::vector<double>{0, 0, 0.2f}));
  EXPECT_EQ(hi, (std::vector<double>{2, 1, 1}));

  const std::vector<double> c = values(model, attributeIndex(model, "COLOR_0"));
  ASSERT_EQ(c.size(), 3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Rgb& b = mesh.vertexRadiosity[v];
    EXPECT_NEAR(c[3 * v + 0], expectedLinear(b.r, display.exposure), kFloatTolerance) << "vertex " << v;
    EXPECT_NEAR(c[3 * v + 1], expectedLinear(b.g, display.exposure), kFloatTolerance) << "vertex " << v;
    EXPECT_NEAR(c[3 * v + 2], expectedLinear(b.b, display.exposure), kFloatTolerance) << "vertex " << v;
  }
  // Linear, not sRGB: B = 0.2 at exposure 2.5 is 0.159; its sRGB encoding would be 0.44.
  EXPECT_NEAR(c[0], 0.5 / std::numbers::pi, kFloatTolerance);
  EXPECT_EQ(c[6], 1.0);   // 2.5·10/π clamps to 1
  EXPECT_EQ(c[9], 0.0);   // negative
  EXPECT_EQ(c[10], 0.0);  // NaN

  // Normals: +z on the square (all four vertices), +x on the triangle in x = 2.
  const std::vector<double> n = values(model, attributeIndex(model, "NORMAL"));
  ASSERT_EQ(n.size(), 3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 expected = v < 4 ? Vec3::UnitZ() : Vec3::UnitX();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(n[3 * v + i], expected[i], kFloatTolerance) << "vertex " << v;
  }

  ASSERT_GE(primitive.indices, 0);
  const tinygltf::Accessor& indices = model.accessors.at(static_cast<std::size_t>(primitive.indices));
  EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  EXPECT_EQ(indices.type, TINYGLTF_TYPE_SCALAR);
  EXPECT_EQ(indices.count, mesh.faceVertices.size());
  EXPECT_EQ(model.bufferViews.at(static_cast<std::size_t>(indices.bufferView)).target, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  const std::vector<double> idx = values(model, primitive.indices);
  EXPECT_EQ(idx, std::vector<double>(mesh.faceVertices.begin(), mesh.faceVertices.end()));

  // Unlit-friendly material.
  ASSERT_EQ(model.materials.size(), 1u);
  EXPECT_EQ(primitive.material, 0);
  const tinygltf::Material& material = model.materials[0];
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(material.pbrMetallicRoughness.metallicFactor, 0.0);
  EXPECT_EQ(material.extensions.count("KHR_materials_unlit"), 1u);
  EXPECT_EQ(model.extensionsUsed, std::vector<std::string>{"KHR_materials_unlit"});
  EXPECT_TRUE(model.extensionsRequired.empty());
}

TEST(Glb, ColoursGoThroughTheToneCurveAndExtrasRecordIt) {
  // The default shoulder: COLOR_0 is display.toLinear(B), no longer a clamp. Vertex 2 has
  // B = (10, 0.01, 0) at exposure 2.5: display red 7.96, which clip makes 1 and the shoulder
  // keeps below 1 (its luminance 1.69 → 0.85, then desaturated toward it).
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  const ExportMesh mesh = twoSurfaces();
  const DisplayMapping display{2.5, ToneCurve::Shoulder};
  writeGlb(path, mesh, display);
  const tinygltf::Model model = load(path);
  const std::vector<double> c = values(model, attributeIndex(model, "COLOR_0"));
  ASSERT_EQ(c.size(), 3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const auto expected = display.toLinear(mesh.vertexRadiosity[v]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[3 * v + i], expected[i], kFloatTolerance) << "vertex " << v;
  }
  EXPECT_LT(c[6], 1.0);
  EXPECT_GT(c[6], 0.5);
  // asset.extras.radmesh_display: {"exposure": 2.5, "tonemap": "shoulder", ...}.
  ASSERT_TRUE(model.asset.extras.IsObject());
  const tinygltf::Value& info = model.asset.extras.Get("radmesh_display");
  ASSERT_TRUE(info.IsObject());
  EXPECT_EQ(info.Get("tonemap").Get<std::string>(), "shoulder");
  EXPECT_EQ(info.Get("exposure").GetNumberAsDouble(), 2.5);

  writeGlb(path, mesh, DisplayMapping{2.5, ToneCurve::Clip});
  EXPECT_EQ(load(path).asset.extras.Get("radmesh_display").Get("tonemap").Get<std::string>(), "clip");
}

TEST(Glb, PositionsAreScaledWithTheirBoundsAndTheUnitIsRecorded) {
  // A scene in mm written in metres: every POSITION float (and min/max, which validators compare
  // with the data exactly) is the float of the scaled double.
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  const ExportMesh mesh = twoSurfaces();
  writeGlb(path, mesh, DisplayMapping{1}, MeshFileOptions{0.001, "m"});
  const tinygltf::Model model = load(path);
  const std::vector<double> p = values(model, attributeIndex(model, "POSITION"));
  std::vector<double> hi(3, -1e300);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int i = 0; i < 3; ++i) {
      const double expected = static_cast<float>(mesh.positions[v][i] * 0.001);
      EXPECT_EQ(p[3 * v + i], expected);
      hi[i] = std::max(hi[i], expected);
    }
  EXPECT_EQ(attribute(model, "POSITION").maxValues, hi);
  EXPECT_EQ(model.asset.extras.Get("radmesh_units").Get<std::string>(), "m");
  // Normals do not scale.
  const std::vector<double> n = values(model, attributeIndex(model, "NORMAL"));
  EXPECT_NEAR(n[2], 1.0, kFloatTolerance);
}

TEST(Glb, ALightmapPngBecomesTheUnlitMaterialsTextureOnTexcoord1) {
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  ExportMesh mesh = twoSurfaces();
  mesh.lightmapUv = {Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 0.5), Vec2(0, 0.5), Vec2(0.6, 0.1), Vec2(0.9, 0.1), Vec2(0.75, 0.4)};
  // 3 × 1 pixels: 9 bytes of PNG data, so the embedded file is not a multiple of 4 long and the
  // chunk needs its padding.
  const std::vector<std::uint8_t> rgb{255, 0, 0, 0, 255, 0, 0, 0, 255};
  const std::vector<unsigned char> png = encodePng(3, 1, rgb);
  writeGlb(path, mesh, DisplayMapping{1}, {}, png);
  const tinygltf::Model model = load(path);
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.images[0].mimeType, "image/png");
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(model.images[0].bufferView));
  EXPECT_EQ(view.byteLength, png.size());
  EXPECT_EQ(view.target, 0) << "an image view has no vertex/index target";
  const auto& bin = model.buffers.at(0).data;
  EXPECT_TRUE(std::equal(png.begin(), png.end(), bin.begin() + static_cast<std::ptrdiff_t>(view.byteOffset)));
  EXPECT_EQ(bin.size() % 4, 0u);
  // tinygltf decoded it: the same three pixels.
  EXPECT_EQ(model.images[0].width, 3);
  ASSERT_EQ(model.textures.size(), 1u);
  ASSERT_EQ(model.samplers.size(), 1u);
  EXPECT_EQ(model.samplers[0].minFilter, TINYGLTF_TEXTURE_FILTER_LINEAR) << "no mipmaps: gutters cover one level only";
  EXPECT_EQ(model.samplers[0].wrapS, TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE);
  const tinygltf::Material& material = model.materials.at(0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.index, 0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.texCoord, 1);
  EXPECT_EQ(material.extensions.count("KHR_materials_unlit"), 1u);
  const auto& attributes = model.meshes[0].primitives[0].attributes;
  EXPECT_EQ(attributes.count("COLOR_0"), 0u) << "the base colour is the texture alone";
  EXPECT_EQ(attributes.count("TEXCOORD_1"), 1u);

  // A texture needs UVs, and must be a PNG; nothing is written otherwise.
  EXPECT_THROW(writeGlb(dir.path() / "a.glb", twoSurfaces(), DisplayMapping{1}, {}, png), std::runtime_error);
  const std::vector<unsigned char> notPng{'G', 'I', 'F', '8', '9', 'a', 0, 0, 0};
  EXPECT_THROW(writeGlb(dir.path() / "b.glb", mesh, DisplayMapping{1}, {}, notPng), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.glb") || std::filesystem::exists(dir.path() / "b.glb"));
}

TEST(Glb, ContainerIsAValidGlbWithJsonThenBinChunksFourByteAligned) {
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  ExportMesh mesh = twoSurfaces();
  mesh.lightmapUv = {Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 0.5), Vec2(0, 0.5), Vec2(0.6, 0.1), Vec2(0.9, 0.1), Vec2(0.75, 0.4)};
  writeGlb(path, mesh, DisplayMapping{1});
  const std::string bytes = readFile(path);

  // glTF 2.0 spec, "Binary glTF layout": 12-byte header, then chunks of (length, type, data).
  ASSERT_GE(bytes.size(), 28u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(le32(bytes, 4), 2u);
  EXPECT_EQ(le32(bytes, 8), bytes.size());
  EXPECT_EQ(bytes.size() % 4, 0u);

  const std::uint32_t jsonLength = le32(bytes, 12);
  EXPECT_EQ(le32(bytes, 16), 0x4E4F534Au);  // "JSON"
  EXPECT_EQ(jsonLength % 4, 0u);
  ASSERT_LE(20u + jsonLength + 8u, bytes.size());
  // Padding of the JSON chunk must be spaces, which a JSON parser skips.
  const nlohmann::json json = nlohmann::json::parse(bytes.substr(20, jsonLength));
  EXPECT_EQ(json.at("asset").at("version"), "2.0");
  EXPECT_EQ(json.at("extensionsUsed"), nlohmann::json::array({"KHR_materials_unlit"}));
  EXPECT_TRUE(json.at("materials").at(0).at("extensions").at("KHR_materials_unlit").is_object());
  EXPECT_TRUE(json.at("materials").at(0).at("extensions").at("KHR_materials_unlit").empty());
  EXPECT_FALSE(json.at("materials").at(0).contains("emissiveFactor"));  // default, not []
  ASSERT_EQ(json.at("buffers").size(), 1u);
  EXPECT_FALSE(json.at("buffers").at(0).contains("uri"));  // the GLB-stored buffer has no uri

  const std::size_t binHeader = 20 + jsonLength;
  const std::uint32_t binLength = le32(bytes, binHeader);
  EXPECT_EQ(le32(bytes, binHeader + 4), 0x004E4942u);  // "BIN\0"
  EXPECT_EQ(binLength % 4, 0u);
  EXPECT_EQ(binHeader + 8 + binLength, bytes.size());  // BIN is the last chunk
  // The buffer may be up to 3 bytes shorter than its padded chunk; here every value is 4 bytes.
  const std::uint64_t byteLength = json.at("buffers").at(0).at("byteLength");
  EXPECT_EQ(byteLength, binLength);
  // 7 vertices × (3 + 3 + 3 + 2 + 2) floats + 9 indices, 4 bytes each.
  EXPECT_EQ(byteLength, 4u * (7 * 13 + 9));
  for (const auto& view : json.at("bufferViews")) {
    EXPECT_EQ(view.value("byteOffset", 0u) % 4, 0u);
    EXPECT_LE(view.value("byteOffset", 0u) + view.at("byteLength").get<std::uint64_t>(), byteLength);
  }
}

TEST(Glb, LightmapUvsBecomeTexcoord1AndTexcoord0AndRoundTrip) {
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  ExportMesh mesh = twoSurfaces();
  mesh.lightmapUv = {Vec2(0.01, 0.02), Vec2(0.49, 0.02), Vec2(0.49, 0.48),   Vec2(0.01, 0.48),
                     Vec2(0.6, 0.1),   Vec2(0.9, 0.1),   Vec2(0.75, 1.0 / 3)};
  writeGlb(path, mesh, DisplayMapping{1});
  const tinygltf::Model model = load(path);
  // glTF needs TEXCOORD_0 before TEXCOORD_1; it carries the same UVs.
  EXPECT_EQ(model.meshes[0].primitives[0].attributes.size(), 5u);
  for (const char* name : {"TEXCOORD_0", "TEXCOORD_1"}) {
    SCOPED_TRACE(name);
    const tinygltf::Accessor& a = attribute(model, name);
    EXPECT_EQ(a.count, mesh.positions.size());
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC2);
    const std::vector<double> got = values(model, attributeIndex(model, name));
    ASSERT_EQ(got.size(), 2 * mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      EXPECT_EQ(got[2 * v], static_cast<float>(mesh.lightmapUv[v].x())) << "vertex " << v;
      EXPECT_EQ(got[2 * v + 1], static_cast<float>(mesh.lightmapUv[v].y())) << "vertex " << v;
    }
  }
}

TEST(Glb, APolygonFaceThrowsAndLeavesNoFile) {
  ScratchDirectory dir;
  ExportMesh mesh = twoSurfaces();
  // Replace the square's two triangles by one quad.
  mesh.faceVertices = {0, 1, 2, 3, 4, 5, 6};
  mesh.faceStart = {0, 4, 7};
  mesh.faceRadiosity = {Rgb(0.5, 0.5, 0.5), Rgb(0.3, 0.3, 0.3)};
  try {
    writeGlb(dir.path() / "m.glb", mesh, DisplayMapping{1});
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 has 4 vertices"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.glb"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Glb, LightmapUvCountMismatchThrowsAndLeavesNoFile) {
  ScratchDirectory dir;
  ExportMesh mesh = twoSurfaces();
  mesh.lightmapUv = {Vec2(0, 0)};
  EXPECT_THROW(writeGlb(dir.path() / "m.glb", mesh, DisplayMapping{1}), std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Glb, AnExistingFileIsReplacedOnlyOnSuccess) {
  ScratchDirectory dir;
  const auto path = dir.path() / "m.glb";
  { std::ofstream(path) << "old"; }
  ExportMesh bad = twoSurfaces();
  bad.vertexRadiosity.pop_back();  // inconsistent: refused before any file is created
  EXPECT_THROW(writeGlb(path, bad, DisplayMapping{1}), std::runtime_error);
  EXPECT_EQ(readFile(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.glb"});
  writeGlb(path, twoSurfaces(), DisplayMapping{1});
  EXPECT_EQ(readFile(path).substr(0, 4), "glTF");
}

}  // namespace
}  // namespace radmesh
