// `radmesh failures`: runs every oracle on the "where methods fail" scenes (data/scenes/, made by
// tools/scenes/make_failure_scenes.py) and says, per run, whether the failure each isolates shows.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/failure_metrics.h"
#include "setting_options.h"

namespace radmesh::cli {

namespace {

namespace fs = std::filesystem;

/// One scene, the measure taken on its mesh and the verdict's threshold. The thresholds are
/// the documented criteria of docs/results.md "Where methods fail".
struct FailureScene {
  const char* scene;      ///< built-in scene name
  const char* criterion;  ///< the yes/no question, "yes" = the failure shows
  const char* metric;     ///< what the number in the CSV is
};

constexpr FailureScene kScenes[] = {
    {"shared_edge", "refines to min area", "fraction of the leaves beside the shared edge at the minimum area"},
    {"small_occluder", "misses the shadow", "leaf density under the occluder / on the open floor"},
    {"smooth_floor", "over-refines", "fraction of terminal splits whose children's direct radiosity differ < 1%"},
    {"symmetric_room", "breaks symmetry", "fraction of leaves whose mirror image about x = 0 has no leaf"},
};

struct Measure {
  double value = 0;
  bool yes = false;
};

/// The measure and verdict of one scene on its solved mesh (see kScenes and the README).
Measure measure(const std::string& scene, const RadiosityMesh& mesh, const SolverOptions& options) {
  Measure m;
  if (scene == "shared_edge") {
    // The edge x = y = 0, z in [0, 1]; yes when most of the leaves beside it are at the floor.
    const double minAbsolute = options.minArea * mesh.scene().totalArea();
    m.value = edgeRefinement(mesh, Vec3(0, 0, 0), Vec3(0, 0, 1), minAbsolute, options.maxDepth).fraction();
    m.yes = m.value >= 0.5;
  } else if (scene == "small_occluder") {
    // Floor: y = 0, |x|, |z| <= 1; shadow: the penumbra's extent |x|, |z| <= 0.2 (umbra and
    // penumbra of the 0.2 occluder at y = 0.5 under the 0.4 light at y = 2). A mesh that
    // resolves the shadow is several times denser there; below twice the density it is missed.
    const Box floor{Vec3(-1, -1e-6, -1), Vec3(1, 1e-6, 1)};
    const Box shadow{Vec3(-0.2, -1e-6, -0.2), Vec3(0.2, 1e-6, 0.2)};
    m.value = leafDensityRatio(mesh, floor, shadow).ratio();
    m.yes = m.value < 2;
  } else if (scene == "smooth_floor") {
    // Yes when most splits were not needed: their children differ by under 1 % in the (here
    // exact, unoccluded) direct radiosity.
    m.value = unneededSplits(mesh, 0.01).fraction();
    m.yes = m.value > 0.5;
  } else {
    // Distinct leaves' centroids are at least a leaf side apart, so a tenth of the smallest
    // side separates a mirror match from a mismatch; any unmatched leaf breaks the symmetry.
    const double side = std::sqrt(summarize(mesh).minLeafArea);
    m.value = asymmetricLeafFraction(mesh, 0.0, 0.1 * side);
    m.yes = m.value > 0;
  }
  return m;
}

struct FailuresArguments {
  std::string outputDir;
  int seeds = 3;
  std::uint64_t rays = 200000;
  bool quick = false;
  int threads = 0;
  bool quiet = false;
  /// Face budget per run (solver/face_budget.h: ε searched for at most this many leaves);
  /// unset: every oracle at its default ε.
  std::optional<std::size_t> maxFaces;
};

struct Run {
  std::string scene, oracle, samples;
  std::uint64_t seed = 0;
  MeshSummary summary;
  double epsilon = 0;
  Measure result;
  std::string mesh;
  double seconds = 0;
};

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

int runFailures(const FailuresArguments& a) {
  const fs::path dir(a.outputDir);
  fs::create_directories(dir / "meshes");
  struct Setting {
    std::string oracle;
    int samples;  ///< 0: the oracle takes none (power)
  };
  const std::vector<Setting> settings{{"mi", 4}, {"mi", 10}, {"power", 0}, {"smooth", 4}, {"smooth", 10}};
  std::vector<Run> runs;
  for (const auto& s : kScenes) {
    for (const auto& setting : settings) {
      for (int seed = 1; seed <= a.seeds; ++seed) {
        const std::string samples = setting.samples ? std::to_string(setting.samples) : "-";
        const std::string stem =
            std::string(s.scene) + "_" + setting.oracle + (setting.samples ? "_n" + samples : "") + "_s" + std::to_string(seed);
        app::RefineJob job;
        job.scene = s.scene;
        app::applySetting(job, app::setting("oracle"), setting.oracle);
        job.outputs = {(dir / "meshes" / (stem + ".ply")).string()};
        job.solver.monteCarlo.rays = a.rays;
        job.solver.seed = static_cast<std::uint64_t>(seed);
        job.solver.threads = a.threads;
        job.maxFaces = a.maxFaces;
        // The oracle's own mesh: every leaf placed by the solver's oracle, none by the display
        // refinement (by default it makes about half the faces, and these measures judge the
        // oracle), and no vertex gather (the measures read the hierarchy, not the displayed light).
        job.displayShare = 0;
        job.vertexRays = 0;
        if (setting.samples) job.solver.kernelSamples = setting.samples;
        Run run{s.scene, setting.oracle, samples, static_cast<std::uint64_t>(seed), {}, 0, {}, job.outputs.front(), 0};
        app::JobCallbacks callbacks;
        callbacks.solved = [&](const RadiosityMesh& mesh, const SolverOptions& options) {
          run.summary = summarize(mesh);
          run.epsilon = options.epsilon;
          run.result = measure(s.scene, mesh, options);
        };
        const auto start = std::chrono::steady_clock::now();
        app::runJob(job, callbacks);
        run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!a.quiet)
          std::fprintf(stderr, "%s: %s %zu leaves, %s = %s (%s)\n", stem.c_str(), s.criterion, run.summary.leaves, "metric",
                       number(run.result.value).c_str(), run.result.yes ? "yes" : "no");
        runs.push_back(std::move(run));
      }
    }
  }

  {
    AtomicFile file(dir / "failures.csv", false);
    auto& out = file.stream();
    out << "scene,oracle,samples,seed,eps,leaves,max_depth,min_leaf_area,criterion,metric,value,verdict,mesh,seconds\n";
    for (const auto& r : runs) {
      const FailureScene* s = nullptr;
      for (const auto& candidate : kScenes)
        if (r.scene == candidate.scene) s = &candidate;
      out << r.scene << ',' << r.oracle << ',' << r.samples << ',' << r.seed << ',' << number(r.epsilon) << ','
          << r.summary.leaves << ',' << r.summary.maxDepth << ',' << number(r.summary.minLeafArea) << ',' << s->criterion << ",\""
          << s->metric << "\"," << number(r.result.value) << ',' << (r.result.yes ? "yes" : "no") << ','
          << fs::path(r.mesh).lexically_relative(dir).generic_string() << ',' << number(r.seconds) << '\n';
    }
    file.commit();
  }

  // Markdown summary: yes/no counts over the seeds, in run order.
  std::cout << "| scene | oracle | samples | criterion | yes | no | mean value | mean leaves |\n"
               "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t j = i, yes = 0;
    double value = 0, leaves = 0;
    while (j < runs.size() && runs[j].scene == runs[i].scene && runs[j].oracle == runs[i].oracle &&
           runs[j].samples == runs[i].samples) {
      yes += runs[j].result.yes;
      value += runs[j].result.value;
      leaves += double(runs[j].summary.leaves);
      ++j;
    }
    const double n = double(j - i);
    const char* criterion = "";
    for (const auto& s : kScenes)
      if (runs[i].scene == s.scene) criterion = s.criterion;
    std::cout << "| " << runs[i].scene << " | " << runs[i].oracle << " | " << runs[i].samples << " | " << criterion << " | "
              << yes << " | " << (j - i - yes) << " | " << number(value / n) << " | " << number(leaves / n) << " |\n";
    i = j;
  }
  return 0;
}

}  // namespace

CommandRunner addFailuresCommand(CLI::App& app) {
  auto args = std::make_shared<FailuresArguments>();
  auto seeds = std::make_shared<std::optional<int>>();
  auto options = std::make_shared<SettingOptions>();
  CLI::App* cmd = app.add_subcommand(
      "failures",
      "Where methods fail: every oracle (mi and smooth with 4 and 10 kernel samples, power) x seed on\n"
      "the scenes shared_edge, small_occluder, smooth_floor and symmetric_room, each with the oracle's\n"
      "default eps (or --max-faces); says per run whether the scene's failure shows (docs/results.md, \"Where methods fail\").\n"
      "Judges the oracle's own mesh: the solver places every face (no display refinement, no vertex gather).\n"
      "Writes DIR/failures.csv and DIR/meshes/*.ply; prints a Markdown table of yes/no counts.");
  cmd->add_option("-o,--output", args->outputDir, "Output directory")->capture_default_str();
  args->outputDir = "failures";
  cmd->add_option("--seeds", *seeds, "Seeds 1..N per setting (default 3; --quick 2)")->check(CLI::Range(1, 1000));
  options->add(cmd, {"rays"}, "(failures: --quick 20000)");
  options->add(cmd, {"max_faces"}, "(failures: per run, emitters included; default none, every oracle at its default eps)");
  cmd->add_flag("--quick", args->quick, "Small run for tests: 2 seeds, 20000 rays (explicit options still win)");
  options->add(cmd, {"threads"});
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but the table and errors");
  return [args, seeds, options] {
    FailuresArguments a = *args;
    if (a.quick) {
      a.seeds = 2;
      a.rays = 20000;
    }
    if (*seeds) a.seeds = **seeds;
    const nlohmann::json given = options->given();
    if (given.contains("rays")) a.rays = given["rays"].get<std::uint64_t>();
    if (given.contains("max_faces")) a.maxFaces = given["max_faces"].get<std::size_t>();
    if (given.contains("threads")) a.threads = given["threads"].get<int>();
    return runFailures(a);
  };
}

}  // namespace radmesh::cli
