// Scene file dispatch by extension (see scene_reader.h).
#include "scene/scene_reader.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "scene/assimp_reader.h"
#include "scene/obj_reader.h"

namespace radmesh {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool readByAssimp(const std::string& ext) {
  const auto all = assimpSceneExtensions();
  return std::find(all.begin(), all.end(), ext) != all.end();
}

}  // namespace

std::string sceneFormatList() {
  return "Wavefront OBJ (.obj), glTF 2.0 (.gltf, .glb), FBX (.fbx), COLLADA (.dae), 3DS (.3ds), PLY (.ply)";
}

Scene readScene(const std::filesystem::path& path, const SceneLighting& lighting) {
  const std::string ext = lowerExtension(path);
  // OBJ keeps its own reader: its errors name the line, Assimp's do not.
  if (ext == ".obj") return readObj(path, lighting);
  if (readByAssimp(ext)) {
    // As the OBJ reader does: a scene modelled far from the origin (georeferenced CAD) is
    // computed near it, and the writers add Scene::origin back.
    Scene scene = readAssimp(path, lighting);
    moveNearOrigin(scene);
    return scene;
  }
  throw InputError(path.string(), 0,
                   (ext.empty() ? std::string("the file has no extension") : "unknown scene format '" + ext + "'") +
                       "; radmesh reads " + sceneFormatList());
}

}  // namespace radmesh
