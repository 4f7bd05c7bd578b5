// glTF 2.0 binary writer: the mesh goes into one little-endian buffer, tinygltf (Debian's shared
// libtinygltf) serialises the JSON and the GLB container into an atomic file.
#include "io/gltf_writer.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "surface/export_mesh_check.h"

namespace radmesh {
namespace {

// The GLB header's total length is a uint32 and holds the 12-byte header, the JSON chunk (a
// few KiB for this fixed layout) and the BIN chunk; 64 KiB of headroom covers the JSON.
constexpr std::uint64_t kMaxBinaryBytes = std::numeric_limits<std::uint32_t>::max() - (std::uint64_t{1} << 16);

// Appends 4-byte values little-endian (glTF buffers are little-endian whatever the host).
class Bytes {
 public:
  explicit Bytes(std::size_t reserve) { data_.reserve(reserve); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void u32(std::uint32_t v) {
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    data_.insert(data_.end(), b, b + 4);
  }
  /// Raw bytes, then zeros up to the next multiple of 4 so the sections after stay aligned.
  void bytesPadded(std::span<const unsigned char> bytes) {
    data_.insert(data_.end(), bytes.begin(), bytes.end());
    data_.resize((data_.size() + 3) / 4 * 4, 0);
  }
  std::size_t size() const { return data_.size(); }
  std::vector<unsigned char>& data() { return data_; }

 private:
  std::vector<unsigned char> data_;
};

// Adds a tightly packed buffer view over bytes [begin, end) of buffer 0 and an accessor on it;
// returns the accessor's index. Every section is a whole number of 4-byte values, so each view
// starts 4-byte aligned as the spec requires for float and uint32 accessors.
int addAccessor(tinygltf::Model& model, std::size_t begin, std::size_t end, int target, int componentType, int type,
                std::size_t count) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = begin;
  view.byteLength = end - begin;
  view.target = target;
  model.bufferViews.push_back(view);

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size() - 1);
  accessor.byteOffset = 0;
  accessor.componentType = componentType;
  accessor.type = type;
  accessor.count = count;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size() - 1);
}

}  // namespace

void writeGlb(const std::filesystem::path& path, const ExportMesh& triangles, const DisplayMapping& display,
              const MeshFileOptions& options, std::span<const unsigned char> lightmapPng) {
  const std::string context = path.string();
  detail::checkExportMesh(triangles, context, 3);  // glTF TRIANGLES: every face exactly 3 corners
  detail::checkMeshFileOptions(options, context);
  const std::size_t vertices = triangles.positions.size();
  const bool hasUv = !triangles.lightmapUv.empty();
  if (hasUv && triangles.lightmapUv.size() != vertices) {
    throw std::runtime_error(context + ": " + std::to_string(triangles.lightmapUv.size()) + " lightmap UVs for " +
                             std::to_string(vertices) + " vertices");
  }
  const bool hasTexture = !lightmapPng.empty();
  if (hasTexture && !hasUv) throw std::runtime_error(context + ": a lightmap texture needs the lightmap UVs");
  // A PNG starts with these 8 bytes (PNG spec, 5.2); anything else would be an invalid image.
  constexpr unsigned char kPngSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (hasTexture && (lightmapPng.size() < 8 || !std::equal(kPngSignature, kPngSignature + 8, lightmapPng.begin())))
    throw std::runtime_error(context + ": the lightmap texture is not a PNG");
  // POSITION min/max and every consumer's bounding box need finite coordinates.
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!triangles.positions[v].allFinite())
      throw std::runtime_error(context + ": vertex " + std::to_string(v) + " is not finite");
  }
  // With a texture the colour comes from it, so there is no COLOR_0 (see below).
  const std::uint64_t bytesPerVertex = 4 * (3 + 3 + (hasTexture ? 0 : 3) + (hasUv ? 2 + 2 : 0));
  const std::uint64_t binaryBytes =
      bytesPerVertex * vertices + std::uint64_t{4} * triangles.faceVertices.size() + (lightmapPng.size() + 3) / 4 * 4;
  if (binaryBytes > kMaxBinaryBytes) {
    throw std::runtime_error(context + ": " + std::to_string(binaryBytes) +
                             " bytes of mesh data do not fit one glTF binary (at most 4 GiB)");
  }

  // Per-vertex normals: sum of the incident triangles' cross products (twice their area times
  // the unit normal), so degenerate slivers contribute nothing; then normalised.
  std::vector<Vec3> normalSum(vertices, Vec3::Zero());
  for (std::size_t f = 0; f < triangles.faceCount(); ++f) {
    const std::uint32_t* corner = &triangles.faceVertices[triangles.faceStart[f]];
    const Vec3& a = triangles.positions[corner[0]];
    const Vec3 cross = (triangles.positions[corner[1]] - a).cross(triangles.positions[corner[2]] - a);
    for (int i = 0; i < 3; ++i) normalSum[corner[i]] += cross;
  }

  Bytes bin(static_cast<std::size_t>(binaryBytes));
  tinygltf::Model model;
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = 0;

  // POSITION, with min/max of the float values actually stored (validators compare exactly).
  std::array<double, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  std::size_t begin = bin.size();
  for (const Vec3& p : triangles.positions) {
    for (int i = 0; i < 3; ++i) {
      const float c = static_cast<float>((p[i] + options.positionOffset[i]) * options.positionScale);
      bin.f32(c);
      lo[i] = std::min(lo[i], static_cast<double>(c));
      hi[i] = std::max(hi[i], static_cast<double>(c));
    }
  }
  const int position = addAccessor(model, begin, bin.size(), TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                   TINYGLTF_TYPE_VEC3, vertices);
  if (vertices > 0) {
    model.accessors[position].minValues.assign(lo.begin(), lo.end());
    model.accessors[position].maxValues.assign(hi.begin(), hi.end());
  }
  primitive.attributes["POSITION"] = position;

  begin = bin.size();
  for (const Vec3& sum : normalSum) {
    const double length = sum.norm();
    // A vertex no triangle uses (or only zero-area ones) has no surface normal; +z keeps the
    // accessor all-unit as the spec requires.
    const Vec3 n = length > 0 && std::isfinite(length) ? Vec3(sum / length) : Vec3::UnitZ();
    for (int i = 0; i < 3; ++i) bin.f32(static_cast<float>(n[i]));
  }
  primitive.attributes["NORMAL"] = addAccessor(model, begin, bin.size(), TINYGLTF_TARGET_ARRAY_BUFFER,
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);

  // COLOR_0 is LINEAR in glTF (the renderer encodes to sRGB on display), so this is the display
  // value after the exposure and the tone curve but before DisplayMapping's sRGB step — not
  // toSrgb(), which PLY/OBJ use. toLinear() keeps it in [0, 1] (float colours outside it are
  // invalid glTF) and maps NaN to 0.
  // With the lightmap texture, the base colour is the texture: glTF multiplies it by COLOR_0
  // (spec, "Metallic-Roughness Material"), so vertex colours too would count the light twice.
  if (!hasTexture) {
    begin = bin.size();
    for (const Rgb& b : triangles.vertexRadiosity)
      for (double c : display.toLinear(b)) bin.f32(static_cast<float>(c));
    primitive.attributes["COLOR_0"] = addAccessor(model, begin, bin.size(), TINYGLTF_TARGET_ARRAY_BUFFER,
                                                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);
  }

  // Lightmap UVs go to TEXCOORD_1, where engines look for a lightmap's set (Unity's uv2,
  // three.js's uv1). glTF requires TEXCOORD_n to be numbered from 0 without gaps (the Khronos
  // validator's MESH_PRIMITIVE_INDEXED_SEMANTIC_CONTINUITY error), and radmesh has no other
  // parametrisation, so TEXCOORD_0 carries a copy of the same UVs (its own view: two accessors
  // on one vertex view would need a byteStride).
  if (hasUv) {
    for (const char* name : {"TEXCOORD_0", "TEXCOORD_1"}) {
      begin = bin.size();
      for (const Vec2& uv : triangles.lightmapUv) {
        bin.f32(static_cast<float>(uv.x()));
        bin.f32(static_cast<float>(uv.y()));
      }
      primitive.attributes[name] = addAccessor(model, begin, bin.size(), TINYGLTF_TARGET_ARRAY_BUFFER,
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, vertices);
    }
  }

  begin = bin.size();
  for (std::uint32_t index : triangles.faceVertices) bin.u32(index);
  primitive.indices = addAccessor(model, begin, bin.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, triangles.faceVertices.size());

  // The PNG goes last into the BIN chunk, in a view of its own with no target (an image is not
  // vertex data), padded so the chunk stays a multiple of 4 bytes.
  if (hasTexture) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bin.size();
    view.byteLength = lightmapPng.size();
    model.bufferViews.push_back(view);
    bin.bytesPadded(lightmapPng);
    tinygltf::Image image;
    image.name = "lightmap";
    image.mimeType = "image/png";
    image.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    model.images.push_back(std::move(image));
    // Bilinear, no mipmaps: the charts' 2-texel gutters cover bilinear filtering and the first
    // mipmap level only, deeper levels would blend neighbouring charts. Clamped at the border,
    // where charts do not continue.
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    model.samplers.push_back(sampler);
    tinygltf::Texture texture;
    texture.source = 0;
    texture.sampler = 0;
    model.textures.push_back(texture);
  }

  tinygltf::Buffer buffer;
  buffer.data = std::move(bin.data());
  model.buffers.push_back(std::move(buffer));  // no uri: written as the GLB's BIN chunk

  tinygltf::Mesh mesh;
  mesh.name = "radmesh";
  mesh.primitives.push_back(std::move(primitive));
  model.meshes.push_back(std::move(mesh));

  tinygltf::Material material;
  material.name = "baked radiosity";
  material.emissiveFactor = {0, 0, 0};                           // tinygltf writes a non-default (here: empty) factor
  material.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};  // COLOR_0 or the texture alone gives the colour
  if (hasTexture) {
    // The lightmap is an sRGB PNG, which is what a baseColorTexture is (spec); texCoord 1 picks
    // TEXCOORD_1, the lightmap UVs.
    material.pbrMetallicRoughness.baseColorTexture.index = 0;
    material.pbrMetallicRoughness.baseColorTexture.texCoord = 1;
  }
  // Fallback for viewers without KHR_materials_unlit: a rough dielectric (tinygltf's default
  // metallic 1 would render the walls black).
  material.pbrMetallicRoughness.metallicFactor = 0;
  material.pbrMetallicRoughness.roughnessFactor = 1;
  material.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());  // written as {}
  model.materials.push_back(std::move(material));
  model.extensionsUsed.push_back("KHR_materials_unlit");

  tinygltf::Node node;
  node.name = "radmesh";
  node.mesh = 0;
  model.nodes.push_back(std::move(node));
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
  model.asset.version = "2.0";
  model.asset.generator = "radmesh";
  // How COLOR_0 was made, for tools that want to undo or redo it (glTF's place for
  // application data is `extras`).
  tinygltf::Value::Object displayInfo;
  displayInfo["exposure"] = tinygltf::Value(display.exposure);
  displayInfo["tonemap"] = tinygltf::Value(std::string(toneCurveName(display.curve)));
  displayInfo["color_0"] = tinygltf::Value(std::string("linear tonemap(exposure * B / pi), B = radiosity"));
  tinygltf::Value::Object extras;
  extras["radmesh_display"] = tinygltf::Value(std::move(displayInfo));
  if (!options.unit.empty()) extras["radmesh_units"] = tinygltf::Value(options.unit);
  model.asset.extras = tinygltf::Value(std::move(extras));

  AtomicFile file(path, /*binary=*/true);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, file.stream(), /*prettyPrint=*/false, /*writeBinary=*/true)) {
    throw std::runtime_error(context + ": tinygltf could not serialise the glTF binary");
  }
  file.commit();  // checks the stream for write errors
}

}  // namespace radmesh
