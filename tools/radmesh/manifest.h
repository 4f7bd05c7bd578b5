// Batch manifests and settings: the table of refine settings a manifest, a config file or the
// command line may give, their type checks, and the manifest reader (JSON, list of paths, glob).
// Kept apart from cmd_batch.cpp so it can be parsed from text (tests, the fuzzer).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace radmesh::cli {

using nlohmann::json;

/// The JSON type (and closed set of values) a setting takes.
enum class Kind { Oracle, Solver, Number, OptionalNumber, Integer, OptionalInteger, Unsigned, OptionalUnsigned, Boolean, Formats };

/// One refine setting a manifest, a config file or the command line can give.
struct Setting {
  const char* key;   ///< manifest / config key (the refine option name with '_')
  const char* flag;  ///< command-line override
  Kind kind;
  const char* help;
};

/// Every setting, in the order --print-config lists them.
inline constexpr Setting kSettings[] = {
    {"oracle", "--oracle", Kind::Oracle, "Refinement oracle: power, smooth or mi"},
    {"solver", "--solver", Kind::Solver, "Solver: hmc (hierarchical Monte Carlo) or gather (deterministic)"},
    {"eps", "--eps", Kind::OptionalNumber, "Refinement threshold (null: the oracle's default)"},
    {"samples", "--samples", Kind::Integer, "Kernel samples per oracle evaluation"},
    {"rays", "--rays", Kind::Unsigned, "Radiosity rays of the first iteration"},
    {"iterations", "--iterations", Kind::Integer, "Most incremental iterations"},
    {"average", "--average", Kind::Integer, "Averaged Jacobi iterations"},
    {"min_area", "--min-area", Kind::Number, "Smallest element area, relative to the scene's"},
    {"max_depth", "--max-depth", Kind::Integer, "Deepest quadtree level below a patch"},
    {"seed", "--seed", Kind::Unsigned, "Random seed"},
    {"threads", "--threads", Kind::OptionalInteger, "Threads per scene (null: max(1, cores / -j); 0: all cores)"},
    {"exposure", "--exposure", Kind::Number, "Display exposure (0: automatic)"},
    {"triangulate", "--triangulate", Kind::Boolean, "Write triangles keeping T-vertices"},
    {"max_faces", "--max-faces", Kind::OptionalUnsigned, "Face budget: search eps for at most N faces (null: none)"},
    {"outputs", "--outputs", Kind::Formats, "Output formats, e.g. [\"ply\", \"obj\"]"},
};

/// The setting named by a manifest key, or nullptr.
const Setting* findSetting(const std::string& key);
/// The keys a manifest entry may use, for messages.
std::string allowedKeys(bool sceneKeys);
/// Checks a value's type (and the closed sets: oracle and solver names, formats). Empty when fine.
std::string typeProblem(const Setting& s, const json& v, const std::vector<std::string>& formats);
/// Checks a JSON object of settings from `file` (context: where inside it, e.g. "scenes[2]"):
/// every key must be known (like Mitsuba's unread-property check) and well typed. Throws
/// InputError naming the file, the context and the key.
json checkedSettings(const json& object, const std::string& file, const std::string& context, bool sceneKeys,
                     const std::vector<std::string>& formats);

/// One scene of a manifest.
struct SceneEntry {
  std::string name;
  std::string scene;     ///< path (resolved against the manifest's folder) or built-in name
  json settings;         ///< this entry's own keys
  std::size_t index = 0; ///< position in the manifest
};

/// A parsed manifest: shared defaults and the scenes in manifest order.
struct Manifest {
  std::string source;    ///< the argument, for messages
  json defaults = json::object();
  std::vector<SceneEntry> scenes;
};

/// Reads a manifest: a JSON file, a text file of paths, or a glob pattern. Throws InputError.
Manifest readManifest(const std::string& argument, const std::vector<std::string>& formats);

/// Parses manifest text (`source` names it in messages; relative scene paths resolve against
/// `base`). JSON when asJson or the text starts with '{', else one path per line (# comments).
/// Throws InputError (file, entry and key in the message) and nothing else on bad input.
Manifest parseManifest(const std::string& text, const std::string& source, const std::filesystem::path& base, bool asJson,
                       const std::vector<std::string>& formats);

}  // namespace radmesh::cli
