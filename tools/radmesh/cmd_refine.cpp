// `radmesh refine`: scene -> hierarchical Monte Carlo radiosity with an oracle -> lit mesh files.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "count_notation.h"
#include "pipeline.h"
#include "terminal.h"

namespace radmesh::cli {

namespace {

struct RefineArguments {
  RefineJob job;
  bool quiet = false;
};

int runRefine(const RefineArguments& args) {
  ProgressLine progressLine(!args.quiet);
  const nlohmann::json report = runJob(args.job, args.quiet ? JobCallbacks{} : consoleCallbacks(progressLine));
  progressLine.finish();
  if (args.quiet) return 0;

  const auto& c = report["counts"];
  const auto& t = report["seconds"];
  const double solve = t["solve"].get<double>();
  std::printf("%s: %llu leaves from %llu patches (%llu splits)\n", report["scene_name"].get<std::string>().c_str(),
              c["leaves"].get<unsigned long long>(), c["patches"].get<unsigned long long>(), c["splits"].get<unsigned long long>());
  std::printf("  radiosity rays %llu, oracle evaluations %llu, oracle shadow rays %llu, iterations %d\n",
              c["radiosity_rays"].get<unsigned long long>(), c["oracle_evaluations"].get<unsigned long long>(),
              c["oracle_shadow_rays"].get<unsigned long long>(), c["iterations"].get<int>());
  std::printf("  time: read %.3f s, build %.3f s, solve %.3f s (trace %.3f, oracle %.3f, refine %.3f), write %.3f s\n",
              t["read"].get<double>(), t["build"].get<double>(), solve, t["trace"].get<double>(), t["oracle"].get<double>(),
              t["refine"].get<double>(), t["write"].get<double>());
  if (c.value("links", 0ull) > 0)  // gathering: no radiosity rays, links instead
    std::printf("  %llu links; %.0f bytes per leaf\n", c["links"].get<unsigned long long>(), c["bytes_per_leaf"].get<double>());
  else
    std::printf("  %.2f M radiosity rays/s over the solve; %.0f bytes per leaf\n",
                solve > 0 ? c["radiosity_rays"].get<double>() / solve * 1e-6 : 0.0, c["bytes_per_leaf"].get<double>());
  if (report.contains("face_budget")) {
    const auto& b = report["face_budget"];
    std::printf("  face budget %llu: eps %.6g gives %llu faces (%zu trial solves, %.3f s)\n", b["target"].get<unsigned long long>(),
                b["eps"].get<double>(), b["faces"].get<unsigned long long>(), b["trials"].size(), b["seconds"].get<double>());
  }
  if (report.contains("error")) {
    const auto& e = report["error"];
    std::printf("  error vs reference (rel. L2 of luminance): flat %.4f, gouraud %.4f; reference noise %.4f\n",
                e["flat"]["rel_l2_luminance"].get<double>(), e["gouraud"]["rel_l2_luminance"].get<double>(),
                e["reference_noise"].get<double>());
  }
  if (report.contains("lightmap")) {
    const auto& l = report["lightmap"];
    std::printf("  lightmap %dx%d, texel size %g, %llu charts: %.3f s\n", l["width"].get<int>(), l["height"].get<int>(),
                l["texel_size"].get<double>(), l["charts"].get<unsigned long long>(), l["seconds"].get<double>());
  }
  for (const auto& out : args.job.outputs) std::printf("  wrote %s\n", out.c_str());
  if (!args.job.lightmap.empty()) std::printf("  wrote %s\n", args.job.lightmap.c_str());
  return 0;
}

}  // namespace

CommandRunner addRefineCommand(CLI::App& app) {
  auto args = std::make_shared<RefineArguments>();
  CLI::App* cmd = app.add_subcommand("refine",
                                     "Solve the scene's radiosity, refining its surfaces with an oracle, and write the lit mesh.\n"
                                     "SCENE is an OBJ file (with its MTL; Kd = reflectance, Ke = emitted radiance) or a built-in\n"
                                     "scene name: cornell-box, cube-room, ...");
  cmd->add_option("SCENE", args->job.scene, "OBJ file or built-in scene name")->required();
  cmd->add_option("-o,--output", args->job.outputs, "Output mesh; format from the extension: .ply (binary, uchar colours +\n"
                                               "linear float radiosity), .obj (v x y z r g b) or .glb (glTF 2.0\n"
                                               "binary: crack-free triangles, linear vertex colours, unlit material).\n"
                                               "Repeat for several.")
      ->required();
  cmd->add_option("--solver", args->job.solverName,
                  "Solver: hmc (hierarchical Monte Carlo) or gather (deterministic Hanrahan-style link\n"
                  "refinement with Jacobi gathering; ignores --rays, --iterations, --average)")
      ->check(CLI::IsMember({"hmc", "gather"}))
      ->capture_default_str();
  cmd->add_option("--oracle", args->job.oracle, "Refinement oracle: power (eq. 1), smooth (eq. 2) or mi (mutual information, eq. 15)")
      ->check(CLI::IsMember({"power", "smooth", "mi"}))
      ->capture_default_str();
  cmd->add_option("--eps", args->job.epsilon,
                  "Refine when an interaction's error exceeds eps x the strongest emitter's power (mi, power)\n"
                  "or radiosity (smooth). Default per oracle: mi 1e-4, power 5e-4, smooth 1e-3");
  cmd->add_option("--samples", args->job.solver.kernelSamples, "Kernel samples (shadow rays) per oracle evaluation (smooth, mi)")
      ->capture_default_str();
  cmd->add_option("--rays", args->job.solver.monteCarlo.rays, "Radiosity rays of the first iteration; later ones scale with the unshot power")
      ->transform(expandCountNotation)
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--iterations", args->job.solver.monteCarlo.iterations, "Most incremental (unshot power) iterations")->capture_default_str();
  cmd->add_option("--average", args->job.solver.monteCarlo.averagingIterations,
                  "Regular Jacobi iterations averaged in after the incremental ones (lower noise)")
      ->capture_default_str();
  cmd->add_option("--min-area", args->job.solver.minArea, "Smallest element area, relative to the total scene area")->capture_default_str();
  cmd->add_option("--max-depth", args->job.solver.maxDepth, "Deepest quadtree level below an input patch")->capture_default_str();
  cmd->add_option("--seed", args->job.solver.seed, "Random seed; the same seed gives the same output for any thread count")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--threads", args->job.solver.threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--exposure", args->job.exposure, "Display exposure for 8-bit colours (0: automatic, 95th percentile -> white)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0;
            if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < 0)
              return "must be a finite number >= 0 (0: automatic), got '" + text + "'";
            return {};
          },
          "NUMBER >= 0"))
      ->capture_default_str();
  cmd->add_option("--max-faces", args->job.maxFaces,
                  "Search eps (from --eps or the oracle's default, up to 12 solves) for at most N faces (leaves),\n"
                  "as close to N as it gets; the report's face_budget lists the trials")
      ->transform(expandCountNotation)
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--triangulate", args->job.triangulate, "Write triangles only, keeping T-vertices (crack-free on a GPU)");
  cmd->add_option("--lightmap", args->job.lightmap,
                  "Also bake a lightmap atlas (linear half-float EXR, one chart per patch); each -o X.obj then\n"
                  "writes lightmap UVs (vt) and X.mtl with map_Kd naming the EXR");
  cmd->add_option("--texel-size", args->job.texelSize,
                  "Lightmap texel size in world units (0: automatic, the atlas's longer side ~1024 texels)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--report", args->job.report, "Write a JSON report (settings, counts, times) to this file");
  cmd->add_flag("--reference", args->job.measureError,
                "Measure the mesh against a path-traced reference (computed once per scene, cached;\n"
                "see `radmesh reference`): relative L2 of luminance for flat and Gouraud shading");
  cmd->add_option("--reference-probes", args->job.reference.probes, "Reference probe points in the scene")
      ->transform(expandCountNotation)
      ->check(CLI::Range(1, 10'000'000))
      ->capture_default_str();
  cmd->add_option("--reference-paths", args->job.reference.pathsPerProbe, "Reference random walks per probe")
      ->transform(expandCountNotation)
      ->check(CLI::Range(2, 1'000'000))
      ->capture_default_str();
  cmd->add_option("--discretisation-lines", args->job.discretisationLines,
                  "With --reference: global lines for the discretisation error delta = (Ic - Id)/Ic; 0: skip, "
                  "-1: automatic (8000 x leaves, 1e6 to 1.6e7). The report flags delta unreliable when the leaf "
                  "pairs are undersampled")
      ->transform(expandCountNotation)
      ->check(CLI::Range(std::int64_t{-1}, std::int64_t{10'000'000'000}))
      ->capture_default_str();
  cmd->add_option("--reference-cache", args->job.referenceCache,
                  "Reference cache directory (default: $RADMESH_CACHE_DIR, $XDG_CACHE_HOME/radmesh or ~/.cache/radmesh)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runRefine(*args); };
}

}  // namespace radmesh::cli
