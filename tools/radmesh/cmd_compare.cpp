// `radmesh compare`: the oracle comparison — every oracle × kernel samples × face budget × seed
// solved at a matched face count (ε bisected), measured against one cached path-traced
// reference; writes results.csv/results.json, draws the charts (tools/charts.py), prints a table.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/pipeline.h"
#include "app/report.h"
#include "app/scene_lookup.h"
#include "app/scene_preparation.h"
#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/reference_cache.h"
#include "setting_options.h"
#include "visibility/visibility.h"

extern char** environ;

namespace radmesh::cli {

namespace {

namespace fs = std::filesystem;

/// Settings of a comparison. The defaults are the full Cornell-box comparison at the paper's
/// sizes, chosen so that it takes at most ~5 minutes on 2 cores (measured: see README
/// "Results"); --quick replaces them by a test-suite-sized run.
struct CompareArguments {
  std::string scene;
  std::string outputDir;
  bool quick = false;
  std::vector<std::string> oracles{"mi", "power", "smooth"};
  std::vector<int> samples{4, 10};
  std::vector<std::size_t> budgets{1050, 2000};
  int seeds = 3;
  /// Both solvers: gather's solution has no Monte Carlo noise, so its errors show the meshes'
  /// discretisation error alone; hmc's include the radiosity noise at `rays`.
  std::vector<std::string> solvers{"hmc", "gather"};
  /// hmc's radiosity rays in the first iteration, one run per value (the cost axis of the
  /// speed-against-accuracy charts); gather shoots none, so it runs once whatever the list.
  std::vector<std::uint64_t> rays{200000};
  ReferenceOptions reference;  ///< probes/paths overridden below (defaults in addCompareCommand)
  std::string referenceCache;
  int threads = 0;
  bool noCharts = false;
  bool quiet = false;
};

/// What one run measured, flattened for the CSV (and kept whole for the JSON).
struct RunRecord {
  std::string solver, oracle;
  std::optional<int> samples;         ///< empty for power (it takes no kernel samples)
  std::optional<std::uint64_t> rays;  ///< hmc's first-iteration rays; empty for gather (it shoots none)
  std::size_t budget = 0;
  std::uint64_t seed = 0;
  app::RefineResult result;
  double maxRssBytes = 0;
  double wallSeconds = 0;
};

double maxRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string model = line.substr(colon + 1);
        model.erase(0, model.find_first_not_of(" \t"));
        return model;
      }
    }
  return "unknown";
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// The error regions whose errors are CSV columns, in column order (eval/error.h's names).
constexpr const char* kRegionColumns[] = {"penumbra", "concave_edges", "open_lit_floor"};

/// The CSV columns, in order; values come from row().
const std::vector<std::string>& csvHeader() {
  static const std::vector<std::string> header{"scene",
                                               "solver",
                                               "oracle",
                                               "samples",
                                               "budget",
                                               "seed",
                                               "rays_setting",
                                               "eps",
                                               "faces",
                                               "within_tolerance",
                                               "trials",
                                               "radiosity_rays",
                                               "oracle_rays",
                                               "oracle_evaluations",
                                               "search_rays",
                                               "gather_rays",
                                               "total_rays",
                                               "seconds_trace",
                                               "seconds_oracle",
                                               "seconds_refine",
                                               "seconds_solve",
                                               "seconds_search",
                                               "seconds_display",
                                               "seconds_total",
                                               "bytes_per_leaf",
                                               "mesh_bytes",
                                               "max_rss_bytes",
                                               "flat_rel_l2_luminance",
                                               "flat_rel_l2_luminance_noise_corrected",
                                               "flat_rel_l2_r",
                                               "flat_rel_l2_g",
                                               "flat_rel_l2_b",
                                               "flat_p95_luminance",
                                               "gouraud_rel_l2_luminance",
                                               "gouraud_rel_l2_luminance_noise_corrected",
                                               "gouraud_rel_l2_r",
                                               "gouraud_rel_l2_g",
                                               "gouraud_rel_l2_b",
                                               "gouraud_p95_luminance",
                                               "reference_noise",
                                               "penumbra_probes",
                                               "penumbra_flat_rel_l2_luminance",
                                               "penumbra_gouraud_rel_l2_luminance",
                                               "concave_edges_probes",
                                               "concave_edges_flat_rel_l2_luminance",
                                               "concave_edges_gouraud_rel_l2_luminance",
                                               "open_lit_floor_probes",
                                               "open_lit_floor_flat_rel_l2_luminance",
                                               "open_lit_floor_gouraud_rel_l2_luminance"};
  return header;
}

std::string number(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

/// Faces within the search's tolerance: between 98 % of the budget and the budget.
bool withinTolerance(std::size_t faces, std::size_t budget) {
  return faces <= budget && static_cast<double>(faces) >= 0.98 * static_cast<double>(budget);
}

std::vector<std::string> row(const std::string& sceneName, const RunRecord& r) {
  const SolverStats& s = r.result.stats;
  const app::FaceBudgetRecord& fb = *r.result.faceBudget;
  const MeshError& e = r.result.error->error;
  const auto faces = static_cast<std::size_t>(s.leaves);
  const double radiosityRays = static_cast<double>(s.radiosityRays), oracleRays = static_cast<double>(s.oracleShadowRays);
  const app::RunCost cost = app::runCost(r.result);  // every stage's rays and seconds
  std::vector<std::string> v{sceneName,
                             r.solver,
                             r.oracle,
                             r.samples ? std::to_string(*r.samples) : "n/a",
                             std::to_string(r.budget),
                             std::to_string(r.seed),
                             r.rays ? std::to_string(*r.rays) : "n/a",
                             number(r.result.job.solver.epsilon),
                             std::to_string(faces),
                             withinTolerance(faces, r.budget) ? "1" : "0",
                             std::to_string(fb.trials.size()),
                             number(radiosityRays),
                             number(oracleRays),
                             number(static_cast<double>(s.oracleEvaluations)),
                             number(static_cast<double>(cost.searchRays)),
                             number(static_cast<double>(cost.gatherRays())),
                             number(static_cast<double>(cost.totalRays())),
                             number(s.secondsTrace),
                             number(s.secondsOracle),
                             number(s.secondsRefine),
                             number(s.secondsTotal),
                             number(fb.seconds),
                             number(cost.displaySeconds),
                             number(cost.totalSeconds),
                             number(s.bytesPerLeaf),
                             number(s.bytesPerLeaf * static_cast<double>(faces)),
                             number(r.maxRssBytes)};
  for (const ErrorMetrics* m : {&e.flat, &e.gouraud}) {
    v.push_back(number(m->relativeL2Luminance));
    v.push_back(number(app::noiseCorrected(*m, e.referenceNoise)));
    for (int k = 0; k < 3; ++k) v.push_back(number(m->relativeL2[k]));
    v.push_back(number(m->percentile95));
  }
  v.push_back(number(e.referenceNoise));
  // Region errors (DESIGN.md "Evaluation"); a region without probes in this scene has 0 probes
  // and "nan" errors, which the chart and table scripts skip.
  for (const char* region : kRegionColumns) {
    if (const auto g = e.regions.find(region); g != e.regions.end()) {
      v.push_back(std::to_string(g->second.probes));
      v.push_back(number(g->second.flat.relativeL2Luminance));
      v.push_back(number(g->second.gouraud.relativeL2Luminance));
    } else {
      v.insert(v.end(), {"0", "nan", "nan"});
    }
  }
  return v;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

void writeCsv(const fs::path& path, const std::string& sceneName, const std::vector<RunRecord>& runs) {
  AtomicFile file(path, false);
  auto& out = file.stream();
  auto line = [&](const std::vector<std::string>& fields) {
    for (std::size_t k = 0; k < fields.size(); ++k) out << (k ? "," : "") << csvField(fields[k]);
    out << '\n';
  };
  line(csvHeader());
  for (const auto& r : runs) line(row(sceneName, r));
  file.commit();
}

/// Runs a program (argv[0] is its path), stdout/stderr inherited or sent to /dev/null; returns
/// its exit status, or -1 if it could not be started or was killed.
int runProgram(const std::vector<std::string>& args, bool silent) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (silent) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  } else {
    // The charts script's messages belong with the other progress on stderr.
    posix_spawn_file_actions_adddup2(&actions, 2, 1);
  }
  pid_t pid = 0;
  const int started = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path chartsScript() { return fs::path(RADMESH_TOOLS_DIR) / "charts.py"; }

/// Parses "a,b,c" into items, refusing empty items.
/// Takes compare's list options (each item checked by the settings schema, as refine checks
/// the single value) and the single settings into args.
void parseLists(const SettingOptions& options, CompareArguments& args) {
  if (auto v = options.list("oracle"); !v.empty()) {
    args.oracles.clear();
    for (const auto& x : v) args.oracles.push_back(x.get<std::string>());
  }
  if (auto v = options.list("samples"); !v.empty()) {
    args.samples.clear();
    for (const auto& x : v) args.samples.push_back(x.get<int>());
  }
  if (auto v = options.list("max_faces"); !v.empty()) {
    args.budgets.clear();
    for (const auto& x : v) args.budgets.push_back(x.get<std::size_t>());
  }
  if (auto v = options.list("rays"); !v.empty()) {
    args.rays.clear();
    for (const auto& x : v) args.rays.push_back(x.get<std::uint64_t>());
  }
  if (auto v = options.list("solver"); !v.empty()) {
    args.solvers.clear();
    for (const auto& x : v) args.solvers.push_back(x.get<std::string>());
  }
  const nlohmann::json single = options.given();
  if (single.contains("threads")) args.threads = single["threads"].get<int>();
  if (single.contains("reference_probes")) args.reference.probes = single["reference_probes"].get<int>();
  if (single.contains("reference_paths")) args.reference.pathsPerProbe = single["reference_paths"].get<int>();
  if (args.seeds < 1) throw UsageError("--seeds must be at least 1");
}

std::string runTag(const RunRecord& r, bool severalRayCounts) {
  return r.solver + "-" + r.oracle + (r.samples ? "-s" + std::to_string(*r.samples) : std::string()) +
         (r.rays && severalRayCounts ? "-r" + std::to_string(*r.rays) : std::string()) + "-b" + std::to_string(r.budget) +
         "-seed" + std::to_string(r.seed);
}

int runCompare(CompareArguments args, const SettingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  parseLists(options, args);
  const fs::path dir(args.outputDir);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(args.outputDir, 0, "-o must be a directory (it is created if missing), not a file");
  fs::create_directories(dir / "meshes");

  // The reference is computed (or loaded) once here, so its cost is reported once; every run
  // then finds it in the cache.
  const fs::path scenePath = app::resolveScene(args.scene);
  const fs::path cache = args.referenceCache.empty() ? defaultCacheDirectory() : fs::path(args.referenceCache);
  args.reference.threads = args.threads;
  const auto tr = std::chrono::steady_clock::now();
  Reference reference;
  bool cached = false;
  std::string sceneName;
  {
    const app::RefineJob runs;  // as the compared refine runs see the scene
    const Scene scene = app::readPreparedScene(scenePath, runs.lighting, runs.contactCuts).scene;
    sceneName = scene.name;
    const Visibility visibility(scene);
    reference = cachedReference(scene, visibility, args.reference, cache, cached);
  }
  const double referenceLoadSeconds = since(tr);
  if (!args.quiet)
    std::fprintf(stderr, "radmesh: compare %s: reference %zu probes x %d paths %s (%.2f s to compute, %.2f s here)\n",
                 scenePath.string().c_str(), reference.probes.size(),
                 resolvedPathsPerProbe(args.reference, reference.probes.size()), cached ? "from the cache" : "computed", reference.seconds, referenceLoadSeconds);

  // Every run: same seeds across oracles and sample counts, so they see the same random numbers.
  std::vector<RunRecord> plan;
  const bool severalRayCounts = args.rays.size() > 1;
  for (const auto& solver : args.solvers) {
    // gather shoots no radiosity rays: one run per setting, whatever --rays lists.
    std::vector<std::optional<std::uint64_t>> rayCounts;
    if (solver == "hmc")
      for (std::uint64_t rays : args.rays) rayCounts.emplace_back(rays);
    else
      rayCounts.emplace_back(std::nullopt);
    for (std::size_t budget : args.budgets)
      for (const auto& rays : rayCounts)
        for (int k = 0; k < args.seeds; ++k)
          for (const auto& oracle : args.oracles) {
            RunRecord run;
            run.solver = solver;
            run.oracle = oracle;
            run.rays = rays;
            run.budget = budget;
            run.seed = static_cast<std::uint64_t>(k + 1);
            // hmc's power oracle uses no kernel samples: once. gather's links take their form
            // factors from kernel samples whatever the oracle, so power runs per sample count there.
            if (oracle == "power" && solver == "hmc") {
              plan.push_back(run);
              continue;
            }
            for (int samples : args.samples) {
              run.samples = samples;
              plan.push_back(run);
            }
          }
  }

  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    RunRecord r = plan[i];
    app::RefineJob job;
    job.scene = scenePath.string();
    job.outputs = {(dir / "meshes" / (runTag(r, severalRayCounts) + ".ply")).string()};
    app::applySetting(job, app::setting("oracle"), r.oracle);
    job.maxFaces = r.budget;
    job.measureError = true;
    // Δ needs tens of millions of global lines per fine mesh (seconds each): not part of the
    // timed comparison; `refine --reference` reports it for a single mesh.
    job.discretisationLines = 0;
    job.reference = args.reference;
    job.referenceCache = cache.string();
    job.solver.monteCarlo.rays = r.rays.value_or(args.rays.front());  // gather ignores it
    job.solver.seed = r.seed;
    job.solver.threads = args.threads;
    if (r.samples) job.solver.kernelSamples = *r.samples;
    app::applySetting(job, app::setting("solver"), r.solver);
    const auto t0 = std::chrono::steady_clock::now();
    r.result = app::runJob(job, {});
    r.wallSeconds = since(t0);
    r.maxRssBytes = maxRssBytes();
    if (!args.quiet) {
      const auto faces = static_cast<std::size_t>(r.result.stats.leaves);
      const std::string rays = r.rays && severalRayCounts ? " rays " + std::to_string(*r.rays) : "";
      std::fprintf(stderr,
                   "radmesh: [%zu/%zu] %s %s samples %s%s budget %zu seed %llu: eps %.4g, %zu faces%s, gouraud %.4f, %.2f s\n",
                   i + 1, plan.size(), r.solver.c_str(), r.oracle.c_str(), r.samples ? std::to_string(*r.samples).c_str() : "n/a",
                   rays.c_str(), r.budget, static_cast<unsigned long long>(r.seed), r.result.job.solver.epsilon, faces,
                   withinTolerance(faces, r.budget) ? "" : " (not within 2 %)", r.result.error->error.gouraud.relativeL2Luminance,
                   r.wallSeconds);
    }
    runs.push_back(std::move(r));
  }

  // results.csv and results.json.
  writeCsv(dir / "results.csv", sceneName, runs);
  const double totalSeconds = since(start);
  nlohmann::json json;
  json["scene"] = scenePath.string();
  json["scene_name"] = sceneName;
  json["machine"] = {{"nproc", std::thread::hardware_concurrency()}, {"cpu", cpuModel()}};
  json["settings"] = {{"quick", args.quick},     {"oracles", args.oracles}, {"samples", args.samples},
                      {"budgets", args.budgets}, {"seeds", args.seeds},     {"solvers", args.solvers},
                      {"rays", args.rays},       {"threads", args.threads}, {"tolerance", 0.02}};
  json["reference"] = {{"probes", reference.probes.size()},
                       {"paths_per_probe", resolvedPathsPerProbe(args.reference, reference.probes.size())},
                       {"seed", args.reference.seed},         {"rays", reference.rays},
                       {"seconds", reference.seconds},        {"cached", cached},
                       {"load_seconds", referenceLoadSeconds}};
  nlohmann::json list = nlohmann::json::array();
  bool allWithin = true, noiseBelow = true;
  for (const auto& r : runs) {
    const auto faces = static_cast<std::size_t>(r.result.stats.leaves);
    const bool within = withinTolerance(faces, r.budget);
    allWithin = allWithin && within;
    const MeshError& e = r.result.error->error;
    noiseBelow = noiseBelow && e.referenceNoise < std::min(e.flat.relativeL2Luminance, e.gouraud.relativeL2Luminance);
    list.push_back({{"solver", r.solver},
                    {"oracle", r.oracle},
                    {"samples", r.samples ? nlohmann::json(*r.samples) : nlohmann::json(nullptr)},
                    {"budget", r.budget},
                    {"seed", r.seed},
                    {"eps", r.result.job.solver.epsilon},
                    {"faces", faces},
                    {"within_tolerance", within},
                    {"mesh_bytes", r.result.stats.bytesPerLeaf * static_cast<double>(faces)},
                    {"max_rss_bytes", r.maxRssBytes},
                    {"wall_seconds", r.wallSeconds},
                    {"rays", r.rays ? nlohmann::json(*r.rays) : nlohmann::json(nullptr)},
                    {"mesh", runTag(r, severalRayCounts) + ".ply"},
                    {"report", app::reportJson(r.result)}});
  }
  json["runs"] = std::move(list);
  json["all_within_tolerance"] = allWithin;
  json["reference_noise_below_errors"] = noiseBelow;
  json["seconds"] = totalSeconds;
  {
    AtomicFile file(dir / "results.json", false);
    file.stream() << json.dump(2) << '\n';
    file.commit();
  }

  // Charts, by the script, from the CSV.
  const fs::path script = chartsScript();
  std::string chartsNote;
  const std::string python = "/usr/bin/python3";
  const std::string manual = python + " " + script.string() + " " + (dir / "results.csv").string() + " " + dir.string();
  if (args.noCharts) {
    chartsNote = "charts skipped (--no-charts); draw them with: " + manual;
  } else if (!fs::exists(python, ec) || runProgram({python, "-c", "import matplotlib"}, true) != 0) {
    chartsNote =
        "no charts: /usr/bin/python3 with matplotlib is missing (apt-get install python3-matplotlib), then run: " + manual;
  } else if (!fs::exists(script, ec)) {
    chartsNote = "no charts: " + script.string() + " is missing";
  } else if (runProgram({python, script.string(), (dir / "results.csv").string(), dir.string()}, args.quiet) != 0) {
    throw std::runtime_error("the charts script failed: " + manual);
  } else {
    chartsNote = "charts: " + (dir / "*.png").string();
  }

  if (!args.quiet) {
    // Summary: medians over seeds per (solver, oracle, samples, budget).
    std::map<std::tuple<std::string, std::string, int, std::size_t, std::uint64_t>, std::vector<const RunRecord*>> groups;
    for (const auto& r : runs) groups[{r.solver, r.oracle, r.samples.value_or(0), r.budget, r.rays.value_or(0)}].push_back(&r);
    std::printf("%s: %zu runs in %.1f s (reference %s, %.2f s to compute)\n", sceneName.c_str(), runs.size(), totalSeconds,
                cached ? "cached" : "computed", reference.seconds);
    std::printf("%-7s %-7s %7s %10s %7s %11s %7s %9s %8s\n", "solver", "oracle", "samples", "rays", "budget", "median eps",
                "faces", "gouraud", "time s");
    for (const auto& [key, members] : groups) {
      std::vector<double> eps, faces, error, time;
      for (const RunRecord* r : members) {
        eps.push_back(r->result.job.solver.epsilon);
        faces.push_back(static_cast<double>(r->result.stats.leaves));
        error.push_back(r->result.error->error.gouraud.relativeL2Luminance);
        time.push_back(r->result.stats.secondsTotal);
      }
      const int samples = std::get<2>(key);
      const std::uint64_t rays = std::get<4>(key);
      std::printf("%-7s %-7s %7s %10s %7zu %11.4g %7.0f %9.4f %8.3f\n", std::get<0>(key).c_str(), std::get<1>(key).c_str(),
                  samples ? std::to_string(samples).c_str() : "n/a", rays ? std::to_string(rays).c_str() : "n/a",
                  std::get<3>(key), median(eps), median(faces), median(error), median(time));
    }
    std::printf("  (medians over %d seed%s; gouraud: relative L2 of luminance against the reference; time: the final solve)\n",
                args.seeds, args.seeds == 1 ? "" : "s");
    if (!allWithin) std::printf("  note: some runs are not within 2 %% of their budget (within_tolerance = 0 in the CSV)\n");
    if (!noiseBelow)
      std::printf("  WARNING: the reference's noise is not below every error; rankings within that noise mean nothing\n");
    std::printf("  wrote %s, %s\n  %s\n", (dir / "results.csv").string().c_str(), (dir / "results.json").string().c_str(),
                chartsNote.c_str());
  }
  return 0;
}

}  // namespace

CommandRunner addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArguments>();
  auto options = std::make_shared<SettingOptions>();
  auto seeds = std::make_shared<std::optional<int>>();
  CLI::App* cmd =
      app.add_subcommand("compare",
                         "Compare the refinement oracles at matched face counts: for every oracle x kernel samples x face\n"
                         "budget x seed, search eps for the budget, solve, and measure against a cached path-traced\n"
                         "reference. Writes DIR/results.csv, DIR/results.json, DIR/meshes/ and the charts DIR/*.png.");
  cmd->add_option("SCENE", args->scene, "scene file (.obj .gltf .glb .fbx .dae .3ds .ply) or built-in scene name")->required();
  cmd->add_option("-o,--output", args->outputDir, "Output directory")->required();
  cmd->add_flag("--quick", args->quick,
                "Small run for tests: budgets 300, 1 seed, 20000 rays, reference 2000 probes x 256 paths\n"
                "(explicit options still win)");
  // Lists of schema settings: each item is checked as refine checks the one value.
  options->addList(cmd, "oracle", "--oracles", "Oracles, comma-separated (default mi,power,smooth)");
  options->addList(cmd, "samples", "--samples",
                   "Kernel samples per evaluation, comma-separated (default 4,10; power takes none)");
  options->addList(cmd, "max_faces", "--budgets", "Face budgets, comma-separated (default 1050,2000)");
  cmd->add_option("--seeds", *seeds, "Seeds 1..N per setting, the same across oracles (default 3; --quick 1)")
      ->check(CLI::Range(1, 1000));
  options->addList(cmd, "solver", "--solvers", "Solvers, comma-separated: hmc, gather (default hmc,gather)");
  options->addList(cmd, "rays", "--rays",
                   "hmc's radiosity rays of the first iteration, comma-separated, one run per value (default 200000;\n"
                   "--quick 20000; gather shoots none and runs once)");
  options->add(cmd, {"reference_probes", "reference_paths"}, "(compare: default 20000 probes x 512 paths; --quick 2000 x 256)");
  cmd->add_option("--reference-cache", args->referenceCache,
                  "Reference cache directory (default: $RADMESH_CACHE_DIR, $XDG_CACHE_HOME/radmesh or ~/.cache/radmesh)");
  options->add(cmd, {"threads"});
  cmd->add_flag("--no-charts", args->noCharts, "Do not run tools/charts.py");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args, options, seeds] {
    CompareArguments a = *args;
    a.reference.probes = 20000;
    a.reference.pathsPerProbe = 512;
    if (a.quick) {
      a.budgets = {300};
      a.seeds = 1;
      a.rays = {20000};
      a.reference.probes = 2000;
      a.reference.pathsPerProbe = 256;  // its noise (0.042) below every quick run's Gouraud error (>= 0.050)
    }
    if (*seeds) a.seeds = **seeds;
    return runCompare(std::move(a), *options);
  };
}

}  // namespace radmesh::cli
