// The Assimp reader: an aiScene's node tree, meshes, materials and cameras -> radmesh's Scene.
#include "scene/assimp_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>

#include "core/error.h"
#include "scene/gltf_index_check.h"
#include "scene/obj_lexer.h"
#include "scene/reader_rules.h"
#include "scene/texture_mean.h"
#include "scene/vertex_sharing.h"

namespace radmesh {
namespace {

namespace fs = std::filesystem;
using obj::inQuotes;

constexpr std::array<std::string_view, 6> kExtensions = {".gltf", ".glb", ".fbx", ".dae", ".3ds", ".ply"};

enum class Format { Gltf, Fbx, Collada, Max3ds, Ply };

// A scene tree deeper than this is refused rather than walked: no modelling tool nests that
// deep, and the bound keeps a hostile file from exhausting memory through the walk's stack.
constexpr std::size_t kMaxNodeDepth = 1000;
// Lists in warnings stop after a few names, so a warning stays one readable line.
constexpr std::size_t kNamesShown = 5;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Format formatOf(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".gltf" || ext == ".glb") return Format::Gltf;
  if (ext == ".fbx") return Format::Fbx;
  if (ext == ".dae") return Format::Collada;
  if (ext == ".3ds") return Format::Max3ds;
  return Format::Ply;
}

const char* formatName(Format f) {
  switch (f) {
    case Format::Gltf: return "glTF 2.0";
    case Format::Fbx: return "FBX";
    case Format::Collada: return "COLLADA";
    case Format::Max3ds: return "3DS";
    case Format::Ply: return "PLY";
  }
  return "";
}

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// An affine transform in double precision: Assimp's matrices are float, and composing a deep
// node chain in float would lose more than the planarity of a patch can afford.
struct Affine {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 point(const Vec3& p) const { return linear * p + translation; }
  Affine then(const Affine& inner) const { return {linear * inner.linear, linear * inner.translation + translation}; }
};

Affine affineOf(const aiMatrix4x4& m) {
  Affine a;
  a.linear << m.a1, m.a2, m.a3, m.b1, m.b2, m.b3, m.c1, m.c2, m.c3;
  a.translation = {m.a4, m.b4, m.c4};
  return a;
}

Vec3 vec(const aiVector3D& v) { return {v.x, v.y, v.z}; }

struct Aggregate {
  std::size_t count = 0;
  std::string first;
  void add(const std::string& where) {
    if (count++ == 0) first = where;
  }
};

class AssimpSceneReader {
 public:
  AssimpSceneReader(const fs::path& path, const SceneLighting& lighting)
      : path_(path), file_(path.string()), format_(formatOf(path)), lighting_(lighting) {}

  Scene read() {
    std::error_code ec;
    if (!fs::exists(path_, ec)) fail("cannot open scene file: no such file");
    if (!fs::is_regular_file(path_, ec)) fail("cannot open scene file: not a regular file");
    if (!std::ifstream(path_, std::ios::binary)) fail("cannot open scene file: it exists but cannot be read");

    // A glTF file is parsed and its accessors checked before Assimp reads it: Assimp 5.2
    // crashes on some broken ones, drops bad indices silently and allocates what a broken .glb
    // chunk length says (gltf::Document). A problem Assimp reports itself without harm (a wrong
    // JSON type, a missing .bin) is left to Assimp first, so its own message names the fault.
    std::optional<std::string> gltfDeferred;
    if (format_ == Format::Gltf) {
      gltf_.emplace(readBytes(path_), file_);
      gltfDeferred = checkGltfAccessors();
    }

    // Assimp's logger is not created (DefaultLogger stays the NullLogger), so it prints nothing;
    // its errors come back through GetErrorString. No post-processing yet: the indices are
    // checked first, since triangulation would follow a bad one out of its array.
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    try {
      scene = importer.ReadFile(file_, 0);
    } catch (const std::exception& e) {
      fail(std::string("cannot read it as ") + formatName(format_) + ": " + e.what());
    }
    if (!scene) {
      const std::string why = importer.GetErrorString();
      // Assimp says this when no importer accepts the file's contents: a broken file, or another
      // format under this extension.
      if (why.starts_with("No suitable reader found"))
        fail(std::string("cannot read it as ") + formatName(format_) + ": it is not a readable " + formatName(format_) +
             " file (truncated or broken, or another format under this extension)");
      fail(std::string("cannot read it as ") + formatName(format_) + ": " + why);
    }
    // Assimp read what the check could not follow, so some accessors went unchecked.
    if (gltfDeferred) fail(*gltfDeferred);
    checkStructure(*scene);
    try {
      scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
    } catch (const std::exception& e) {
      fail(std::string("cannot triangulate its polygons: ") + e.what());
    }
    if (!scene) fail(std::string("cannot triangulate its polygons: ") + importer.GetErrorString());

    walkNodes(*scene);
    return finish(*scene);
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, 0, message); }

  static std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  std::optional<std::string> checkGltfAccessors() const {
    const fs::path dir = path_.parent_path();
    return gltf_->checkAccessors([&dir](const std::string& uri) -> std::optional<std::string> {
      // As Assimp 5.2 opens it: the uri as written (no percent-decoding), beside the file.
      const fs::path p = dir / uri;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) return std::nullopt;
      std::ifstream file(p, std::ios::binary);
      if (!file) return std::nullopt;
      return std::string{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    });
  }

  static std::string meshName(const aiScene& s, unsigned i) {
    const aiMesh* m = s.mMeshes[i];
    return "mesh " + std::to_string(i) + (m->mName.length ? " " + inQuotes(m->mName.C_Str()) : std::string());
  }

  // What the reader relies on, checked before anything follows an index: Assimp validates
  // only in its own optional step, and some importers pass a file's bad indices through.
  void checkStructure(const aiScene& s) {
    if ((s.mNumMeshes && !s.mMeshes) || (s.mNumMaterials && !s.mMaterials) || (s.mNumCameras && !s.mCameras))
      fail("Assimp returned an incomplete scene (missing mesh, material or camera arrays)");
    for (unsigned i = 0; i < s.mNumMeshes; ++i) {
      const aiMesh* m = s.mMeshes[i];
      if (!m) fail("Assimp returned an incomplete scene (mesh " + std::to_string(i) + " is missing)");
      if ((m->mNumVertices && !m->mVertices) || (m->mNumFaces && !m->mFaces))
        fail(meshName(s, i) + " has no vertex or face array");
      if (m->mMaterialIndex >= s.mNumMaterials)
        fail(meshName(s, i) + " uses material " + std::to_string(m->mMaterialIndex) + ", but the file has " +
             std::to_string(s.mNumMaterials));
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices && !face.mIndices) fail(meshName(s, i) + " face " + std::to_string(f) + " has no index array");
        for (unsigned k = 0; k < face.mNumIndices; ++k) {
          if (face.mIndices[k] >= m->mNumVertices)
            fail(meshName(s, i) + " face " + std::to_string(f) + " uses vertex index " + std::to_string(face.mIndices[k]) +
                 ", out of range: the mesh has " + std::to_string(m->mNumVertices) + " vertices");
        }
      }
      if (m->mNumFaces == 0 && m->mNumVertices > 0) ++pointClouds_;
    }
    if (!s.mRootNode) fail("the file has no scene tree (no root node), so no mesh is placed in the scene");
    std::vector<std::pair<const aiNode*, std::size_t>> stack = {{s.mRootNode, 0}};
    while (!stack.empty()) {
      auto [node, depth] = stack.back();
      stack.pop_back();
      if (depth > kMaxNodeDepth) fail("its scene tree is deeper than " + std::to_string(kMaxNodeDepth) + " nodes");
      if ((node->mNumMeshes && !node->mMeshes) || (node->mNumChildren && !node->mChildren))
        fail("node " + inQuotes(node->mName.C_Str()) + " has no mesh or child array");
      for (unsigned k = 0; k < node->mNumMeshes; ++k)
        if (node->mMeshes[k] >= s.mNumMeshes)
          fail("node " + inQuotes(node->mName.C_Str()) + " names mesh " + std::to_string(node->mMeshes[k]) + ", but the file has " +
               std::to_string(s.mNumMeshes));
      for (unsigned k = 0; k < node->mNumChildren; ++k) {
        if (!node->mChildren[k]) fail("node " + inQuotes(node->mName.C_Str()) + " has a missing child");
        stack.push_back({node->mChildren[k], depth + 1});
      }
    }
  }

  // Every mesh instance of the tree, with its world transform; camera nodes' transforms too.
  void walkNodes(const aiScene& s) {
    std::vector<std::pair<const aiNode*, Affine>> stack = {{s.mRootNode, affineOf(s.mRootNode->mTransformation)}};
    while (!stack.empty()) {
      auto [node, world] = stack.back();
      stack.pop_back();
      nodeWorld_.emplace(node->mName.C_Str(), world);
      for (unsigned k = 0; k < node->mNumMeshes; ++k) addMesh(s, node->mMeshes[k], world);
      // Children pushed in reverse, so meshes come out in the file's order.
      for (unsigned k = node->mNumChildren; k-- > 0;) {
        const aiNode* child = node->mChildren[k];
        stack.push_back({child, world.then(affineOf(child->mTransformation))});
      }
    }
  }

  void addMesh(const aiScene& s, unsigned meshIndex, const Affine& world) {
    const aiMesh& mesh = *s.mMeshes[meshIndex];
    std::optional<std::uint32_t> material;  // resolved on the mesh's first triangle
    const bool mirrored = world.linear.determinant() < 0;
    // Identical positions within the mesh become one "OBJ vertex": exporters split a vertex
    // wherever its normal or texture coordinate changes, which says nothing about whether the
    // surface is continuous there. VertexSharing then shares it within one smooth surface.
    obj::VertexSharing sharing;
    std::unordered_map<std::uint32_t, std::size_t> sharedId;  // mesh vertex -> VertexSharing id
    std::map<std::array<double, 3>, std::size_t> byPosition;
    auto idOf = [&](std::uint32_t v) {
      if (auto it = sharedId.find(v); it != sharedId.end()) return it->second;
      const Vec3 raw = vec(mesh.mVertices[v]);
      if (!raw.allFinite())
        fail(meshName(s, meshIndex) + " vertex " + std::to_string(v) + " has a non-finite coordinate (" + number(raw.x()) + ", " +
             number(raw.y()) + ", " + number(raw.z()) + "); positions must be finite numbers");
      const Vec3 p = world.point(raw);
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinate)
        fail(meshName(s, meshIndex) + " vertex " + std::to_string(v) + " lies at (" + number(p.x()) + ", " + number(p.y()) + ", " +
             number(p.z()) + ") after its node transform; coordinates must be finite and within -1e15..1e15 (rescale the scene)");
      auto [it, added] = byPosition.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, byPosition.size());
      if (added) sharing.addObjVertex(p);
      sharedId.emplace(v, it->second);
      return it->second;
    };
    const std::size_t firstPatch = patches_.size();
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 1) {
        ++points_;
        continue;
      }
      if (face.mNumIndices == 2) {
        ++lines_;
        continue;
      }
      if (face.mNumIndices != 3) {  // aiProcess_Triangulate leaves none; a guard, not a path
        untriangulated_.add(meshName(s, meshIndex) + " face " + std::to_string(f));
        continue;
      }
      std::array<std::uint32_t, 3> c = {face.mIndices[0], face.mIndices[1], face.mIndices[2]};
      if (mirrored) std::swap(c[1], c[2]);
      std::array<std::size_t, 3> id{};
      std::array<Vec3, 3> p;
      for (int k = 0; k < 3; ++k) {
        id[k] = idOf(c[k]);
        p[k] = sharing.objPositions()[id[k]];
      }
      const Vec3 cross = (p[1] - p[0]).cross(p[2] - p[0]);
      const double d2 = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
      const double area = 0.5 * cross.norm();
      if (!(area > kDegenerateArea * d2)) {
        degenerate_.add(meshName(s, meshIndex) + " face " + std::to_string(f));
        continue;
      }
      if (!material) material = materialFor(s, meshIndex);
      Patch patch;
      patch.cornerCount = 3;
      patch.material = *material;
      patch.normal = cross / cross.norm();
      patch.area = area;
      // Indices local to this mesh's VertexSharing for now; offset once its positions are known.
      for (int k = 0; k < 3; ++k) patch.corners[k] = sharing.sceneIndex(id[k], *material, patch.normal);
      patches_.push_back(patch);
    }
    const auto offset = static_cast<std::uint32_t>(positions_.size());
    for (std::size_t i = firstPatch; i < patches_.size(); ++i)
      for (int k = 0; k < 3; ++k) patches_[i].corners[k] += offset;
    std::vector<Vec3> local = sharing.takeScenePositions();
    positions_.insert(positions_.end(), local.begin(), local.end());
  }

  // --- materials -----------------------------------------------------------------------------

  // The scene material of mesh meshIndex's faces, added on first use.
  std::uint32_t materialFor(const aiScene& s, unsigned meshIndex) {
    const aiMesh& mesh = *s.mMeshes[meshIndex];
    if (format_ == Format::Ply && mesh.HasVertexColors(0)) return vertexColourMaterial(s, meshIndex);
    const unsigned index = mesh.mMaterialIndex;
    if (auto it = sceneMaterial_.find(index); it != sceneMaterial_.end()) {
      if (it->second == defaultSlot_) ++defaultUses_;
      return it->second;
    }
    const aiMaterial& am = *s.mMaterials[index];
    aiString name;
    am.Get(AI_MATKEY_NAME, name);
    // glTF: Assimp appends its default material (for primitives without one) after the file's.
    // Elsewhere its importers name the material they make up "DefaultMaterial", or leave it
    // unnamed (PLY).
    const bool isDefault = format_ == Format::Gltf ? index + 1 == s.mNumMaterials
                                                   : name.length == 0 || std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0;
    std::uint32_t slot = 0;
    if (isDefault) {
      slot = defaultMaterial();
    } else {
      slot = addMaterial(materialName(name.C_Str(), index), readMaterial(s, am, index));
    }
    sceneMaterial_.emplace(index, slot);
    return slot;
  }

  std::uint32_t defaultMaterial() {
    if (!defaultSlot_) {
      Material m;
      m.name = kDefaultMaterialName;
      m.reflectance = Rgb::grey(kDefaultReflectance);
      defaultSlot_ = pushMaterial(std::move(m));
    }
    ++defaultUses_;  // once per mesh instance: materialFor counts the later ones
    return *defaultSlot_;
  }

  // A unique, non-empty name: --emission finds a material by it.
  std::string materialName(const std::string& fileName, unsigned index) {
    std::string name = fileName.empty() ? "materials[" + std::to_string(index) + "]" : fileName;
    if (!usedNames_.insert(name).second) name += " (" + std::to_string(index) + ")";
    usedNames_.insert(name);
    return name;
  }

  std::uint32_t pushMaterial(Material m) {
    materials_.push_back(std::move(m));
    return static_cast<std::uint32_t>(materials_.size() - 1);
  }

  std::uint32_t addMaterial(const std::string& name, Material m) {
    m.name = name;
    bool clamped = false;
    m.reflectance = clampedReflectance(m.reflectance, clamped);
    if (clamped && clampedCount_++ < kNamesShown) clampedNames_ += (clampedNames_.empty() ? "" : ", ") + inQuotes(name);
    return pushMaterial(std::move(m));
  }

  void checkColour(const Rgb& c, const std::string& what, const std::string& material) const {
    for (double v : {c.r, c.g, c.b})
      if (!std::isfinite(v) || v < 0)
        fail("material " + inQuotes(material) + ": " + what + " (" + number(c.r) + ", " + number(c.g) + ", " + number(c.b) +
             ") must have finite channels >= 0");
  }

  Material readMaterial(const aiScene& s, const aiMaterial& am, unsigned index) {
    aiString fileName;
    am.Get(AI_MATKEY_NAME, fileName);
    const std::string shown = fileName.C_Str();
    Material m;
    aiColor4D colour;
    // glTF's baseColorFactor (Assimp also copies it into the diffuse colour; the base colour is
    // the one that is surely it), else the classic diffuse colour.
    if (am.Get(AI_MATKEY_BASE_COLOR, colour) == aiReturn_SUCCESS || am.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == aiReturn_SUCCESS)
      m.reflectance = {colour.r, colour.g, colour.b};
    else
      m.reflectance = Rgb::grey(kDefaultReflectance);
    checkColour(m.reflectance, "diffuse colour", shown);
    if (std::optional<Rgb> mean = textureMean(s, am)) m.reflectance = m.reflectance * *mean;

    aiColor4D emissive(0, 0, 0, 0);
    if (am.Get(AI_MATKEY_COLOR_EMISSIVE, emissive) == aiReturn_SUCCESS) {
      Rgb le{emissive.r, emissive.g, emissive.b};
      // KHR_materials_emissive_strength: a factor on emissiveFactor (which glTF keeps in [0, 1]).
      // Assimp imports glTF materials in the file's order, so index is the glTF one.
      float strength = 1;
      if (am.Get(AI_MATKEY_EMISSIVE_INTENSITY, strength) == aiReturn_SUCCESS) {
        le = le * static_cast<double>(strength);
      } else if (gltf_) {
        // Assimp 5.2 does not read KHR_materials_emissive_strength: the file's JSON says it.
        if (!gltfStrengths_) gltfStrengths_ = gltf_->emissiveStrengths();
        if (index < gltfStrengths_->size()) le = le * (*gltfStrengths_)[index];
      }
      checkColour(le, "emissive colour", shown);
      if (const std::string problem = lightValueProblem(le); !problem.empty())
        fail("material " + inQuotes(shown) + ": the emitted radiance (emissive colour × strength) " + problem);
      // Read as MTL Ke is: the emitted radiance Le, so the radiosity is E = π·Le.
      m.emission = le * std::numbers::pi;
    }
    return m;
  }

  // The mean linear colour of the material's base colour (glTF) or diffuse texture, nullopt
  // when it has none or it cannot be read (then one aggregated warning).
  std::optional<Rgb> textureMean(const aiScene& s, const aiMaterial& am) {
    aiString texture;
    if (am.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) != aiReturn_SUCCESS &&
        am.GetTexture(aiTextureType_DIFFUSE, 0, &texture) != aiReturn_SUCCESS)
      return std::nullopt;
    const std::string name = texture.C_Str();
    std::string why = "cannot open it";
    std::optional<Rgb> mean;
    if (const aiTexture* embedded = s.GetEmbeddedTexture(texture.C_Str())) {
      if (!embedded->pcData) {
        why = "the embedded image has no data";
      } else if (embedded->mHeight == 0) {  // compressed (PNG, JPEG, ...): mWidth bytes
        mean = obj::meanImageColour({reinterpret_cast<const unsigned char*>(embedded->pcData), embedded->mWidth}, why);
      } else {  // decoded BGRA texels
        const std::size_t n = static_cast<std::size_t>(embedded->mWidth) * embedded->mHeight;
        mean = obj::meanSrgbPixels({reinterpret_cast<const unsigned char*>(embedded->pcData), 4 * n}, n, 4, {2, 1, 0});
      }
    } else if (!name.empty() && name[0] != '*') {
      const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : path_.parent_path() / name;
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) {
        std::ifstream in(p, std::ios::binary);
        if (in) mean = obj::meanImageColour(in, why);
      }
    } else {
      why = "no such embedded texture";
    }
    if (!mean && textureFailures_++ == 0) badTexture_ = inQuotes(name) + " (" + why + ")";
    return mean;
  }

  // A PLY mesh coloured per vertex: ρ is the mean of the colours its faces use.
  std::uint32_t vertexColourMaterial(const aiScene& s, unsigned meshIndex) {
    const aiMesh& mesh = *s.mMeshes[meshIndex];
    Rgb sum;
    std::size_t n = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices < 3) continue;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        const aiColor4D& c = mesh.mColors[0][face.mIndices[k]];
        const Rgb colour{c.r, c.g, c.b};
        checkColour(colour, "a vertex colour", "vertex-colours");
        // 8-bit PLY colours are display colours, sRGB-encoded; the reflectance is linear.
        auto linear = [](double v) { return obj::srgbToLinear(std::min(v, 1.0)); };
        sum += Rgb{linear(colour.r), linear(colour.g), linear(colour.b)};
        ++n;
      }
    }
    Material m;
    m.reflectance = n ? sum * (1.0 / static_cast<double>(n)) : Rgb::grey(kDefaultReflectance);
    return addMaterial(materialName("vertex-colours", meshIndex), m);
  }

  // --- cameras and units ---------------------------------------------------------------------

  void readCameras(const aiScene& s, std::vector<std::string>& warnings) {
    std::size_t skipped = 0;
    std::string firstSkipped;
    for (unsigned i = 0; i < s.mNumCameras; ++i) {
      const aiCamera* c = s.mCameras[i];
      if (!c) continue;
      auto skip = [&](const std::string& why) {
        if (skipped++ == 0) firstSkipped = inQuotes(c->mName.C_Str()) + " (" + why + ")";
      };
      const auto it = nodeWorld_.find(c->mName.C_Str());
      if (it == nodeWorld_.end()) {
        skip("no node places it");
        continue;
      }
      const double hfov = c->mHorizontalFOV;
      if (c->mOrthographicWidth > 0 || !(hfov > 0 && hfov < std::numbers::pi)) {
        skip("orthographic");
        continue;
      }
      // glTF cameras sit at their node's origin looking down -Z with +Y up (glTF 2.0 §3.10);
      // Assimp 5.2 also copies the node's translation into mPosition, which the node transform
      // would then apply twice.
      Vec3 position = Vec3::Zero(), look = -Vec3::UnitZ(), up = Vec3::UnitY();
      if (format_ != Format::Gltf) {
        position = vec(c->mPosition);
        look = vec(c->mLookAt);
        up = vec(c->mUp);
      }
      const Affine& world = it->second;
      Camera cam;
      cam.position = world.point(position);
      Vec3 dir = world.linear * look, u = world.linear * up;
      if (!(dir.norm() > 0) || !cam.position.allFinite() || !dir.allFinite() || !u.allFinite()) {
        skip("degenerate transform");
        continue;
      }
      dir.normalize();
      u -= dir * dir.dot(u);
      if (!(u.norm() > 1e-9 * up.norm())) {
        skip("up parallel to the view direction");
        continue;
      }
      cam.direction = dir;
      cam.up = u.normalized();
      // Assimp's glTF and COLLADA importers fill mHorizontalFOV with the whole horizontal angle
      // (its documentation says half); the vertical one follows from the aspect ratio.
      const double aspect = c->mAspect > 0 ? c->mAspect : 1;
      double vfov = 2 * std::atan(std::tan(hfov / 2) / aspect);
      // Assimp up to 5.2 sets a glTF camera's mHorizontalFOV to yfov × aspect (later versions
      // to the exact 2·atan(tan(yfov/2)·aspect)): undo that to get glTF's yfov back exactly.
      if (format_ == Format::Gltf && aiGetVersionMajor() == 5 && aiGetVersionMinor() <= 2) vfov = hfov / aspect;
      cam.verticalFovDegrees = vfov * 180 / std::numbers::pi;
      cameras_.push_back(cam);
    }
    if (skipped)
      warnings.push_back(std::to_string(skipped) + " camera(s) skipped, render --view cannot use them: first " + firstSkipped);
  }

  std::optional<LengthUnit> unitOf(const aiScene& s, std::vector<std::string>& warnings) const {
    if (format_ == Format::Gltf || format_ == Format::Collada) return lengthUnitFromName("m");
    if (format_ != Format::Fbx || !s.mMetaData) return std::nullopt;
    // FBX's UnitScaleFactor: centimetres per file unit (Assimp keeps the file's units).
    double cm = 0;
    float cmFloat = 0;
    if (s.mMetaData->Get("UnitScaleFactor", cmFloat))
      cm = cmFloat;
    else if (!s.mMetaData->Get("UnitScaleFactor", cm))
      return std::nullopt;
    for (const LengthUnit& u : lengthUnits())
      if (std::fabs(u.metres - cm * 0.01) <= 1e-6 * u.metres) return u;
    warnings.push_back("the FBX UnitScaleFactor " + number(cm) + " (cm per unit) is none of radmesh's units; give --scene-units");
    return std::nullopt;
  }

  // --- the scene -----------------------------------------------------------------------------

  Scene finish(const aiScene& s) {
    std::vector<std::string> warnings;
    if (defaultUses_)
      warnings.push_back(std::to_string(defaultUses_) + " mesh(es) have no material: they get the default diffuse material " +
                         inQuotes(kDefaultMaterialName) + " (reflectance " + number(kDefaultReflectance) + " grey, no emission)");
    if (clampedCount_)
      warnings.push_back(std::to_string(clampedCount_) + " material(s) have a reflectance channel >= 1 (diffuse colour, times the texture mean if any), " +
                         "clamped to " + number(kMaxReflectance) + " so light is absorbed: " + clampedNames_ +
                         (clampedCount_ > kNamesShown ? ", ..." : ""));
    if (textureFailures_)
      warnings.push_back(std::to_string(textureFailures_) + " diffuse texture(s) could not be read, the colour used without them: first " +
                         badTexture_);
    if (degenerate_.count)
      warnings.push_back(std::to_string(degenerate_.count) + " degenerate triangle(s) skipped (repeated vertices, collinear or zero area), first " +
                         degenerate_.first);
    if (untriangulated_.count)
      warnings.push_back(std::to_string(untriangulated_.count) + " polygon(s) skipped because they could not be triangulated, first " +
                         untriangulated_.first);
    if (points_ || lines_) {
      std::string what = points_ ? std::to_string(points_) + " point(s)" : "";
      if (lines_) what += (what.empty() ? "" : " and ") + std::to_string(lines_) + " line(s)";
      warnings.push_back("ignored " + what + ": they have no area");
    }
    if (patches_.empty()) {
      std::string why = degenerate_.count            ? " (every triangle was degenerate and skipped)"
                        : points_ || lines_          ? " (it holds only points or lines, which have no area)"
                        : pointClouds_                ? " (its meshes have vertices but no faces: a point cloud)"
                                                      : " (no node of its scene holds a mesh)";
      fail("scene has no faces" + why + "; it needs triangles or polygons");
    }
    readCameras(s, warnings);
    Scene scene;
    scene.name = path_.stem().string();
    scene.unit = unitOf(s, warnings);
    scene.positions = std::move(positions_);
    scene.patches = std::move(patches_);
    scene.materials = std::move(materials_);
    scene.cameras = std::move(cameras_);
    scene.warnings = std::move(warnings);
    applyLighting(scene, lighting_, file_);
    if (!isLit(scene))
      fail("scene has no emitter: no face uses a material with an emissive colour; " + howToLight());
    return scene;
  }

  fs::path path_;
  std::string file_;
  Format format_;
  const SceneLighting& lighting_;

  std::vector<Vec3> positions_;
  std::vector<Patch> patches_;
  std::vector<Material> materials_;
  std::vector<Camera> cameras_;
  std::map<std::string, Affine> nodeWorld_;               // node name -> world transform (cameras)
  std::map<unsigned, std::uint32_t> sceneMaterial_;        // Assimp material -> Scene::materials
  std::set<std::string> usedNames_;
  std::optional<std::uint32_t> defaultSlot_;
  std::optional<gltf::Document> gltf_;                // a glTF file's own JSON, parsed once
  std::optional<std::vector<double>> gltfStrengths_;  // read on the first emissive glTF material
  std::size_t pointClouds_ = 0, defaultUses_ = 0, clampedCount_ = 0, textureFailures_ = 0, points_ = 0, lines_ = 0;
  std::string clampedNames_, badTexture_;
  Aggregate degenerate_, untriangulated_;
};

}  // namespace

std::span<const std::string_view> assimpSceneExtensions() { return kExtensions; }

Scene readAssimp(const fs::path& path, const SceneLighting& lighting) {
  AssimpSceneReader reader(path, lighting);
  return reader.read();
}

}  // namespace radmesh
