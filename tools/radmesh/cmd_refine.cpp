// `radmesh refine`: scene -> hierarchical Monte Carlo radiosity with an oracle -> lit mesh files.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/writers.h"
#include "mesh/radiosity_mesh.h"
#include "scene/obj_reader.h"
#include "scene_lookup.h"
#include "solver/hierarchical_mc.h"
#include "terminal.h"
#include "visibility/visibility.h"

namespace radmesh::cli {

namespace fs = std::filesystem;

namespace {

struct RefineArguments {
  std::string scene;
  std::vector<std::string> outputs;
  std::string oracle = "mi";
  std::string report;
  double exposure = 0;  // 0: automatic
  std::optional<double> epsilon;  // unset: the oracle's default
  bool triangulate = false;
  bool quiet = false;
  SolverOptions solver;
};

enum class Format { Ply, Obj };

Format formatOf(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".ply" || ext == ".PLY") return Format::Ply;
  if (ext == ".obj" || ext == ".OBJ") return Format::Obj;
  throw std::invalid_argument("output '" + path + "': unknown format '" + ext + "' (allowed: .ply, .obj)");
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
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

int runRefine(const RefineArguments& args) {
  const auto start = std::chrono::steady_clock::now();
  SolverOptions options = args.solver;
  options.oracle = oracleFromName(args.oracle);
  options.epsilon = args.epsilon ? *args.epsilon : defaultEpsilon(options.oracle);
  validate(options);
  for (const auto& out : args.outputs) formatOf(out);  // usage errors before any work
  // Every output must be writable as a file before the (possibly long) solve starts.
  std::vector<std::string> targets = args.outputs;
  if (!args.report.empty()) targets.push_back(args.report);
  for (const auto& out : targets) checkOutputPath(out);

  const fs::path scenePath = resolveScene(args.scene);
  const Scene scene = readObj(scenePath);
  if (!args.quiet) {
    for (const auto& warning : scene.warnings) std::fprintf(stderr, "radmesh: warning: %s\n", warning.c_str());
    const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : std::thread::hardware_concurrency();
    std::fprintf(stderr,
                 "radmesh refine %s (%zu patches)\n"
                 "  oracle %s, eps %g, samples %d, rays %llu, iterations <= %d + %d averaged,\n"
                 "  min-area %g (relative), max-depth %d, seed %llu, threads %u\n",
                 scenePath.string().c_str(), scene.patches.size(), args.oracle.c_str(), options.epsilon,
                 options.kernelSamples, static_cast<unsigned long long>(options.rays), options.iterations,
                 options.averagingIterations, options.minArea, options.maxDepth,
                 static_cast<unsigned long long>(options.seed), threads);
  }
  const double secondsRead = seconds(start);

  auto t0 = std::chrono::steady_clock::now();
  const Visibility visibility(scene);
  RadiosityMesh mesh(scene);
  const double secondsBuild = seconds(t0);

  ProgressLine progressLine(!args.quiet);
  const Solution solution = solveHierarchicalMonteCarlo(mesh, visibility, options, [&](int it, int planned, std::size_t leaves) {
    progressLine.update("  iteration " + std::to_string(it) + " (at most " + std::to_string(planned) + "): " +
                        std::to_string(leaves) + " leaves");
  });
  progressLine.finish();
  const SolverStats& s = solution.stats;

  t0 = std::chrono::steady_clock::now();
  ExportMesh exported = mesh.toExportMesh();
  // Exposure from the leaf faces (emitters excluded), before any triangulation; the export's
  // faces come in the mesh's face order.
  std::unique_ptr<bool[]> emitter(new bool[exported.faceCount()]);
  std::size_t faceIndex = 0;
  for (auto fh : mesh.surface().faces()) emitter[faceIndex++] = mesh.material(mesh.elementOfFace(fh)).isEmitter();
  const DisplayMapping display =
      args.exposure > 0 ? DisplayMapping{args.exposure}
                        : DisplayMapping::automatic(exported.faceRadiosity, std::span<const bool>(emitter.get(), exported.faceCount()));
  if (args.triangulate) exported = triangulated(exported);
  WrittenFiles written;
  for (const auto& out : args.outputs) {
    const fs::path path(out);
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    if (formatOf(out) == Format::Ply) writePly(path, exported, display);
    else writeObj(path, exported, display);
    written.paths.push_back(path);
  }
  const double secondsWrite = seconds(t0);

  nlohmann::json report = {
      {"scene", scenePath.string()},
      {"settings",
       {{"oracle", args.oracle}, {"eps", options.epsilon}, {"samples", options.kernelSamples}, {"rays", options.rays},
        {"iterations", options.iterations}, {"average", options.averagingIterations}, {"min_area", options.minArea},
        {"max_depth", options.maxDepth}, {"seed", options.seed}, {"threads", options.threads}}},
      {"counts",
       {{"patches", scene.patches.size()}, {"radiosity_rays", s.radiosityRays}, {"oracle_evaluations", s.oracleEvaluations},
        {"oracle_shadow_rays", s.oracleShadowRays}, {"splits", s.splits}, {"leaves", s.leaves}, {"iterations", s.iterations},
        {"faces_written", exported.faceCount()}, {"bytes_per_leaf", s.bytesPerLeaf}}},
      {"power", {{"threshold", s.threshold}, {"emitted", s.emittedPower}, {"unshot_left", s.unshotPowerLeft}}},
      {"seconds",
       {{"read", secondsRead}, {"build", secondsBuild}, {"trace", s.secondsTrace}, {"oracle", s.secondsOracle},
        {"refine", s.secondsRefine}, {"solve", s.secondsTotal}, {"write", secondsWrite}, {"total", seconds(start)}}},
      {"exposure", display.exposure},
      {"outputs", args.outputs}};
  if (!args.report.empty()) {
    const fs::path path(args.report);
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    AtomicFile file(path, false);
    file.stream() << report.dump(2) << '\n';
    file.commit();
  }
  written.keep = true;

  if (!args.quiet) {
    std::printf("%s: %llu leaves from %zu patches (%llu splits)\n", scene.name.c_str(),
                static_cast<unsigned long long>(s.leaves), scene.patches.size(), static_cast<unsigned long long>(s.splits));
    std::printf("  radiosity rays %llu, oracle evaluations %llu, oracle shadow rays %llu, iterations %d\n",
                static_cast<unsigned long long>(s.radiosityRays), static_cast<unsigned long long>(s.oracleEvaluations),
                static_cast<unsigned long long>(s.oracleShadowRays), s.iterations);
    std::printf("  time: read %.3f s, build %.3f s, solve %.3f s (trace %.3f, oracle %.3f, refine %.3f), write %.3f s\n",
                secondsRead, secondsBuild, s.secondsTotal, s.secondsTrace, s.secondsOracle, s.secondsRefine, secondsWrite);
    std::printf("  %.2f M radiosity rays/s over the solve; %.0f bytes per leaf\n",
                s.secondsTotal > 0 ? static_cast<double>(s.radiosityRays) / s.secondsTotal * 1e-6 : 0.0, s.bytesPerLeaf);
    for (const auto& out : args.outputs) std::printf("  wrote %s\n", out.c_str());
  }
  return 0;
}

}  // namespace

CommandRunner addRefineCommand(CLI::App& app) {
  auto args = std::make_shared<RefineArguments>();
  CLI::App* cmd = app.add_subcommand("refine",
                                     "Solve the scene's radiosity, refining its surfaces with an oracle, and write the lit mesh.\n"
                                     "SCENE is an OBJ file (with its MTL; Kd = reflectance, Ke = emitted radiance) or a built-in\n"
                                     "scene name: cornell-box, cube-room, ...");
  cmd->add_option("SCENE", args->scene, "OBJ file or built-in scene name")->required();
  cmd->add_option("-o,--output", args->outputs, "Output mesh; format from the extension: .ply (binary, uchar colours +\n"
                                               "linear float radiosity) or .obj (v x y z r g b). Repeat for several.")
      ->required();
  cmd->add_option("--oracle", args->oracle, "Refinement oracle: power (eq. 1), smooth (eq. 2) or mi (mutual information, eq. 15)")
      ->check(CLI::IsMember({"power", "smooth", "mi"}))
      ->capture_default_str();
  cmd->add_option("--eps", args->epsilon,
                  "Refine when an interaction's error exceeds eps x the strongest emitter's power (mi, power)\n"
                  "or radiosity (smooth). Default per oracle: mi 1e-4, power 5e-4, smooth 1e-3");
  cmd->add_option("--samples", args->solver.kernelSamples, "Kernel samples (shadow rays) per oracle evaluation (smooth, mi)")
      ->capture_default_str();
  cmd->add_option("--rays", args->solver.rays, "Radiosity rays of the first iteration; later ones scale with the unshot power")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--iterations", args->solver.iterations, "Most incremental (unshot power) iterations")->capture_default_str();
  cmd->add_option("--average", args->solver.averagingIterations,
                  "Regular Jacobi iterations averaged in after the incremental ones (lower noise)")
      ->capture_default_str();
  cmd->add_option("--min-area", args->solver.minArea, "Smallest element area, relative to the total scene area")->capture_default_str();
  cmd->add_option("--max-depth", args->solver.maxDepth, "Deepest quadtree level below an input patch")->capture_default_str();
  cmd->add_option("--seed", args->solver.seed, "Random seed; the same seed gives the same output for any thread count")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--threads", args->solver.threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--exposure", args->exposure, "Display exposure for 8-bit colours (0: automatic, 95th percentile -> white)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0;
            if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < 0)
              return "must be a finite number >= 0 (0: automatic), got '" + text + "'";
            return {};
          },
          "NUMBER >= 0"))
      ->capture_default_str();
  cmd->add_flag("--triangulate", args->triangulate, "Write triangles only, keeping T-vertices (crack-free on a GPU)");
  cmd->add_option("--report", args->report, "Write a JSON report (settings, counts, times) to this file");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runRefine(*args); };
}

}  // namespace radmesh::cli
