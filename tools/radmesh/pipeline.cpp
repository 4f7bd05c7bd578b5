// The refine pipeline shared by `refine` and `batch`.
#include "pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/gltf_writer.h"
#include "io/writers.h"
#include "scene/obj_reader.h"
#include "scene_lookup.h"
#include "solver/face_budget.h"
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
  writeObj(path, c.job.triangulate ? c.triangles : c.polygons, c.display);
}
// glTF is for GPUs: always the crack-free triangles, whatever --triangulate says. (When a
// lightmap is written, its triangle mesh — vertices split per chart, lightmapUv filled — is
// the one to pass here, so TEXCOORD_1 matches the texture.)
void writeGlbOutput(const fs::path& path, const OutputContext& c) { writeGlb(path, c.triangles, c.display); }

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

void createParent(const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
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
    best.solution = solveHierarchicalMonteCarlo(*best.mesh, visibility, options, callbacks.progress);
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
        current.solution = solveHierarchicalMonteCarlo(*current.mesh, visibility, trial, callbacks.progress);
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
  if (job.maxFaces && *job.maxFaces < 1) throw std::invalid_argument("--max-faces must be at least 1");
  if (job.outputs.empty()) throw std::invalid_argument("no output: give at least one -o FILE");
  for (const auto& out : job.outputs) formatOf(out);
  // Every output must be writable as a file before the (possibly long) solve starts.
  std::vector<std::string> targets = job.outputs;
  if (!job.report.empty()) targets.push_back(job.report);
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
                  "  oracle %s, eps %g, samples %d, rays %llu, iterations <= %d + %d averaged,\n"
                  "  min-area %g (relative), max-depth %d, seed %llu, threads %u",
                  scenePath.string().c_str(), scene.patches.size(), job.oracle.c_str(), options.epsilon, options.kernelSamples,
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
  const SolverStats& s = solution.stats;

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
  const OutputContext context{job, mesh, polygons, triangles, display};
  WrittenFiles written;
  for (const auto& out : job.outputs) {
    const fs::path path(out);
    createParent(path);
    formatOf(out).write(path, context);
    written.paths.push_back(path);
  }
  const double secondsWrite = seconds(t0);

  nlohmann::json report = {
      {"scene", scenePath.string()},
      {"scene_name", scene.name},
      {"settings",
       {{"oracle", job.oracle}, {"eps", options.epsilon}, {"samples", options.kernelSamples}, {"rays", options.rays},
        {"iterations", options.iterations}, {"average", options.averagingIterations}, {"min_area", options.minArea},
        {"max_depth", options.maxDepth}, {"seed", options.seed}, {"threads", options.threads},
        {"triangulate", job.triangulate}, {"exposure", job.exposure}}},
      {"counts",
       {{"patches", scene.patches.size()}, {"radiosity_rays", s.radiosityRays}, {"oracle_evaluations", s.oracleEvaluations},
        {"oracle_shadow_rays", s.oracleShadowRays}, {"splits", s.splits}, {"leaves", s.leaves}, {"iterations", s.iterations},
        {"faces_written", job.triangulate ? triangles.faceCount() : polygons.faceCount()}, {"bytes_per_leaf", s.bytesPerLeaf}}},
      {"power", {{"threshold", s.threshold}, {"emitted", s.emittedPower}, {"unshot_left", s.unshotPowerLeft}}},
      {"seconds",
       {{"read", secondsRead}, {"build", secondsBuild}, {"trace", s.secondsTrace}, {"oracle", s.secondsOracle},
        {"refine", s.secondsRefine}, {"solve", s.secondsTotal}, {"write", secondsWrite}, {"total", seconds(start)}}},
      {"exposure", display.exposure},
      {"outputs", job.outputs}};
  if (job.maxFaces) {
    report["settings"]["max_faces"] = *job.maxFaces;
    report["face_budget"] = solved.faceBudget;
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

}  // namespace radmesh::cli
