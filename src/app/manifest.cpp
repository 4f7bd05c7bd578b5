// Batch manifests: the reader and the settings check (see manifest.h).
#include "app/manifest.h"

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "app/settings.h"
#include "core/error.h"

namespace radmesh::app {

namespace fs = std::filesystem;

std::string allowedKeys(bool sceneKeys) {
  std::string list = sceneKeys ? "scene, name" : "";
  for (auto key : manifestKeys()) list += (list.empty() ? "" : ", ") + std::string(key);
  return list;
}

json checkedSettings(const json& object, const std::string& file, const std::string& context, bool sceneKeys) {
  if (!object.is_object()) throw InputError(file, 0, context + " must be a JSON object");
  json settings = json::object();
  for (const auto& [key, value] : object.items()) {
    if (sceneKeys && (key == "scene" || key == "name")) continue;
    bool known = false;
    for (auto k : manifestKeys()) known = known || k == key;
    if (!known) throw InputError(file, 0, context + ": unknown key '" + key + "' (allowed: " + allowedKeys(sceneKeys) + ")");
    try {
      settings[key] = checkedValue(setting(key), value);
    } catch (const SettingError& e) {
      throw InputError(file, 0, context + ": '" + key + "' " + e.problem());
    }
  }
  return settings;
}

namespace {

/// A manifest path relative to the manifest's folder; built-in names stay as they are when no
/// such file exists (resolveScene knows them).
std::string sceneArgument(const std::string& text, const fs::path& base) {
  const fs::path path(text);
  if (path.is_absolute() || base.empty()) return text;
  std::error_code ec;
  const fs::path candidate = base / path;
  return fs::exists(candidate, ec) || text.find('/') != std::string::npos || path.has_extension() ? candidate.string() : text;
}

std::string defaultName(const std::string& scene) { return fs::path(scene).stem().string(); }

void checkName(const std::string& name, const std::string& file, const std::string& context) {
  if (name.empty() || name == "." || name == ".." || name.front() == '.' || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos)
    throw InputError(file, 0, context + ": scene name '" + name + "' cannot be a folder name (no '/', not starting with '.')");
}

bool hasGlobCharacters(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

}  // namespace

Manifest readManifest(const std::string& argument) {
  Manifest m;
  m.source = argument;
  std::error_code ec;
  if (!fs::exists(argument, ec) && hasGlobCharacters(argument)) {
    glob_t matches{};
    const int rc = ::glob(argument.c_str(), 0, nullptr, &matches);
    std::vector<std::string> paths(matches.gl_pathv, matches.gl_pathv + (rc == 0 ? matches.gl_pathc : 0));
    ::globfree(&matches);
    if (paths.empty()) throw InputError(argument, 0, "the pattern matches no files");
    for (std::size_t i = 0; i < paths.size(); ++i) m.scenes.push_back({defaultName(paths[i]), paths[i], json::object(), i});
    return m;
  }
  const fs::path path(argument);
  if (!fs::is_regular_file(path, ec))
    throw InputError(argument, 0, "no such manifest file (give a JSON manifest, a list of paths or a quoted glob pattern)");
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return parseManifest(text, argument, path.parent_path(), path.extension() == ".json");
}

Manifest parseManifest(const std::string& text, const std::string& argument, const fs::path& base, bool asJson) {
  Manifest m;
  m.source = argument;
  const auto first = text.find_first_not_of(" \t\r\n");
  const bool isJson = asJson || (first != std::string::npos && text[first] == '{');
  if (!isJson) {
    std::istringstream lines(text);
    std::string line;
    for (std::size_t number = 1; std::getline(lines, line); ++number) {
      const auto b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
      if (b == std::string::npos || line[b] == '#') continue;
      const std::string entry = line.substr(b, e - b + 1);
      m.scenes.push_back({defaultName(entry), sceneArgument(entry, base), json::object(), m.scenes.size()});
      checkName(m.scenes.back().name, argument, "line " + std::to_string(number));
    }
    return m;
  }
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double (found by the fuzzer).
    throw InputError(argument, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object())
    throw InputError(argument, 0, "the manifest must be a JSON object {\"defaults\": {...}, \"scenes\": [...]}");
  for (const auto& [key, value] : doc.items())
    if (key != "defaults" && key != "scenes")
      throw InputError(argument, 0, "unknown key '" + key + "' (allowed: defaults, scenes)");
  if (doc.contains("defaults")) m.defaults = checkedSettings(doc["defaults"], argument, "defaults", false);
  if (!doc.contains("scenes") || !doc["scenes"].is_array())
    throw InputError(argument, 0, "'scenes' must be a list of scene entries");
  for (std::size_t i = 0; i < doc["scenes"].size(); ++i) {
    const json& entry = doc["scenes"][i];
    const std::string context = "scenes[" + std::to_string(i) + "]";
    SceneEntry scene;
    scene.index = i;
    if (entry.is_string()) {
      scene.scene = sceneArgument(entry.get<std::string>(), base);
      scene.name = defaultName(entry.get<std::string>());
    } else {
      scene.settings = checkedSettings(entry, argument, context, true);
      if (!entry.contains("scene") || !entry["scene"].is_string())
        throw InputError(argument, 0, context + ": needs \"scene\": a path or built-in name");
      if (entry.contains("name") && !entry["name"].is_string())
        throw InputError(argument, 0, context + ": 'name' must be a string");
      scene.scene = sceneArgument(entry["scene"].get<std::string>(), base);
      scene.name = entry.contains("name") ? entry["name"].get<std::string>() : defaultName(entry["scene"].get<std::string>());
    }
    checkName(scene.name, argument, context);
    m.scenes.push_back(std::move(scene));
  }
  return m;
}

}  // namespace radmesh::app
