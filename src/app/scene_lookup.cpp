// Built-in scene lookup: a SCENE argument as a file path or a built-in name.
#include "app/scene_lookup.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace radmesh::app {

namespace fs = std::filesystem;

fs::path builtinSceneDirectory() {
  if (const char* env = std::getenv("RADMESH_DATA_DIR"); env && *env) return fs::path(env) / "scenes";
  return fs::path(RADMESH_DATA_DIR) / "scenes";
}

std::vector<std::string> builtinSceneNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(builtinSceneDirectory(), ec)) {
    if (entry.path().extension() != ".obj") continue;
    std::string name = entry.path().stem().string();
    std::replace(name.begin(), name.end(), '_', '-');
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path resolveScene(const std::string& argument) {
  std::error_code ec;
  if (fs::is_regular_file(argument, ec)) return argument;
  std::string stem = argument;
  std::replace(stem.begin(), stem.end(), '-', '_');
  const fs::path builtin = builtinSceneDirectory() / (stem + ".obj");
  if (argument.find('/') == std::string::npos && fs::is_regular_file(builtin, ec)) return builtin;
  std::string known;
  for (const auto& name : builtinSceneNames()) known += (known.empty() ? "" : ", ") + name;
  throw InputError(argument, 0, "no such scene file, and not a built-in scene (built-in: " + known + ")");
}

}  // namespace radmesh::app
