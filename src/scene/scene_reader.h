// One entry point for scene files: Wavefront OBJ through the own reader, other formats through Assimp.
#pragma once

#include <filesystem>
#include <string>

#include "scene/lighting.h"
#include "scene/scene.h"

namespace radmesh {

/// "Wavefront OBJ (.obj), glTF 2.0 (.gltf, .glb), ...": the formats readScene reads, for messages and --help.
std::string sceneFormatList();

/// Reads a scene file by its extension (any case): .obj with readObj (file:line errors, MTL),
/// .gltf .glb .fbx .dae .3ds .ply with readAssimp. lighting as both apply it. Throws InputError
/// naming the file for another extension (listing the formats) and for whatever the reader
/// refuses.
Scene readScene(const std::filesystem::path& path, const SceneLighting& lighting = {});

}  // namespace radmesh
