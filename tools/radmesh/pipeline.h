// The refine pipeline as a reusable job: scene -> solve -> exported files -> JSON report.
// `refine` runs one job; `batch` runs many. Output formats plug in through writeOutputs().
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/reference.h"
#include "lightmap/lightmap.h"
#include "mesh/radiosity_mesh.h"
#include "solver/hierarchical_mc.h"
#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh::cli {

/// Everything one refine run needs. Paths are as the user gave them.
struct RefineJob {
  std::string scene;                 ///< OBJ path or built-in scene name
  std::vector<std::string> outputs;  ///< mesh files; the format follows the extension
  std::string report;                ///< JSON report path, empty for none
  std::string oracle = "mi";
  /// "hmc" (hierarchical Monte Carlo, solver/hierarchical_mc.h) or "gather" (deterministic
  /// link refinement with Jacobi gathering, solver/gathering.h). (`solver` holds the options.)
  std::string solverName = "hmc";
  std::optional<double> epsilon;     ///< unset: defaultEpsilon(oracle)
  double exposure = 0;               ///< 0: automatic
  bool triangulate = false;
  /// Face budget: when set, ε is searched (starting from epsilon or the oracle's default) so
  /// that the mesh has at most this many leaves (= polygon faces written; --triangulate writes
  /// more triangles), as close to it as up to 12 solves get (solver/face_budget.h). The mesh
  /// written is the best trial's; the report gains "face_budget".
  std::optional<std::size_t> maxFaces;
  /// --reference: measure the solved mesh against the path-traced reference (eval/), computed
  /// once per scene content and settings and cached in referenceCache (empty: the default
  /// cache directory); the report gains "error".
  bool measureError = false;
  ReferenceOptions reference;
  std::string referenceCache;
  /// With measureError: global lines for the discretisation error Δ (eval/discretisation.h)
  /// in report["error"]["discretisation"]; 0 skips it, −1 picks 8000 × leaves within
  /// [1e6, 1.6e7] (Id's estimate needs many lines per leaf pair).
  std::int64_t discretisationLines = -1;
  /// --lightmap: EXR atlas path (empty: none); every .obj output then carries its UVs and an
  /// MTL beside it. texelSize: world units per texel, 0 for automatic (atlas ~1024²).
  std::string lightmap;
  double texelSize = 0;
  SolverOptions solver;              ///< its oracle and epsilon are set from the fields above
};

/// Where a job reports as it goes. Any may be empty.
struct JobCallbacks {
  std::function<void(const std::string&)> log;  ///< one human-readable line (settings, warnings)
  ProgressCallback progress;                     ///< solver iterations
  /// The final refined mesh (radiosity stored on its faces) and the options it was solved with
  /// (ε resolved), before any output is written; for measures that need the hierarchy.
  std::function<void(const RadiosityMesh&, const SolverOptions&)> solved;
};

/// Output formats, by file extension (lower case, with the dot).
std::vector<std::string> supportedOutputExtensions();

/// Usage-level checks that need no scene: option ranges, output formats, output paths that
/// cannot become files. Throws std::invalid_argument (usage, exit 2) or InputError (exit 1).
/// Returns the solver options with oracle and epsilon resolved.
SolverOptions checkJob(const RefineJob& job);

/// Runs the job: reads the scene, solves, writes every output atomically (all or nothing),
/// writes the report, and returns the report. Throws InputError / std::runtime_error.
nlohmann::json runJob(const RefineJob& job, const JobCallbacks& callbacks);

class ProgressLine;

/// The callbacks of a single interactive job (refine, render): log lines on stderr and the
/// solver's iterations as a progress line, which a log line first ends.
JobCallbacks consoleCallbacks(ProgressLine& progressLine);

/// What an output writer gets.
struct OutputContext {
  const RefineJob& job;
  const RadiosityMesh& mesh;      ///< the refined mesh, radiosity stored on its faces
  const ExportMesh& polygons;     ///< leaves as polygons (T-vertices kept)
  const ExportMesh& triangles;    ///< the same, triangulated with T-vertices kept
  const DisplayMapping& display;  ///< exposure for 8-bit colours
  /// The baked lightmap when --lightmap was given (its mesh: triangles with vertices split
  /// per chart and lightmapUv filled), nullptr otherwise.
  const Lightmap* lightmap = nullptr;
  /// Where the lightmap's EXR is written (empty without one).
  std::filesystem::path lightmapPath;
};

}  // namespace radmesh::cli
