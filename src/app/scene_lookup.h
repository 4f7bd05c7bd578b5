// Resolves a SCENE argument: a path to a scene file (any format readScene reads), or the name of a built-in scene.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace radmesh::app {

/// Directory of the built-in scenes: $RADMESH_DATA_DIR/scenes, else the source tree's data/.
std::filesystem::path builtinSceneDirectory();
/// Names of the built-in scenes (file stems with '_' shown as '-'), sorted.
std::vector<std::string> builtinSceneNames();
/// An existing file path is returned as is; a built-in name (cornell-box, cube-room, ...)
/// maps to its OBJ. Throws InputError naming the argument and the built-in names otherwise.
std::filesystem::path resolveScene(const std::string& argument);

}  // namespace radmesh::app
