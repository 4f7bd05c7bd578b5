// The refine pipeline (see pipeline.h): read, solve, write, measure; a typed result.
#include "app/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <sys/resource.h>

#include "app/report.h"
#include "app/scene_lookup.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/threads.h"
#include "eval/discretisation.h"
#include "eval/error.h"
#include "eval/reference_cache.h"
#include "io/exr_writer.h"
#include "io/gltf_writer.h"
#include "io/png_writer.h"
#include "io/writers.h"
#include "mesh/simplify.h"
#include "display/display_refine.h"
#include "solver/face_budget.h"
#include "solver/solve.h"
#include "surface/triangulate.h"
#include "visibility/visibility.h"

namespace radmesh::app {

namespace fs = std::filesystem;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// What an output writer gets.
struct OutputContext {
  const RefineJob& job;
  const ExportMesh& polygons;     ///< leaves as polygons (T-vertices kept)
  const ExportMesh& triangles;    ///< the same, triangulated with T-vertices kept
  const DisplayMapping& display;  ///< exposure and tone curve for 8-bit and glTF colours
  /// The baked lightmap when the job has one (its mesh: triangles with vertices split per
  /// chart and lightmapUv filled), nullptr otherwise.
  const Lightmap* lightmap = nullptr;
  /// Where the lightmap's EXR and its display PNG are written (empty without one).
  std::filesystem::path lightmapPath{}, lightmapPngPath{};
  /// The PNG's bytes, embedded in a .glb (empty without a lightmap).
  std::vector<unsigned char> lightmapPng{};
  /// This output's length unit (position scale from the scene's unit, and its name).
  MeshFileOptions file{};
};

/// One output format: its extension, the function that writes it atomically, and the unit its
/// positions are in unless the job says otherwise (nullopt: the scene's).
struct OutputFormat {
  const char* extension;
  void (*write)(const fs::path& path, const OutputContext& context);
  std::optional<LengthUnit> ownUnit;
};

void writePlyOutput(const fs::path& path, const OutputContext& c) {
  writePly(path, c.job.triangulate ? c.triangles : c.polygons, c.display, c.file);
}
void writeObjOutput(const fs::path& path, const OutputContext& c) {
  if (c.lightmap) {
    // With a lightmap: the chart-split triangles with vt, and an MTL whose map_Kd names the
    // PNG (OBJ viewers cannot load EXR) relative to the OBJ, so the files can be moved together;
    // a comment names the EXR for HDR pipelines.
    const fs::path objDirectory = fs::absolute(path).lexically_normal().parent_path();
    auto relative = [&](const fs::path& file) {
      fs::path reference = fs::absolute(file).lexically_normal().lexically_relative(objDirectory);
      return (reference.empty() ? fs::absolute(file) : reference).generic_string();
    };
    writeObjWithLightmap(path, c.lightmap->mesh, c.display, relative(c.lightmapPngPath), c.file, relative(c.lightmapPath));
    return;
  }
  writeObj(path, c.job.triangulate ? c.triangles : c.polygons, c.display, c.file);
}
// glTF is for GPUs: always the crack-free triangles, whatever --triangulate says. With a
// lightmap, its triangle mesh (vertices split per chart, lightmapUv with (0,0) at the image's
// top-left, glTF's convention) so TEXCOORD_1 addresses the texels, and the PNG embedded as the
// unlit material's texture.
void writeGlbOutput(const fs::path& path, const OutputContext& c) {
  writeGlb(path, c.lightmap ? c.lightmap->mesh : c.triangles, c.display, c.file, c.lightmapPng);
}

/// The formats `-o` accepts. Add a format here (and to supportedOutputExtensions' help text).
/// glTF 2.0 defines its unit as the metre (spec, "Coordinate System and Units"); PLY and OBJ
/// have none, so they keep the scene's.
constexpr OutputFormat kOutputFormats[] = {
    {".ply", writePlyOutput, std::nullopt},
    {".obj", writeObjOutput, std::nullopt},
    {".glb", writeGlbOutput, LengthUnit{"m", 1.0}},
};

const OutputFormat& formatOf(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const auto& format : kOutputFormats)
    if (ext == format.extension) return format;
  std::string allowed;
  for (const auto& format : kOutputFormats) allowed += std::string(allowed.empty() ? "" : ", ") + format.extension;
  throw UsageError("output '" + path + "': unknown format '" + ext + "' (allowed: " + allowed + ")");
}

/// Refuses an output path that cannot become a file: an existing directory, or a parent that
/// exists but is not a directory. Missing parent directories are fine (they are created).
void checkOutputPath(const std::string& out) {
  std::error_code ec;
  const fs::path path(out);
  if (fs::is_directory(path, ec))
    throw InputError(out, 0, "output path is a directory; give a file name such as " + out + "/mesh.ply");
  for (fs::path parent = path.parent_path(); !parent.empty(); parent = parent.parent_path()) {
    if (fs::exists(parent, ec)) {
      if (!fs::is_directory(parent, ec))
        throw InputError(out, 0, "cannot create the output: '" + parent.string() + "' is not a directory");
      break;
    }
    if (parent == parent.parent_path()) break;
  }
}

/// Removes the files of this run if a later write failed, so a run is all or nothing.
struct WrittenFiles {
  std::vector<fs::path> paths;
  bool keep = false;
  ~WrittenFiles() {
    if (keep) return;
    std::error_code ec;
    for (const auto& p : paths) fs::remove(p, ec);
  }
};

/// The process's peak resident memory so far (getrusage; Linux reports kilobytes).
long long peakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return -1;
  return static_cast<long long>(usage.ru_maxrss) * 1024;
}

void createParent(const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
}

/// One solve with the job's solver; the solver checks the run's cancellation token.
Solution runSolver(const RefineJob& job, RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                   const JobCallbacks& callbacks) {
  return solve(job.solverKind, mesh, visibility, options, callbacks.progress, callbacks.cancel);
}

/// A solved mesh; with a face budget, the best trial and the search's record.
struct SolvedMesh {
  std::unique_ptr<RadiosityMesh> mesh;
  Solution solution;
  std::optional<FaceBudgetRecord> faceBudget;  ///< without a face budget: none
};

/// Solves once, or searches ε for job.maxFaces (options.epsilon becomes the chosen ε). Every
/// trial is a fresh mesh with the same settings, so the best trial is the final mesh: it is
/// kept rather than solved again.
SolvedMesh solveMesh(const RefineJob& job, const Scene& scene, const fs::path& scenePath, const Visibility& visibility,
                     SolverOptions& options, const JobCallbacks& callbacks) {
  SolvedMesh best;
  if (!job.maxFaces) {
    best.mesh = std::make_unique<RadiosityMesh>(scene);
    best.solution = runSolver(job, *best.mesh, visibility, options, callbacks);
    return best;
  }
  const std::size_t target = *job.maxFaces;
  if (target < scene.patches.size())
    throw InputError(scenePath.string(), 0,
                     "max_faces " + std::to_string(target) + " is below the scene's " + std::to_string(scene.patches.size()) +
                         " patches: even the unrefined mesh has more faces");
  FaceBudgetOptions budget;
  budget.target = target;
  budget.initialEpsilon = std::clamp(options.epsilon, budget.minEpsilon, budget.maxEpsilon);
  const auto start = std::chrono::steady_clock::now();
  SolvedMesh current;
  std::vector<FaceBudgetTrialRecord> trialCosts;  // in call order, as result.trials
  const FaceBudgetResult result = findFaceBudgetEpsilon(
      budget,
      [&](double eps) {
        SolverOptions trial = options;
        trial.epsilon = eps;
        current.mesh = std::make_unique<RadiosityMesh>(scene);
        current.solution = runSolver(job, *current.mesh, visibility, trial, callbacks);
        const std::size_t leaves = current.mesh->leafCount();
        const SolverStats& stats = current.solution.stats;
        trialCosts.push_back({eps, leaves, stats.radiosityRays + stats.oracleShadowRays, stats.secondsTotal});
        if (callbacks.log) {
          char text[160];
          std::snprintf(text, sizeof text, "face budget %zu: eps %.6g -> %zu faces", target, eps, leaves);
          callbacks.log(text);
        }
        return leaves;
      },
      [&](std::size_t) { best = std::move(current); });
  if (!result.best) {
    std::size_t fewest = result.trials.front().faces;
    for (const auto& t : result.trials) fewest = std::min(fewest, t.faces);
    throw InputError(scenePath.string(), 0,
                     "max_faces " + std::to_string(target) + ": no eps up to " + std::to_string(budget.maxEpsilon) +
                         " gives that few faces (fewest: " + std::to_string(fewest) + ")");
  }
  options.epsilon = result.trials[*result.best].epsilon;
  FaceBudgetRecord record;
  record.target = record.solverTarget = target;
  record.epsilon = options.epsilon;
  record.faces = record.solverFaces = result.trials[*result.best].faces;
  record.trials = trialCosts;
  for (std::size_t i = 0; i < record.trials.size(); ++i)
    if (i != *result.best) {
      record.searchRays += record.trials[i].rays;
      record.searchSeconds += record.trials[i].seconds;
    }
  record.seconds = seconds(start);
  best.faceBudget = std::move(record);
  return best;
}

}  // namespace

std::filesystem::path lightmapPngPath(const std::filesystem::path& exrPath) {
  fs::path png = exrPath;
  return png.replace_extension(".png");
}

std::vector<std::string> supportedOutputExtensions() {
  std::vector<std::string> result;
  for (const auto& format : kOutputFormats) result.emplace_back(format.extension);
  return result;
}

namespace {

/// checkJob(); outputsRequired false for a run whose mesh is taken in memory.
SolverOptions checkJobFor(const RefineJob& job, bool outputsRequired) {
  SolverOptions options = job.solver;
  options.epsilon = job.epsilon ? *job.epsilon : defaultEpsilon(options.oracle);
  validate(options);
  if (job.maxFaces && *job.maxFaces < 1) throw SettingError("max_faces", "must be at least 1");
  if (outputsRequired && job.outputs.empty()) throw UsageError("no output: give at least one -o FILE");
  for (const auto& out : job.outputs) formatOf(out);
  // Every output must be writable as a file before the (possibly long) solve starts.
  std::vector<std::string> targets = job.outputs;
  if (!job.report.empty()) targets.push_back(job.report);
  if (!(job.texelSize >= 0) || !std::isfinite(job.texelSize))
    throw SettingError("texel_size", "must be a finite number > 0 (0: automatic)");
  if (job.texelSize > 0 && job.lightmap.empty()) throw SettingError("texel_size", "needs a lightmap (FILE.exr) to bake");
  if (job.simplify > 0 && !job.lightmap.empty())
    throw SettingError("simplify",
                       "cannot be combined with a lightmap: the lightmap's charts are cut from the leaves, "
                       "not from the simplified triangles (drop one of --simplify and --lightmap)");
  if (job.lightmapFloatBits != 16 && job.lightmapFloatBits != 32)
    throw SettingError("lightmap_float", "must be 16 or 32 (got " + std::to_string(job.lightmapFloatBits) + ")");
  // Like texel_size: a setting that would silently do nothing is a mistake worth naming.
  if (job.lightmapFloatBits != 16 && job.lightmap.empty())
    throw SettingError("lightmap_float", "needs a lightmap (FILE.exr) to write");
  if (!job.lightmap.empty()) {
    if (lowerExtension(job.lightmap) != ".exr")
      throw UsageError("lightmap '" + job.lightmap + "': the lightmap is an OpenEXR file, give a name ending in .exr");
    std::vector<std::string> extra{job.lightmap, lightmapPngPath(job.lightmap).string()};
    for (const auto& out : job.outputs)
      if (lowerExtension(out) == ".obj") extra.push_back(lightmapMtlPath(out).string());
    // The EXR and the MTLs must not overwrite another output or each other.
    for (const auto& file : extra) {
      for (const auto& other : targets)
        if (fs::path(file).lexically_normal() == fs::path(other).lexically_normal())
          throw UsageError("output '" + file +
                           "' would be written twice (a lightmap also writes its .png, an OBJ with a lightmap its .mtl)");
      targets.push_back(file);
    }
  }
  for (const auto& out : targets) checkOutputPath(out);
  return options;
}

}  // namespace

SolverOptions checkJob(const RefineJob& job) { return checkJobFor(job, true); }

VertexGatherOptions displayGatherOptions(const RefineJob& job, const SolverOptions& solver) {
  VertexGatherOptions gather;
  gather.lightSamples = job.vertexRays / 2;
  gather.bounceRays = job.vertexRays - gather.lightSamples;
  gather.nearHitRadius = job.nearHitRadius;
  gather.fitPointsPerFace = job.vertexFit;
  gather.relativeError = job.vertexPrecision;
  gather.adaptiveError = job.vertexError;
  gather.fitRaysPerPoint = job.fitRays;
  gather.vertexBounceFactor = job.vertexBounceFactor;
  gather.indirectReuse = job.indirectReuse;
  gather.seed = solver.seed;
  gather.threads = solver.threads;
  return gather;
}

RefineResult runJob(const RefineJob& job, const JobCallbacks& callbacks, const RunRequests& requests) {
  const auto start = std::chrono::steady_clock::now();
  SolverOptions options = checkJobFor(job, !requests.keepPolygons);  // with a face budget, epsilon becomes the chosen one
  // The solvers check the token between iterations and ray batches; the run also checks it
  // between its phases.
  auto checkCancel = [&] {
    if (callbacks.cancel) callbacks.cancel->check();
  };
  auto log = [&](const std::string& line) {
    if (callbacks.log) callbacks.log(line);
  };

  RefineResult result;
  result.scenePath = resolveScene(job.scene);
  PreparedScene prepared = readPreparedScene(result.scenePath, job.lighting, job.contactCuts);
  Scene& scene = prepared.scene;
  for (const auto& warning : scene.warnings) log("warning: " + warning);
  result.patchesRead = prepared.patchesRead;
  result.preparation = prepared.preparation;
  if (const std::string line = result.preparation.summary(); !line.empty()) log(line);
  result.sceneName = scene.name;
  result.sceneOrigin = scene.origin;
  result.patches = scene.patches.size();
  // The scene's unit: the job's, else what the scene file says, else metres (assumed: radmesh cannot
  // tell, and a scene in mm then comes out 1000 times too large in a glTF viewer).
  if (job.sceneUnit) {
    result.units.scene = *job.sceneUnit;
    result.units.source = "setting";
    if (scene.unit && scene.unit->name != job.sceneUnit->name)
      log("warning: scene_units " + std::string(job.sceneUnit->name) + " overrides the scene file's own unit " +
          std::string(scene.unit->name));
  } else if (scene.unit) {
    result.units.scene = *scene.unit;
    result.units.source = "file";
  } else {
    result.units.scene = LengthUnit{"m", 1.0};
    result.units.source = "assumed";
  }
  {
    char text[512];
    std::snprintf(
        text, sizeof text,
        "refine %s (%zu patches)\n"
        "  solver %s, oracle %s, eps %g, samples %d, rays %llu, iterations <= %d + %d averaged (>= %llu rays per leaf),\n"
        "  min-area %g (relative), max-depth %d, seed %llu, threads %d",
        result.scenePath.string().c_str(), scene.patches.size(), std::string(solverName(job.solverKind)).c_str(),
        std::string(oracleName(options.oracle)).c_str(), options.epsilon, options.kernelSamples,
        static_cast<unsigned long long>(options.monteCarlo.rays), options.monteCarlo.iterations,
        options.monteCarlo.averagingIterations, static_cast<unsigned long long>(options.monteCarlo.raysPerLeaf), options.minArea,
        options.maxDepth, static_cast<unsigned long long>(options.seed), workerThreads(options.threads));
    log(text + std::string("\n  units: scene in ") + std::string(result.units.scene.name) +
        (result.units.source == "file"      ? " (from the scene file)"
         : result.units.source == "setting" ? " (scene_units)"
                                            : " (assumed: the scene names no unit; scene_units sets it)"));
  }
  result.seconds.read = seconds(start);

  auto t0 = std::chrono::steady_clock::now();
  const Visibility visibility(scene);
  result.seconds.build = seconds(t0);
  checkCancel();

  // With a display share, the solver gets that much less of the face budget and the display
  // refinement spends the rest where the picture is wrong. Without the vertex gather there is
  // no display refinement (below), so the solver gets the whole budget.
  RefineJob solverJob = job;
  // (A budget below the patch count stays as given, for solveMesh to refuse.)
  if (job.maxFaces && job.displayShare > 0 && job.vertexRays > 0 && *job.maxFaces >= scene.patches.size())
    solverJob.maxFaces = std::max<std::size_t>(scene.patches.size(),
                                               static_cast<std::size_t>(std::llround(*job.maxFaces * (1 - job.displayShare))));
  SolvedMesh solved = solveMesh(solverJob, scene, result.scenePath, visibility, options, callbacks);
  RadiosityMesh& mesh = *solved.mesh;
  result.stats = solved.solution.stats;
  result.faceBudget = std::move(solved.faceBudget);
  result.job = job;
  result.job.solver = options;
  result.job.epsilon = options.epsilon;
  if (scene.sky.maxComponent() > 0 && result.stats.skyPower <= 0)
    log("warning: the sky lights nothing: none of its " + std::to_string(result.stats.skyRays) +
        " rays left the scene (a closed scene, or every surface faces inwards)");
  if (result.stats.elementBudgetReached)
    log("warning: refinement stopped at the element budget of " + std::to_string(options.maxElements) +
        " elements (memory bound); the mesh is coarser than eps asks for");
  checkCancel();

  // The displayed radiosity at each vertex: gathered at the vertex itself (after the display
  // refinement, when asked for), or (vertex_rays 0) the area-weighted average of the leaves
  // around it.
  std::vector<Rgb> vertexRadiosity;
  if (job.vertexRays == 0 && job.displayShare > 0) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "note: no display refinement (display_share %g): it needs the vertex gather, and vertex_rays is 0",
                  job.displayShare);
    log(text);
  }
  const auto displayStart = std::chrono::steady_clock::now();
  if (job.vertexRays > 0) {
    const VertexGatherOptions gather = displayGatherOptions(job, options);
    if (job.displayShare > 0) {
      DisplayRefineOptions refine;
      refine.gather = gather;
      refine.targetLeaves =
          job.maxFaces ? *job.maxFaces : static_cast<std::size_t>(std::llround(mesh.leafCount() / (1 - job.displayShare)));
      // The element budget (memory bound) holds here too: a split adds 4 elements and 3 leaves.
      const std::size_t elementRoom = options.maxElements > mesh.elementCount() ? options.maxElements - mesh.elementCount() : 0;
      refine.targetLeaves = std::min(refine.targetLeaves, mesh.leafCount() + elementRoom / 4 * 3);
      refine.minChildArea = options.minArea * scene.totalArea();
      refine.maxDepth = options.maxDepth;
      DisplayRefineStats refineStats;
      vertexRadiosity = refineForDisplay(mesh, visibility, refine, &refineStats, callbacks.cancel);
      result.displayRefine = refineStats;
      result.stats.leaves = mesh.leafCount();
    } else {
      VertexGatherStats gatherStats;
      vertexRadiosity = gatherVertexRadiosity(mesh, visibility, gather, &gatherStats, callbacks.cancel);
      result.vertexGather = gatherStats;
    }
  }
  result.seconds.display = seconds(displayStart);
  if (result.faceBudget) {
    result.faceBudget->target = *job.maxFaces;
    result.faceBudget->faces = mesh.leafCount();
  }
  if (callbacks.solved) callbacks.solved(mesh, options);
  checkCancel();

  t0 = std::chrono::steady_clock::now();
  ExportMesh polygons = mesh.toExportMesh(vertexRadiosity);
  // With gathered vertex values, each leaf's (flat) radiosity becomes the mean of what is
  // displayed over it: a final gather, so flat and smooth outputs agree and the solver's
  // per-leaf noise leaves the flat colours too (Cornell box, seeds 1-4: flat error
  // 0.0681-0.0700 -> 0.0646-0.0667; README).
  if (!vertexRadiosity.empty()) mesh.storeDisplayedMeans(polygons);
  // Exposure from the leaf faces (emitters excluded); the export's faces come in the mesh's
  // face order.
  std::unique_ptr<bool[]> emitter(new bool[polygons.faceCount()]);
  std::size_t faceIndex = 0;
  for (auto fh : mesh.surface().faces()) emitter[faceIndex++] = mesh.material(mesh.elementOfFace(fh)).isEmitter();
  const std::span<const bool> emitterFlags(emitter.get(), polygons.faceCount());
  DisplayMapping display =
      job.exposure > 0 ? DisplayMapping{job.exposure} : DisplayMapping::automatic(polygons.faceRadiosity, emitterFlags);
  display.curve = job.tonemap;
  result.exposure = display.exposure;
  result.clippedAreaFraction = clippedAreaFraction(polygons, emitterFlags, display);
  result.aspect = aspectStats(polygons);
  {
    const double minChildArea = options.minArea * scene.totalArea();
    double floorArea = 0, leafArea = 0;
    for (ElementId e : mesh.leaves()) {
      leafArea += mesh.area(e);
      if (mesh.depth(e) >= options.maxDepth || !mesh.childrenAtLeast(e, minChildArea)) {
        ++result.leavesAtAreaFloor;
        floorArea += mesh.area(e);
      }
    }
    result.areaShareAtFloor = leafArea > 0 ? floorArea / leafArea : 0;
  }
  std::vector<std::uint32_t> faceTriangleStart;
  ExportMesh triangles = triangulated(polygons, job.simplify > 0 ? &faceTriangleStart : nullptr);
  // With simplify, every output and the error measurement get the simplified triangles: what
  // is measured is what is written.
  std::optional<SimplifiedMesh> simple;
  if (job.simplify > 0) {
    const auto ts = std::chrono::steady_clock::now();
    SimplifyOptions simplifyOptions;
    simplifyOptions.tolerance = job.simplify;
    simplifyOptions.display = display;
    SimplifyRecord record;
    record.tolerance = job.simplify;
    simple = simplified(triangles, simplifyOptions, &record.stats);
    record.seconds = seconds(ts);
    char text[200];
    std::snprintf(text, sizeof text,
                  "simplify: %zu -> %zu triangles (%.2fx fewer) within %g display levels, %zu boundary vertices kept",
                  record.stats.trianglesBefore, record.stats.trianglesAfter,
                  static_cast<double>(record.stats.trianglesBefore) /
                      static_cast<double>(std::max<std::size_t>(record.stats.trianglesAfter, 1)),
                  job.simplify, record.stats.lockedVertices);
    log(text);
    result.simplify = record;
  }
  const ExportMesh& shownPolygons = simple ? simple->mesh : polygons;
  const ExportMesh& shownTriangles = simple ? simple->mesh : triangles;
  result.facesWritten = simple ? shownTriangles.faceCount() : job.triangulate ? triangles.faceCount() : polygons.faceCount();
  WrittenFiles written;
  // The lightmap is baked once and shared by every output that uses it.
  std::optional<Lightmap> lightmap;
  std::vector<unsigned char> lightmapPng;
  if (!job.lightmap.empty()) {
    const auto tl = std::chrono::steady_clock::now();
    LightmapOptions lightmapOptions;
    lightmapOptions.texelSize = job.texelSize;
    lightmapOptions.threads = options.threads;
    lightmapOptions.vertexRadiosity = vertexRadiosity;
    lightmap = buildLightmap(mesh, lightmapOptions);
    const fs::path path(job.lightmap);
    createParent(path);
    ExrOptions exr;
    exr.floatBits = job.lightmapFloatBits;
    // The header says what the texels are and how to show them, so the EXR is usable without
    // the report: the exposure and curve of the PNG beside it, and which way v runs.
    char exposureText[32];
    std::snprintf(exposureText, sizeof exposureText, "%.17g", display.exposure);  // round-trips the double
    exr.attributes = {{"radmeshContent", "linear radiosity B per channel (radiance B/pi); unused texels 0"},
                      {"radmeshExposure", exposureText},
                      {"radmeshTonemap", std::string(toneCurveName(display.curve))},
                      {"radmeshDisplay", "8-bit sRGB = round(255 srgb(tonemap(exposure B / pi))), as in " +
                                             lightmapPngPath(path).filename().string()},
                      {"radmeshUvConvention",
                       "rows top first (lineOrder increasing y); UV (0,0) is the top-left corner, v grows down the rows (glTF); "
                       "OBJ vt = (u, 1 - v); a loader that puts row 0 at the bottom (three.js EXRLoader) needs flipY"}};
    writeExr(path, lightmap->width, lightmap->height, lightmap->texels, exr);
    written.paths.push_back(path);
    // The display PNG: each texel through the same mapping as the vertex colours, so the glb's
    // texture and the OBJ's map_Kd show what the PLY shows.
    std::vector<std::uint8_t> pixels(lightmap->texels.size());
    for (std::size_t t = 0; t + 2 < lightmap->texels.size(); t += 3) {
      const auto bytes = display.toSrgb8(Rgb(lightmap->texels[t], lightmap->texels[t + 1], lightmap->texels[t + 2]));
      std::copy(bytes.begin(), bytes.end(), pixels.begin() + static_cast<std::ptrdiff_t>(t));
    }
    lightmapPng = encodePng(lightmap->width, lightmap->height, pixels);
    {
      const fs::path pngPath = lightmapPngPath(path);
      AtomicFile png(pngPath, /*binary=*/true);
      png.stream().write(reinterpret_cast<const char*>(lightmapPng.data()), static_cast<std::streamsize>(lightmapPng.size()));
      png.commit();
      written.paths.push_back(pngPath);
    }
    // Half floats end at 65504: a brighter texel (an emitter of Ke 30000 has B = 94 248) would
    // be stored as 65504 without a word; say so, and how to keep it.
    const HalfOverflow overflow = halfOverflow(lightmap->texels);
    result.lightmap = LightmapRecord{.file = job.lightmap,
                                     .width = lightmap->width,
                                     .height = lightmap->height,
                                     .texelSize = lightmap->texelSize,
                                     .texelSizeAutomatic = job.texelSize == 0,
                                     .padding = lightmap->padding,
                                     .charts = lightmap->charts.size(),
                                     .chartTexels = lightmap->chartTexels,
                                     .gutterTexels = lightmap->gutterTexels,
                                     .seconds = seconds(tl),
                                     .floatBits = job.lightmapFloatBits,
                                     .largestRadiosity = overflow.largest,
                                     .clampedTexels = job.lightmapFloatBits == 16 ? overflow.texels : 0,
                                     .png = lightmapPngPath(job.lightmap).string()};
    if (result.lightmap->clampedTexels > 0) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "warning: lightmap %s: %llu texels have a radiosity above 65504, the largest half float (up to %g); "
                    "they are stored as 65504. lightmap_float 32 (--lightmap-float 32) keeps them",
                    job.lightmap.c_str(), static_cast<unsigned long long>(overflow.texels), overflow.largest);
      log(text);
    }
    char text[256];
    std::snprintf(text, sizeof text, "lightmap %dx%d texels, texel size %g (%s), %zu charts", lightmap->width, lightmap->height,
                  lightmap->texelSize, job.texelSize > 0 ? "given" : "automatic", lightmap->charts.size());
    log(text);
  }
  OutputContext context{.job = job, .polygons = shownPolygons, .triangles = shownTriangles, .display = display};
  if (lightmap) {
    context.lightmap = &*lightmap;
    context.lightmapPath = job.lightmap;
    context.lightmapPngPath = lightmapPngPath(job.lightmap);
    context.lightmapPng = std::move(lightmapPng);
  }
  for (const auto& out : job.outputs) {
    const fs::path path(out);
    createParent(path);
    const OutputFormat& format = formatOf(out);
    // The file's unit: the job's, else the format's own (glTF: metres), else the scene's.
    const LengthUnit fileUnit = job.outputInSceneUnit ? result.units.scene
                                : job.outputUnit      ? *job.outputUnit
                                                      : format.ownUnit.value_or(result.units.scene);
    // Metres per scene unit over metres per file unit: exactly 1 when they are the same unit.
    const double scale = fileUnit.name == result.units.scene.name ? 1.0 : result.units.scene.metres / fileUnit.metres;
    context.file.positionScale = scale;
    context.file.positionOffset = scene.origin;
    context.file.unit = std::string(fileUnit.name) + (result.units.source == "assumed" && scale == 1 ? " (assumed)" : "");
    result.units.outputs.push_back({out, std::string(fileUnit.name), scale});
    format.write(path, context);
    written.paths.push_back(path);
    if (lightmap && lowerExtension(out) == ".obj") written.paths.push_back(lightmapMtlPath(path));
  }
  result.seconds.write = seconds(t0);
  result.seconds.meshing = seconds(start);

  const fs::path cache = job.referenceCache.empty() ? defaultCacheDirectory() : fs::path(job.referenceCache);
  std::optional<Reference> present;
  if (!job.measureError && job.measureErrorIfCached) present = cachedReferenceIfPresent(scene, job.reference, cache);
  if (job.measureError || present) {
    bool cached = present.has_value();
    if (!present && !(present = cachedReferenceIfPresent(scene, job.reference, cache))) {
      // Minutes of work with nothing else on the screen: say what it is before it starts.
      const std::size_t probes = stratifiedProbes(scene, job.reference.probes, job.reference.minProbesPerPatch, job.reference.seed).size();
      log("reference: not cached; path tracing " + std::to_string(probes) + " probes x " +
          std::to_string(resolvedPathsPerProbe(job.reference, probes)) + " paths (once; then cached in " + cache.string() + ")");
    } else {
      cached = true;
    }
    const Reference reference = present ? std::move(*present) : cachedReference(scene, visibility, job.reference, cache, cached);
    log(std::string("reference: ") + (cached ? "cached" : "computed") + ", " + std::to_string(reference.probes.size()) +
        " probes x " + std::to_string(resolvedPathsPerProbe(job.reference, reference.probes.size())) + " paths");
    const RegionOptions regionOptions{.seed = job.reference.seed};
    const ProbeRegions regions = classifyProbes(scene, visibility, reference.probes, regionOptions);
    ErrorRecord record;
    if (simple) {
      // Each patch's surface id, through the triangles its leaves became.
      std::vector<std::uint32_t> patchSurface(mesh.patchCount(), 0);
      std::size_t f = 0;
      for (auto fh : mesh.surface().faces()) {
        if (faceTriangleStart[f] < faceTriangleStart[f + 1])
          patchSurface[mesh.patch(mesh.elementOfFace(fh))] = simple->inputTriangleSurface[faceTriangleStart[f]];
        ++f;
      }
      record.error = triangleMeshError(mesh, simple->mesh, simple->triangleSurface, patchSurface, reference, regions);
    } else {
      record.error = meshError(mesh, polygons, reference, regions);
    }
    record.reference = {reference.probes.size(), resolvedPathsPerProbe(job.reference, reference.probes.size()), reference.rays,
                        reference.seconds, cached};
    record.edgeBand = regions.edgeBand;
    record.emitterSamples = regionOptions.emitterSamples;
    record.surfaces = surfaceMeans(mesh, reference, record.error.gouraudAtProbes);
    if (job.discretisationLines != 0 && job.measureError) {
      // Δ = (Ic − Id)/Ic from global lines (eval/discretisation.h). Automatic count: Id's
      // plug-in bias grows with the leaf pairs per line; on the Cornell box 16 M lines (~7 s)
      // kept it under 10 % of Ic − Id at 1000 leaves, not at 2000 ("reliable" says which).
      const std::uint64_t lines = job.discretisationLines > 0
                                      ? static_cast<std::uint64_t>(job.discretisationLines)
                                      : std::clamp<std::uint64_t>(8000 * mesh.leafCount(), 1'000'000, 16'000'000);
      const auto startDelta = std::chrono::steady_clock::now();
      DiscretisationRecord delta;
      delta.estimate = estimateDiscretisation(mesh, visibility, lines, job.reference.seed);
      delta.reliable = delta.estimate.biasBits < 0.1 * (delta.estimate.continuousMI - delta.estimate.discreteMICorrected);
      delta.seconds = seconds(startDelta);
      record.discretisation = delta;
    }
    result.error = std::move(record);
  }
  result.peakResidentBytes = peakResidentBytes();
  result.seconds.total = seconds(start);
  if (!job.report.empty()) {
    const fs::path path(job.report);
    createParent(path);
    AtomicFile file(path, false);
    file.stream() << reportJson(result).dump(2) << '\n';
    file.commit();
  }
  if (requests.keepPolygons) result.polygons = simple ? std::move(simple->mesh) : std::move(polygons);
  written.keep = true;
  return result;
}

}  // namespace radmesh::app
