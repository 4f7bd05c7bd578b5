// Batch manifests: the manifest reader (JSON, list of paths, glob) and the check of a JSON
// object of settings (a manifest's defaults or scene entry, a config file) against the schema.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace radmesh::app {

using nlohmann::json;

/// The keys a manifest entry may use, for messages ("scene, name, " first for a scene entry).
std::string allowedKeys(bool sceneKeys);
/// Checks a JSON object of settings from `file` (context: where inside it, e.g. "scenes[2]"):
/// every key must be a manifest key of the settings schema (like Mitsuba's unread-property
/// check) and its value pass the schema's check. Returns the values normalised
/// (checkedValue()). Throws InputError naming the file, the context and the key.
json checkedSettings(const json& object, const std::string& file, const std::string& context, bool sceneKeys);

/// One scene of a manifest.
struct SceneEntry {
  std::string name;
  std::string scene;      ///< path (resolved against the manifest's folder) or built-in name
  json settings;          ///< this entry's own keys
  std::size_t index = 0;  ///< position in the manifest
};

/// A parsed manifest: shared defaults and the scenes in manifest order.
struct Manifest {
  std::string source;  ///< the argument, for messages
  json defaults = json::object();
  std::vector<SceneEntry> scenes;
};

/// Reads a manifest: a JSON file, a text file of paths, or a glob pattern. Throws InputError.
Manifest readManifest(const std::string& argument);

/// Parses manifest text (`source` names it in messages; relative scene paths resolve against
/// `base`). JSON when asJson or the text starts with '{', else one path per line (# comments).
/// Throws InputError (file, entry and key in the message) and nothing else on bad input.
Manifest parseManifest(const std::string& text, const std::string& source, const std::filesystem::path& base, bool asJson);

}  // namespace radmesh::app
