// The refine pipeline as a library: scene -> visibility -> solve (with the face-budget driver)
// -> exposure -> outputs, lightmap, error measures -> a typed result. `refine`, `render SCENE`,
// `batch`, `compare` and `failures` all run it; report.h turns its result into the JSON report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/refine_job.h"
#include "app/scene_preparation.h"
#include "core/cancel.h"
#include "eval/discretisation.h"
#include "eval/error.h"
#include "eval/surface_means.h"
#include "lightmap/lightmap.h"
#include "mesh/radiosity_mesh.h"
#include "mesh/simplify.h"
#include "scene/scene.h"
#include "display/display_refine.h"
#include "display/vertex_gather.h"
#include "surface/display.h"
#include "surface/mesh_quality.h"
#include "surface/export_mesh.h"

namespace radmesh::app {

/// Where a run reports as it goes. Any may be empty.
struct JobCallbacks {
  std::function<void(const std::string&)> log;  ///< one human-readable line (settings, warnings)
  ProgressCallback progress;                    ///< solver iterations
  /// The final refined mesh (radiosity stored on its faces) and the options it was solved with
  /// (ε resolved), before any output is written; for measures that need the hierarchy.
  std::function<void(const RadiosityMesh&, const SolverOptions&)> solved;
  /// When set and cancelled, the run stops at the solver's next check and throws Cancelled;
  /// no output of the run is left behind.
  const CancelToken* cancel = nullptr;
};

/// Output formats, by file extension (lower case, with the dot).
std::vector<std::string> supportedOutputExtensions();

/// The display PNG a lightmap comes with: the EXR's path with the extension ".png".
std::filesystem::path lightmapPngPath(const std::filesystem::path& exrPath);

/// Usage-level checks that need no scene: option ranges (the solver's validate()), output
/// formats, output paths that cannot become files, settings that need one another. Throws
/// UsageError / SettingError (usage, exit 2) or InputError (exit 1). Returns the solver
/// options with epsilon resolved (the oracle's default when unset).
SolverOptions checkJob(const RefineJob& job);

/// The display pass's vertex gather for a job (vertex_rays split half shadow, half bounce
/// rays; the fit, near-hit, precision and stopping-rule settings; seed and threads from the
/// solver's options). For a default RefineJob and SolverOptions it is VertexGatherOptions{}:
/// the library's defaults are refine's.
VertexGatherOptions displayGatherOptions(const RefineJob& job, const SolverOptions& solver);

/// One trial of the face budget's ε search.
struct FaceBudgetTrialRecord {
  double epsilon = 0;
  std::size_t faces = 0;
  std::uint64_t rays = 0;  ///< the trial's radiosity + oracle shadow rays
  double seconds = 0;      ///< the trial's solve
};

/// The face budget's search, when RefineJob::maxFaces is set.
struct FaceBudgetRecord {
  std::size_t target = 0;  ///< RefineJob::maxFaces
  /// The solver's part of the budget, target × (1 − displayShare); the trials aim at it.
  std::size_t solverTarget = 0;
  double epsilon = 0;           ///< the chosen ε (the best feasible trial's)
  std::size_t faces = 0;        ///< leaves written (after the display refinement)
  std::size_t solverFaces = 0;  ///< leaves of the chosen trial
  std::vector<FaceBudgetTrialRecord> trials;
  double seconds = 0;
  /// The trials not kept (every trial but the chosen one, whose solve is the run's): rays and
  /// seconds that no mesh shows but the run spent.
  std::uint64_t searchRays = 0;
  double searchSeconds = 0;
};

/// The display-mesh simplification, when RefineJob::simplify > 0.
struct SimplifyRecord {
  double tolerance = 0;  ///< 8-bit sRGB levels
  SimplifyStats stats;
  double seconds = 0;
};

/// The baked lightmap, when RefineJob::lightmap is set.
struct LightmapRecord {
  std::string file;
  int width = 0, height = 0;
  double texelSize = 0;
  bool texelSizeAutomatic = false;
  int padding = 0;
  std::size_t charts = 0;
  std::uint64_t chartTexels = 0, gutterTexels = 0;
  double seconds = 0;
  int floatBits = 16;           ///< bits per EXR channel
  double largestRadiosity = 0;  ///< the largest texel channel (linear B)
  /// Texels with a channel above 65504 stored as 65504 (half floats; 0 with 32-bit floats).
  std::uint64_t clampedTexels = 0;
  std::string png;  ///< the display PNG beside the EXR (lightmapPngPath)
};

/// The reference the error was measured against.
struct ReferenceRecord {
  std::size_t probes = 0;
  int pathsPerProbe = 0;  ///< as traced (resolvedPathsPerProbe: an automatic count resolved)
  std::uint64_t rays = 0;
  double seconds = 0;  ///< to compute it (when it was computed, not when it was cached)
  bool cached = false;
};

/// The discretisation error Δ's estimate (eval/discretisation.h) and its cost.
struct DiscretisationRecord {
  DiscretisationEstimate estimate;
  bool reliable = false;  ///< the plug-in bias correction is under 10 % of Ic − Id
  double seconds = 0;
};

/// The error against the reference, when RefineJob::measureError is set.
struct ErrorRecord {
  MeshError error;
  ReferenceRecord reference;
  double edgeBand = 0;     ///< the regions' edge band (world units)
  int emitterSamples = 0;  ///< the regions' emitter samples
  /// Mean radiosity per planar surface against the reference's (eval/surface_means.h).
  std::vector<SurfaceMean> surfaces;
  std::optional<DiscretisationRecord> discretisation;
};

/// One output's length unit.
struct OutputUnitRecord {
  std::string file;
  std::string unit;  ///< the unit of its positions
  double scale = 1;  ///< scene unit -> file unit factor its positions were multiplied by
};

/// The length units of a run: the scene's, where it came from, and every output's.
struct UnitsRecord {
  LengthUnit scene{"m", 1.0};
  /// "setting" (scene_units), "file" (the OBJ's `# radmesh units`) or "assumed" (metres: neither
  /// says).
  std::string source = "assumed";
  std::vector<OutputUnitRecord> outputs;
};

/// Wall-clock seconds of the run's phases.
struct RunTimes {
  double read = 0, build = 0, write = 0, total = 0;
  double display = 0;  ///< the display pass: vertex gather, display refinement, vertex fit
  /// Start to the last output written: every stage of the meshing, the evaluation against the
  /// reference (total − meshing) left out.
  double meshing = 0;
};

/// What a run did, typed. reportJson() (report.h) serialises it.
struct RefineResult {
  std::filesystem::path scenePath;
  std::string sceneName;
  /// Scene::origin: the file coordinates of the internal origin (moveNearOrigin); add it to
  /// polygons' positions to get the file's coordinates.
  Vec3 sceneOrigin = Vec3::Zero();
  /// The job as run: solver.epsilon is the ε used (with a face budget, the chosen one).
  RefineJob job;
  std::size_t patchesRead = 0;  ///< in the scene file
  std::size_t patches = 0;      ///< meshed: after the contact cuts (preparation)
  ScenePreparation preparation;
  SolverStats stats;
  std::size_t facesWritten = 0;  ///< polygons, or triangles with job.triangulate or job.simplify
  RunTimes seconds;
  double exposure = 0;  ///< the display exposure of the 8-bit colours
  /// Non-emitter area whose 8-bit face colour has a channel at 255 after the tone curve, over
  /// the non-emitter area (surface/display.h clippedAreaFraction).
  double clippedAreaFraction = 0;
  /// The leaf faces' shapes: how many, and how much of the area, have an aspect ratio above 4
  /// (surface/mesh_quality.h); elongated faces show as streaks under Gouraud shading.
  AspectStats aspect;
  /// Leaves that cannot be split again (their children would be below --min-area, or they are
  /// at --max-depth) and their share of the area: where an oracle refines to the floor, as the
  /// classic smoothness oracle does along shared edges (DESIGN.md), they pile up.
  std::size_t leavesAtAreaFloor = 0;
  double areaShareAtFloor = 0;
  UnitsRecord units;
  long long peakResidentBytes = -1;
  std::optional<FaceBudgetRecord> faceBudget;
  std::optional<LightmapRecord> lightmap;
  std::optional<SimplifyRecord> simplify;
  std::optional<ErrorRecord> error;
  /// The vertex gather's cost, when RefineJob::vertexRays > 0.
  std::optional<VertexGatherStats> vertexGather;
  /// The display refinement's work, when RefineJob::displayShare > 0 (it gathers the vertices
  /// itself; vertexGather is then empty).
  std::optional<DisplayRefineStats> displayRefine;
  /// The leaves as polygons (T-vertices kept), radiosity per face and vertex: the in-memory
  /// hand-off to render. Filled only when the run was asked to keep it.
  std::optional<ExportMesh> polygons;
};

/// Extra requests of a run that are not settings of the job.
struct RunRequests {
  bool keepPolygons = false;  ///< fill RefineResult::polygons
};

/// Runs the job: reads the scene, solves, writes every output atomically (all or nothing),
/// writes the report, and returns what it did. Throws UsageError, InputError, Cancelled,
/// std::runtime_error. Library code: prints nothing, reports through callbacks.
RefineResult runJob(const RefineJob& job, const JobCallbacks& callbacks, const RunRequests& requests = {});

}  // namespace radmesh::app
