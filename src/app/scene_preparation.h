// Readying a scene read from a file for meshing: contact cuts, and pieces hidden inside solids removed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "scene/lighting.h"
#include "scene/scene.h"

namespace radmesh::app {

/// What prepareScene() changed, for the log and the report.
struct ScenePreparation {
  bool contactCuts = false;      ///< whether the cuts ran (setting contact_cuts)
  std::size_t cutPatches = 0;    ///< input patches cut along contact lines
  std::size_t pieces = 0;        ///< patches those became, hidden ones included
  std::size_t hiddenPieces = 0;  ///< pieces inside solids, removed
  double hiddenArea = 0;         ///< their area, scene units²
  /// One line for the log ("contact cuts: ..."), empty when nothing was cut.
  std::string summary() const;
};

/// With contactCuts: cuts every patch along the contact lines on it (scene/contact_cuts.h) and
/// removes the pieces that lie inside solids (visibility/inside_solids.h) — the floor under a
/// block, which no ray reaches and no viewer sees. Without: the scene is left as read. Every
/// command that meshes or measures a scene calls it the same way, so a reference and a mesh of
/// the same scene and settings see the same patches. Cost: an Embree build when anything was cut.
ScenePreparation prepareScene(Scene& scene, bool contactCuts);

/// A scene file read (readScene, with the lighting added) and prepared (prepareScene).
struct PreparedScene {
  Scene scene;
  std::size_t patchesRead = 0;  ///< patches in the file, before the preparation
  ScenePreparation preparation;
};

/// Reads and prepares the scene at `path` as every command that meshes or measures it does, so a
/// reference and a mesh of the same scene file and settings see the same patches. Throws
/// InputError for a file that cannot be read.
PreparedScene readPreparedScene(const std::filesystem::path& path, const SceneLighting& lighting, bool contactCuts);

}  // namespace radmesh::app
