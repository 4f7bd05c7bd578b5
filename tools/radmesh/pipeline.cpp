// The refine pipeline shared by `refine` and `batch`.
#include "pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include <sys/resource.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/discretisation.h"
#include "eval/error.h"
#include "eval/reference_cache.h"
#include "io/exr_writer.h"
#include "io/gltf_writer.h"
#include "io/writers.h"
#include "scene/obj_reader.h"
#include "scene_lookup.h"
#include "solver/face_budget.h"
#include "solver/gathering.h"
#include "surface/triangulate.h"
#include "terminal.h"
#include "visibility/visibility.h"

namespace radmesh::cli {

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

/// One output format: its extension and the function that writes it atomically.
struct OutputFormat {
  const char* extension;
  void (*write)(const fs::path& path, const OutputContext& context);
};

void writePlyOutput(const fs::path& path, const OutputContext& c) {
  writePly(path, c.job.triangulate ? c.triangles : c.polygons, c.display);
}
void writeObjOutput(const fs::path& path, const OutputContext& c) {
  if (c.lightmap) {
    // With a lightmap: the chart-split triangles with vt, and an MTL whose map_Kd names the
    // EXR relative to the OBJ (so the pair can be moved together).
    const fs::path objDirectory = fs::absolute(path).lexically_normal().parent_path();
    fs::path reference = fs::absolute(c.lightmapPath).lexically_normal().lexically_relative(objDirectory);
    if (reference.empty()) reference = fs::absolute(c.lightmapPath);
    writeObjWithLightmap(path, c.lightmap->mesh, c.display, reference.generic_string());
    return;
  }
  writeObj(path, c.job.triangulate ? c.triangles : c.polygons, c.display);
}
// glTF is for GPUs: always the crack-free triangles, whatever --triangulate says. With a
// lightmap, its triangle mesh (vertices split per chart, lightmapUv with (0,0) at the image's
// top-left, glTF's convention) so TEXCOORD_1 addresses the EXR's texels.
void writeGlbOutput(const fs::path& path, const OutputContext& c) {
  writeGlb(path, c.lightmap ? c.lightmap->mesh : c.triangles, c.display);
}

/// The formats `-o` accepts. Add a format here (and to supportedOutputExtensions' help text).
constexpr OutputFormat kOutputFormats[] = {
    {".ply", writePlyOutput},
    {".obj", writeObjOutput},
    {".glb", writeGlbOutput},
};

const OutputFormat& formatOf(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const auto& format : kOutputFormats)
    if (ext == format.extension) return format;
  std::string allowed;
  for (const auto& format : kOutputFormats) allowed += std::string(allowed.empty() ? "" : ", ") + format.extension;
  throw std::invalid_argument("output '" + path + "': unknown format '" + ext + "' (allowed: " + allowed + ")");
}

/// Refuses an output path that cannot become a file: an existing directory, or a parent that
/// exists but is not a directory. Missing parent directories are fine (they are created).
void checkOutputPath(const std::string& out) {
  std::error_code ec;
  const fs::path path(out);
  if (fs::is_directory(path, ec)) throw InputError(out, 0, "output path is a directory; give a file name such as " + out + "/mesh.ply");
  for (fs::path parent = path.parent_path(); !parent.empty(); parent = parent.parent_path()) {
    if (fs::exists(parent, ec)) {
      if (!fs::is_directory(parent, ec)) throw InputError(out, 0, "cannot create the output: '" + parent.string() + "' is not a directory");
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

nlohmann::json metricsReport(const ErrorMetrics& m, double noise) {
  // The reference's own noise adds to the squared error in quadrature (independent errors);
  // subtracting it gives an unbiased estimate of the mesh's squared error.
  const double corrected = std::sqrt(std::max(0.0, m.relativeL2Luminance * m.relativeL2Luminance - noise * noise));
  return {{"rel_l2_luminance", m.relativeL2Luminance},
          {"rel_l2_luminance_noise_corrected", corrected},
          {"rel_l2_rgb", {m.relativeL2[0], m.relativeL2[1], m.relativeL2[2]}},
          {"p95_luminance", m.percentile95}};
}

/// Per region: probe count, area, the reference noise over it and the flat/Gouraud metrics.
nlohmann::json regionsReport(const MeshError& e) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, r] : e.regions)
    out[name] = {{"probes", r.probes},
                 {"area", r.area},
                 {"reference_noise", r.referenceNoise},
                 {"flat", metricsReport(r.flat, r.referenceNoise)},
                 {"gouraud", metricsReport(r.gouraud, r.referenceNoise)}};
  return out;
}

nlohmann::json errorReport(const MeshError& e, const Reference& reference, bool cached) {
  return {{"flat", metricsReport(e.flat, e.referenceNoise)},
          {"gouraud", metricsReport(e.gouraud, e.referenceNoise)},
          {"reference_noise", e.referenceNoise},
          {"reference", {{"probes", reference.probes.size()}, {"rays", reference.rays}, {"seconds", reference.seconds}, {"cached", cached}}},
          {"regions", regionsReport(e)}};
}

/// The process's peak resident memory so far (getrusage; Linux reports kilobytes).
long long peakResidentBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return -1;
  return static_cast<long long>(usage.ru_maxrss) * 1024;
}

void createParent(const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
}

/// One solve with the job's solver (checkJob has checked its name).
Solution runSolver(const RefineJob& job, RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                   const ProgressCallback& progress) {
  if (job.solverName == "gather") return solveGathering(mesh, visibility, options, progress);
  return solveHierarchicalMonteCarlo(mesh, visibility, options, progress);
}

/// A solved mesh; with a face budget, the best trial and the search's record.
struct SolvedMesh {
  std::unique_ptr<RadiosityMesh> mesh;
  Solution solution;
  nlohmann::json faceBudget;  ///< null without a face budget
};

/// Solves once, or searches ε for job.maxFaces (options.epsilon becomes the chosen ε). Every
/// trial is a fresh mesh with the same settings, so the best trial is the final mesh: it is
/// kept rather than solved again.
SolvedMesh solveMesh(const RefineJob& job, const Scene& scene, const fs::path& scenePath, const Visibility& visibility,
                     SolverOptions& options, const JobCallbacks& callbacks) {
  SolvedMesh best;
  if (!job.maxFaces) {
    best.mesh = std::make_unique<RadiosityMesh>(scene);
    best.solution = runSolver(job, *best.mesh, visibility, options, callbacks.progress);
    return best;
  }
  const std::size_t target = *job.maxFaces;
  if (target < scene.patches.size())
    throw InputError(scenePath.string(), 0,
                     "--max-faces " + std::to_string(target) + " is below the scene's " + std::to_string(scene.patches.size()) +
                         " patches: even the unrefined mesh has more faces");
  FaceBudgetOptions budget;
  budget.target = target;
  budget.initialEpsilon = std::clamp(options.epsilon, budget.minEpsilon, budget.maxEpsilon);
  const auto start = std::chrono::steady_clock::now();
  SolvedMesh current;
  const FaceBudgetResult result = findFaceBudgetEpsilon(
      budget,
      [&](double eps) {
        SolverOptions trial = options;
        trial.epsilon = eps;
        current.mesh = std::make_unique<RadiosityMesh>(scene);
        current.solution = runSolver(job, *current.mesh, visibility, trial, callbacks.progress);
        const std::size_t leaves = current.mesh->leafCount();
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
                     "--max-faces " + std::to_string(target) + ": no eps up to " + std::to_string(budget.maxEpsilon) +
                         " gives that few faces (fewest: " + std::to_string(fewest) + ")");
  }
  options.epsilon = result.trials[*result.best].epsilon;
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : result.trials) trials.push_back({{"eps", t.epsilon}, {"faces", t.faces}});
  best.faceBudget = {{"target", target},
                     {"eps", options.epsilon},
                     {"faces", result.trials[*result.best].faces},
                     {"trials", std::move(trials)},
                     {"seconds", seconds(start)}};
  return best;
}

}  // namespace

std::vector<std::string> supportedOutputExtensions() {
  std::vector<std::string> result;
  for (const auto& format : kOutputFormats) result.emplace_back(format.extension);
  return result;
}

SolverOptions checkJob(const RefineJob& job) {
  SolverOptions options = job.solver;
  options.oracle = oracleFromName(job.oracle);
  options.epsilon = job.epsilon ? *job.epsilon : defaultEpsilon(options.oracle);
  validate(options);
  if (job.solverName != "hmc" && job.solverName != "gather")
    throw std::invalid_argument("--solver must be hmc or gather (got \"" + job.solverName + "\")");
  if (job.maxFaces && *job.maxFaces < 1) throw std::invalid_argument("--max-faces must be at least 1");
  if (job.outputs.empty()) throw std::invalid_argument("no output: give at least one -o FILE");
  for (const auto& out : job.outputs) formatOf(out);
  // Every output must be writable as a file before the (possibly long) solve starts.
  std::vector<std::string> targets = job.outputs;
  if (!job.report.empty()) targets.push_back(job.report);
  if (!(job.texelSize >= 0) || !std::isfinite(job.texelSize))
    throw std::invalid_argument("--texel-size must be a finite number > 0 (0: automatic)");
  if (job.texelSize > 0 && job.lightmap.empty()) throw std::invalid_argument("--texel-size needs --lightmap FILE.exr");
  if (!job.lightmap.empty()) {
    if (lowerExtension(job.lightmap) != ".exr")
      throw std::invalid_argument("--lightmap '" + job.lightmap + "': the lightmap is an OpenEXR file, give a name ending in .exr");
    std::vector<std::string> extra{job.lightmap};
    for (const auto& out : job.outputs)
      if (lowerExtension(out) == ".obj") extra.push_back(lightmapMtlPath(out).string());
    // The EXR and the MTLs must not overwrite another output or each other.
    for (const auto& file : extra) {
      for (const auto& other : targets)
        if (fs::path(file).lexically_normal() == fs::path(other).lexically_normal())
          throw std::invalid_argument("output '" + file + "' would be written twice (an OBJ with --lightmap also writes its .mtl)");
      targets.push_back(file);
    }
  }
  for (const auto& out : targets) checkOutputPath(out);
  return options;
}

nlohmann::json runJob(const RefineJob& job, const JobCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  SolverOptions options = checkJob(job);  // with --max-faces, its epsilon becomes the chosen one
  auto log = [&](const std::string& line) {
    if (callbacks.log) callbacks.log(line);
  };

  const fs::path scenePath = resolveScene(job.scene);
  const Scene scene = readObj(scenePath);
  for (const auto& warning : scene.warnings) log("warning: " + warning);
  {
    const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : std::thread::hardware_concurrency();
    char text[512];
    std::snprintf(text, sizeof text,
                  "refine %s (%zu patches)\n"
                  "  solver %s, oracle %s, eps %g, samples %d, rays %llu, iterations <= %d + %d averaged,\n"
                  "  min-area %g (relative), max-depth %d, seed %llu, threads %u",
                  scenePath.string().c_str(), scene.patches.size(), job.solverName.c_str(), job.oracle.c_str(), options.epsilon, options.kernelSamples,
                  static_cast<unsigned long long>(options.rays), options.iterations, options.averagingIterations, options.minArea,
                  options.maxDepth, static_cast<unsigned long long>(options.seed), threads);
    log(text);
  }
  const double secondsRead = seconds(start);

  auto t0 = std::chrono::steady_clock::now();
  const Visibility visibility(scene);
  const double secondsBuild = seconds(t0);

  const SolvedMesh solved = solveMesh(job, scene, scenePath, visibility, options, callbacks);
  const RadiosityMesh& mesh = *solved.mesh;
  const Solution& solution = solved.solution;
  if (callbacks.solved) callbacks.solved(mesh, options);
  const SolverStats& s = solution.stats;
  if (s.elementBudgetReached)
    log("warning: refinement stopped at the element budget of " + std::to_string(options.maxElements) +
        " elements (memory bound); the mesh is coarser than eps asks for");

  t0 = std::chrono::steady_clock::now();
  const ExportMesh polygons = mesh.toExportMesh();
  // Exposure from the leaf faces (emitters excluded); the export's faces come in the mesh's
  // face order.
  std::unique_ptr<bool[]> emitter(new bool[polygons.faceCount()]);
  std::size_t faceIndex = 0;
  for (auto fh : mesh.surface().faces()) emitter[faceIndex++] = mesh.material(mesh.elementOfFace(fh)).isEmitter();
  const DisplayMapping display =
      job.exposure > 0 ? DisplayMapping{job.exposure}
                       : DisplayMapping::automatic(polygons.faceRadiosity, std::span<const bool>(emitter.get(), polygons.faceCount()));
  const ExportMesh triangles = triangulated(polygons);
  WrittenFiles written;
  // The lightmap is baked once and shared by every output that uses it.
  std::optional<Lightmap> lightmap;
  double secondsLightmap = 0;
  if (!job.lightmap.empty()) {
    const auto tl = std::chrono::steady_clock::now();
    LightmapOptions lightmapOptions;
    lightmapOptions.texelSize = job.texelSize;
    lightmapOptions.threads = options.threads;
    lightmap = buildLightmap(mesh, lightmapOptions);
    const fs::path path(job.lightmap);
    createParent(path);
    writeExr(path, lightmap->width, lightmap->height, lightmap->texels);
    written.paths.push_back(path);
    secondsLightmap = seconds(tl);
    char text[256];
    std::snprintf(text, sizeof text, "lightmap %dx%d texels, texel size %g (%s), %zu charts", lightmap->width, lightmap->height,
                  lightmap->texelSize, job.texelSize > 0 ? "given" : "automatic", lightmap->charts.size());
    log(text);
  }
  OutputContext context{job, mesh, polygons, triangles, display, nullptr, {}};
  if (lightmap) {
    context.lightmap = &*lightmap;
    context.lightmapPath = job.lightmap;
  }
  for (const auto& out : job.outputs) {
    const fs::path path(out);
    createParent(path);
    formatOf(out).write(path, context);
    written.paths.push_back(path);
    if (lightmap && lowerExtension(out) == ".obj") written.paths.push_back(lightmapMtlPath(path));
  }
  const double secondsWrite = seconds(t0);

  nlohmann::json report = {
      {"scene", scenePath.string()},
      {"scene_name", scene.name},
      {"settings",
       {{"solver", job.solverName}, {"oracle", job.oracle}, {"eps", options.epsilon}, {"samples", options.kernelSamples}, {"rays", options.rays},
        {"iterations", options.iterations}, {"average", options.averagingIterations}, {"min_area", options.minArea},
        {"max_depth", options.maxDepth}, {"seed", options.seed}, {"threads", options.threads},
        {"triangulate", job.triangulate}, {"exposure", job.exposure}}},
      {"counts",
       {{"patches", scene.patches.size()}, {"radiosity_rays", s.radiosityRays}, {"oracle_evaluations", s.oracleEvaluations},
        {"oracle_shadow_rays", s.oracleShadowRays}, {"splits", s.splits}, {"leaves", s.leaves}, {"iterations", s.iterations},
        {"links", s.links}, {"faces_written", job.triangulate ? triangles.faceCount() : polygons.faceCount()}, {"bytes_per_leaf", s.bytesPerLeaf}}},
      {"power", {{"threshold", s.threshold}, {"emitted", s.emittedPower}, {"unshot_left", s.unshotPowerLeft}}},
      {"element_budget", {{"max_elements", options.maxElements}, {"reached", s.elementBudgetReached}}},
      {"seconds",
       {{"read", secondsRead}, {"build", secondsBuild}, {"trace", s.secondsTrace}, {"oracle", s.secondsOracle},
        {"refine", s.secondsRefine}, {"solve", s.secondsTotal}, {"write", secondsWrite}, {"total", seconds(start)}}},
      {"exposure", display.exposure},
      {"peak_rss_bytes", peakResidentBytes()},
      {"outputs", job.outputs}};
  if (lightmap) {
    report["settings"]["texel_size"] = job.texelSize;
    report["lightmap"] = {{"file", job.lightmap},
                          {"width", lightmap->width},
                          {"height", lightmap->height},
                          {"texel_size", lightmap->texelSize},
                          {"texel_size_automatic", job.texelSize == 0},
                          {"padding", lightmap->padding},
                          {"charts", lightmap->charts.size()},
                          {"chart_texels", lightmap->chartTexels},
                          {"gutter_texels", lightmap->gutterTexels},
                          {"seconds", secondsLightmap}};
  }
  if (job.maxFaces) {
    report["settings"]["max_faces"] = *job.maxFaces;
    report["face_budget"] = solved.faceBudget;
  }
  if (job.measureError) {
    const fs::path cache = job.referenceCache.empty() ? defaultCacheDirectory() : fs::path(job.referenceCache);
    bool cached = false;
    const Reference reference = cachedReference(scene, visibility, job.reference, cache, cached);
    log(std::string("reference: ") + (cached ? "cached" : "computed") + ", " + std::to_string(reference.probes.size()) + " probes");
    const ProbeRegions regions = classifyProbes(scene, visibility, reference.probes, RegionOptions{.seed = job.reference.seed});
    report["error"] = errorReport(meshError(mesh, polygons, reference, regions), reference, cached);
    report["error"]["regions_settings"] = {{"edge_band", regions.edgeBand}, {"emitter_samples", RegionOptions{}.emitterSamples}};
  }
  if (job.measureError && job.discretisationLines != 0) {
    // Δ = (Ic − Id)/Ic from global lines (eval/discretisation.h). Automatic count: Id's plug-in
    // bias grows with the leaf pairs per line; on the Cornell box 16 M lines (~7 s) kept it
    // under 10 % of Ic − Id at 1000 leaves, not at 2000 ("reliable" says which).
    const std::uint64_t lines = job.discretisationLines > 0
                                    ? static_cast<std::uint64_t>(job.discretisationLines)
                                    : std::clamp<std::uint64_t>(8000 * mesh.leafCount(), 1'000'000, 16'000'000);
    const auto startDelta = std::chrono::steady_clock::now();
    const DiscretisationEstimate delta = estimateDiscretisation(mesh, visibility, lines, job.reference.seed);
    const double gap = delta.continuousMI - delta.discreteMICorrected;
    report["error"]["discretisation"] = {{"delta", delta.error},
                                         {"reliable", delta.biasBits < 0.1 * gap},
                                         {"bias_correction_bits", delta.biasBits},
                                         {"delta_uncorrected", delta.errorUncorrected},
                                         {"continuous_mi_bits", delta.continuousMI},
                                         {"discrete_mi_bits", delta.discreteMICorrected},
                                         {"discrete_mi_plugin_bits", delta.discreteMI},
                                         {"lines", delta.lines},
                                         {"segments", delta.segments},
                                         {"leaf_pairs", delta.leafPairs},
                                         {"seconds", seconds(startDelta)}};
  }
  if (!job.report.empty()) {
    const fs::path path(job.report);
    createParent(path);
    AtomicFile file(path, false);
    file.stream() << report.dump(2) << '\n';
    file.commit();
  }
  written.keep = true;
  return report;
}

JobCallbacks consoleCallbacks(ProgressLine& progressLine) {
  JobCallbacks callbacks;
  callbacks.log = [&progressLine](const std::string& line) {
    progressLine.finish();
    std::fprintf(stderr, "radmesh: %s\n", line.c_str());
  };
  callbacks.progress = [&progressLine](int it, int planned, std::size_t leaves) {
    progressLine.update("  iteration " + std::to_string(it) + " (at most " + std::to_string(planned) + "): " +
                        std::to_string(leaves) + " leaves");
  };
  return callbacks;
}

}  // namespace radmesh::cli
