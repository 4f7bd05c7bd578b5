// `radmesh batch`: runs the refine pipeline over a manifest of scenes, in parallel, sharded,
// skipping up-to-date scenes, with machine-readable progress and a clean stop on Ctrl-C.
#include <glob.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/manifest.h"
#include "app/pipeline.h"
#include "app/report.h"
#include "app/scene_lookup.h"
#include "app/settings.h"
#include "commands.h"
#include "core/atomic_file.h"
#include "core/cancel.h"
#include "core/error.h"
#include "core/threads.h"
#include "io/writers.h"
#include "setting_options.h"
#include "terminal.h"

namespace radmesh::cli {

namespace {

namespace fs = std::filesystem;
using app::Manifest;
using app::SceneEntry;
using nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Settings: one table for the manifest keys, the config file and the command-line overrides

/// Built-in defaults: the schema's (those of `refine`), except threads, which in a batch
/// default to a share of the cores (null: max(1, cores / -j)).
json builtinDefaults() {
  json defaults = json::object();
  for (auto key : app::manifestKeys()) defaults[std::string(key)] = app::defaultValue(app::setting(key));
  defaults["threads"] = nullptr;
  return defaults;
}

/// One layer of settings (config file, manifest defaults, a scene entry): where it came from,
/// for error messages and --print-config.
struct Layer {
  std::string source;  ///< "config", "manifest defaults", "scene", "command line"
  json values = json::object();
};

json readJsonFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number too large for a double.
    throw InputError(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

/// Overwrites into's keys with layer's (a higher-precedence layer).
void merge(json& into, const json& layer) {
  for (const auto& [key, value] : layer.items()) into[key] = value;
}

// ---------------------------------------------------------------------------------------------
// Fingerprint: what a scene's outputs depend on

/// FNV-1a, 64 bits: detects edits (not an adversary), so a cryptographic hash is not needed.
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void add(const std::string& bytes) {
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
    // A separator that depends on the length, so ("ab","c") and ("a","bc") differ.
    const std::string length = "|" + std::to_string(bytes.size()) + "|";
    for (unsigned char c : length) h = (h ^ c) * 0x100000001b3ULL;
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
    return text;
  }
};

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "<missing>";
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Hash of the OBJ, its MTL files, the settings the outputs depend on, and the version.
/// Threads are left out: results do not depend on them (SolverOptions::threads).
std::string fingerprint(const fs::path& obj, json settings) {
  settings.erase("threads");
  Fnv1a hash;
  hash.add(RADMESH_VERSION);
  hash.add(settings.dump());
  const std::string objText = fileBytes(obj);
  hash.add(objText);
  std::istringstream lines(objText);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string key, name;
    if (!(words >> key) || key != "mtllib") continue;
    while (words >> name) {
      hash.add(name);
      hash.add(fileBytes(obj.parent_path() / name));
    }
  }
  return hash.hex();
}

// ---------------------------------------------------------------------------------------------
// Ctrl-C: a watcher thread takes SIGINT/SIGTERM with sigtimedwait, so no signal handler and
// no global flag are needed; the workers and the running solves see the request through `stop`.

class StopOnSignal {
 public:
  explicit StopOnSignal(CancelToken& stop) : stop_(stop) {
    sigemptyset(&signals_);
    sigaddset(&signals_, SIGINT);
    sigaddset(&signals_, SIGTERM);
    // Blocked before the workers start, so they inherit the mask and only the watcher takes them.
    pthread_sigmask(SIG_BLOCK, &signals_, &previous_);
    watcher_ = std::thread([this] {
      const timespec tick{0, 100'000'000};
      int received = 0;
      while (!finished_.load()) {
        if (sigtimedwait(&signals_, nullptr, &tick) < 0) continue;
        if (++received == 1) {
          stop_.cancel();
        } else {
          // A second Ctrl-C: the user does not want to wait for the running scenes.
          static const char message[] = "\nradmesh: interrupted twice; exiting now (temporary files may remain)\n";
          (void)!::write(2, message, sizeof message - 1);
          std::_Exit(130);
        }
      }
    });
  }
  ~StopOnSignal() {
    finished_.store(true);
    watcher_.join();
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  CancelToken& stop_;
  std::atomic<bool> finished_{false};
  sigset_t signals_{}, previous_{};
  std::thread watcher_;
};

// ---------------------------------------------------------------------------------------------
// The run

struct BatchArguments {
  std::string manifest;
  std::string outputDir;
  int jobs = 1;
  std::string shard;
  std::string config;
  bool printConfig = false;
  bool force = false;
  SettingOptions overrides;  ///< the manifest keys as command-line overrides
};

struct Shard {
  std::size_t index = 0, count = 1;
};

Shard parseShard(const std::string& text) {
  Shard shard;
  if (text.empty()) return shard;
  const auto slash = text.find('/');
  auto number = [&](const std::string& part) -> std::size_t {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--shard " + text + ": expected i/n with whole numbers, e.g. 0/4");
    return std::stoul(part);
  };
  if (slash == std::string::npos) throw UsageError("--shard " + text + ": expected i/n, e.g. 0/4");
  shard.index = number(text.substr(0, slash));
  shard.count = number(text.substr(slash + 1));
  if (shard.count < 1 || shard.index >= shard.count) throw UsageError("--shard " + text + ": need 0 <= i < n (i is 0-based)");
  return shard;
}

enum class Status { Pending, Done, Skipped, Failed, Interrupted };

const char* statusName(Status s) {
  switch (s) {
    case Status::Pending:
      return "not run";
    case Status::Done:
      return "done";
    case Status::Skipped:
      return "skipped";
    case Status::Failed:
      return "failed";
    case Status::Interrupted:
      return "interrupted";
  }
  return "?";
}

struct Outcome {
  Status status = Status::Pending;
  std::optional<std::uint64_t> faces;
  std::optional<std::uint64_t> rays;  ///< every ray of the run (app::RunCost); empty when skipped
  double seconds = 0;
  std::string error;
};

/// Progress on stderr: JSON lines for programs, a redrawn line on a terminal. Thread-safe.
class Progress {
 public:
  Progress(std::size_t total, int jobs) : total_(total), jobs_(jobs), terminal_(stderrIsTerminal()), line_(true) {}

  void event(const char* name, const std::string& scene, std::size_t index, const Outcome* outcome) {
    std::lock_guard lock(mutex_);
    const std::string kind = name;
    if (kind == "start") ++running_;
    if (outcome) {
      --running_;
      ++finished_;
      if (outcome->status == Status::Failed) ++failed_;
      if (outcome->status == Status::Done) {
        ++solved_;
        solvedSeconds_ += outcome->seconds;
      }
    }
    if (!terminal_) {
      json line = {{"event", kind}, {"scene", scene}, {"index", index}, {"total", total_}};
      if (outcome) line["seconds"] = outcome->seconds;
      if (outcome && outcome->faces) line["faces"] = *outcome->faces;
      if (outcome && outcome->rays) line["rays"] = *outcome->rays;
      if (outcome && !outcome->error.empty()) line["error"] = outcome->error;
      std::fprintf(stderr, "%s\n", line.dump().c_str());
      std::fflush(stderr);
      return;
    }
    if (outcome && outcome->status == Status::Failed) {
      line_.finish();
      std::fprintf(stderr, "radmesh: %s failed: %s\n", scene.c_str(), outcome->error.c_str());
    }
    char text[200];
    std::string eta = "";
    const std::size_t left = total_ - finished_;
    if (solved_ > 0 && left > 0) {
      // Mean time of the scenes solved so far, spread over the workers.
      const double s = solvedSeconds_ / static_cast<double>(solved_) * static_cast<double>(left) /
                       static_cast<double>(std::min<std::size_t>(static_cast<std::size_t>(jobs_), left));
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, ", ETA %dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
      eta = buffer;
    }
    std::snprintf(text, sizeof text, "batch: %zu/%zu done, %zu failed, %zu running%s", finished_, total_, failed_, running_,
                  eta.c_str());
    line_.update(text);
  }
  void warning(const std::string& scene, const std::string& message) {
    std::lock_guard lock(mutex_);
    if (!terminal_) {
      std::fprintf(stderr, "%s\n", json({{"event", "warning"}, {"scene", scene}, {"message", message}}).dump().c_str());
      return;
    }
    line_.finish();
    std::fprintf(stderr, "radmesh: %s: %s\n", scene.c_str(), message.c_str());
  }
  void finish() {
    std::lock_guard lock(mutex_);
    line_.finish();
  }

 private:
  std::mutex mutex_;
  std::size_t total_;
  int jobs_;
  bool terminal_;
  ProgressLine line_;
  std::size_t running_ = 0, finished_ = 0, failed_ = 0, solved_ = 0;
  double solvedSeconds_ = 0;
};

void writeText(const fs::path& path, const std::string& text) {
  AtomicFile file(path, false);
  file.stream() << text;
  file.commit();
}

/// True when dir/report.json records this fingerprint and every output exists.
std::optional<std::uint64_t> upToDate(const fs::path& report, const std::string& print, const std::vector<std::string>& outputs) {
  std::error_code ec;
  if (!fs::is_regular_file(report, ec)) return std::nullopt;
  for (const auto& out : outputs)
    if (!fs::is_regular_file(out, ec)) return std::nullopt;
  try {
    std::ifstream in(report);
    const json doc = json::parse(in);
    if (doc.at("batch").at("fingerprint") != print) return std::nullopt;
    return doc.at("counts").at("faces_written").get<std::uint64_t>();
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or from another version: solve again
  }
}

/// Builds the refine job of one scene from its effective settings (checked by the schema).
app::RefineJob makeJob(const fs::path& obj, const json& settings, const std::vector<std::string>& outputs,
                       const std::string& lightmap, int threadsPerScene) {
  app::RefineJob job;
  job.scene = obj.string();
  job.outputs = outputs;
  job.lightmap = lightmap;
  for (const auto& [key, value] : settings.items()) {
    const app::Setting& s = app::setting(key);
    if (s.set && !value.is_null()) app::applySetting(job, s, value);
  }
  if (settings["threads"].is_null()) job.solver.threads = threadsPerScene;
  return job;
}

int runBatch(BatchArguments& args) {
  if (args.jobs < 1 || args.jobs > 1024) throw UsageError("-j must be between 1 and 1024");
  const Shard shard = parseShard(args.shard);

  // Layers, lowest precedence first: built-in < config < manifest defaults < scene < command line.
  const json defaults = builtinDefaults();
  json base = defaults;
  std::map<std::string, std::string> sourceOf;
  for (const auto& [key, value] : defaults.items()) sourceOf[key] = "built-in";
  auto apply = [&](json& into, const json& layer, const std::string& source) {
    for (const auto& [key, value] : layer.items()) {
      into[key] = value;
      sourceOf[key] = source;
    }
  };
  if (!args.config.empty())
    apply(base, app::checkedSettings(readJsonFile(args.config), args.config, "config", false), "config " + args.config);
  const json commandLine = args.overrides.given();

  std::optional<Manifest> manifest;
  if (!args.manifest.empty()) manifest = app::readManifest(args.manifest);

  if (args.printConfig) {
    json effective = base;
    if (manifest) apply(effective, manifest->defaults, "manifest defaults");
    apply(effective, commandLine, "command line");
    json settings = json::object();
    for (auto key : app::manifestKeys()) {
      const std::string k(key);
      settings[k] = {{"default", defaults[k]},
                     {"value", effective[k]},
                     {"source", sourceOf[k]},
                     {"help", std::string(app::setting(key).help)}};
    }
    const json out = {{"settings", settings},
                      {"batch",
                       {{"manifest", args.manifest.empty() ? json(nullptr) : json(args.manifest)},
                        {"output", args.outputDir.empty() ? json(nullptr) : json(args.outputDir)},
                        {"jobs", args.jobs},
                        {"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
                        {"config", args.config.empty() ? json(nullptr) : json(args.config)},
                        {"force", args.force}}},
                      {"precedence", {"built-in", "config", "manifest defaults", "scene", "command line"}}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  if (!manifest) throw UsageError("batch needs a MANIFEST (JSON, a list of paths, or a quoted glob pattern)");
  if (args.outputDir.empty()) throw UsageError("batch needs -o DIR, the folder for the outputs");

  {
    std::map<std::string, std::size_t> seen;
    for (const auto& scene : manifest->scenes)
      if (auto [it, fresh] = seen.emplace(scene.name, scene.index); !fresh)
        throw InputError(args.manifest, 0,
                         "scenes[" + std::to_string(it->second) + "] and scenes[" + std::to_string(scene.index) +
                             "] are both named '" + scene.name + "'; give one a \"name\"");
  }
  std::vector<SceneEntry> selected;
  for (const auto& scene : manifest->scenes)
    if (scene.index % shard.count == shard.index) selected.push_back(scene);

  const fs::path outDir(args.outputDir);
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_directory(outDir, ec)) throw InputError(args.outputDir, 0, "the output folder is a file");
  const int threadsPerScene = std::max(1, coreCount() / args.jobs);

  std::vector<Outcome> outcomes(selected.size());
  CancelToken stop;
  std::atomic<std::size_t> next{0};
  Progress progress(selected.size(), args.jobs);
  const auto runStart = std::chrono::steady_clock::now();

  auto runOne = [&](std::size_t i) {
    const SceneEntry& entry = selected[i];
    Outcome& outcome = outcomes[i];
    progress.event("start", entry.name, i, nullptr);
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = outDir / entry.name;
    const char* event = "done";
    try {
      json settings = base;
      merge(settings, manifest->defaults);
      merge(settings, entry.settings);
      merge(settings, commandLine);
      const fs::path obj = app::resolveScene(entry.scene);
      const std::string print = fingerprint(obj, settings);
      std::vector<std::string> outputs;
      for (const auto& format : settings["outputs"])
        outputs.push_back((dir / (entry.name + "." + format.get<std::string>())).string());
      // "lightmap": true bakes DIR/<name>/<name>.exr; with it each OBJ also writes its MTL.
      std::string lightmap;
      std::vector<std::string> files = outputs;
      if (settings["lightmap"].get<bool>()) {
        lightmap = (dir / (entry.name + ".exr")).string();
        files.push_back(lightmap);
        files.push_back(app::lightmapPngPath(lightmap).string());
        for (const auto& out : outputs)
          if (fs::path(out).extension() == ".obj") files.push_back(lightmapMtlPath(out).string());
      }
      const fs::path reportPath = dir / "report.json";
      if (auto faces = args.force ? std::nullopt : upToDate(reportPath, print, files)) {
        outcome.status = Status::Skipped;
        outcome.faces = faces;
        event = "skipped";
      } else {
        const app::RefineJob job = makeJob(obj, settings, outputs, lightmap, threadsPerScene);
        app::JobCallbacks callbacks;
        callbacks.log = [&](const std::string& line) {
          if (line.rfind("warning: ", 0) == 0) progress.warning(entry.name, line);
        };
        callbacks.cancel = &stop;
        const app::RefineResult result = app::runJob(job, callbacks);
        json report = app::reportJson(result);
        report["batch"] = {{"fingerprint", print},
                           {"name", entry.name},
                           {"manifest", args.manifest},
                           {"version", RADMESH_VERSION},
                           {"effective_settings", settings}};
        // The report comes last: its presence (with the fingerprint) says the outputs are complete.
        writeText(reportPath, report.dump(2) + "\n");
        fs::remove(dir / "error.txt", ec);
        outcome.status = Status::Done;
        outcome.faces = result.facesWritten;
        outcome.rays = app::runCost(result).totalRays();
      }
    } catch (const Cancelled&) {
      outcome.status = Status::Interrupted;
      outcome.error = "interrupted";
      event = "interrupted";
    } catch (const std::exception& e) {
      outcome.status = Status::Failed;
      outcome.error = e.what();
      event = "failed";
      // A report from an earlier run would describe outputs this run did not make.
      fs::remove(dir / "report.json", ec);
      try {
        fs::create_directories(dir, ec);
        writeText(dir / "error.txt", outcome.error + "\n");
      } catch (const std::exception&) {
        // The summary still names the failure; an unwritable folder must not stop the batch.
      }
    }
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.event(event, entry.name, i, &outcome);
  };

  {
    StopOnSignal signals(stop);
    std::vector<std::thread> workers;
    const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(args.jobs), selected.size());
    for (std::size_t w = 0; w < count; ++w)
      workers.emplace_back([&] {
        for (std::size_t i; !stop.cancelled() && (i = next.fetch_add(1)) < selected.size();) runOne(i);
      });
    for (auto& w : workers) w.join();
  }
  progress.finish();

  // Summary table on stdout.
  std::size_t width = 5;
  for (const auto& s : selected) width = std::max(width, s.name.size());
  std::size_t counts[5] = {};
  std::printf("%-*s  %-11s  %9s  %9s  %9s\n", static_cast<int>(width), "scene", "status", "faces", "M rays", "seconds");
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const Outcome& o = outcomes[i];
    ++counts[static_cast<int>(o.status)];
    const std::string faces = o.faces ? std::to_string(*o.faces) : "-";
    char rays[32] = "-";
    if (o.rays) std::snprintf(rays, sizeof rays, "%.2f", static_cast<double>(*o.rays) * 1e-6);
    std::printf("%-*s  %-11s  %9s  %9s  %9.2f\n", static_cast<int>(width), selected[i].name.c_str(), statusName(o.status),
                faces.c_str(), rays, o.seconds);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - runStart).count();
  std::printf("%zu scenes: %zu done, %zu skipped, %zu failed", selected.size(), counts[1], counts[2], counts[3]);
  if (counts[4] + counts[0] > 0) std::printf(", %zu interrupted, %zu not run", counts[4], counts[0]);
  std::printf(" (%.1f s)\n", total);
  for (std::size_t i = 0; i < selected.size(); ++i)
    if (outcomes[i].status == Status::Failed) std::printf("failed %s: %s\n", selected[i].name.c_str(), outcomes[i].error.c_str());
  std::fflush(stdout);
  if (stop.cancelled()) {
    std::fprintf(stderr, "radmesh: interrupted; finished scenes are intact, unfinished ones left no files\n");
    return 130;
  }
  return counts[3] > 0 ? 1 : 0;
}

}  // namespace

CommandRunner addBatchCommand(CLI::App& app) {
  auto args = std::make_shared<BatchArguments>();
  // The keys come from the schema, so the help cannot fall behind the manifest check.
  std::string keys;
  for (auto key : app::manifestKeys()) keys += (keys.empty() ? "" : ", ") + std::string(key);
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Refine many scenes: DIR/<name>/<name>.<format> and DIR/<name>/report.json per scene.\n"
      "MANIFEST is JSON {\"defaults\": {...}, \"scenes\": [{\"scene\": PATH, \"name\": ..., options...}]}, a text\n"
      "file of paths (one per line, # comments) or a quoted glob pattern. Relative paths are relative to\n"
      "the manifest's folder. Option keys: the refine options with '_':\n" +
          keys +
          ".\n"
          "Precedence: built-in < --config < manifest defaults < scene entry < command line.\n"
          "Up-to-date scenes (same inputs, settings and version) are skipped unless --force.\n"
          "Exit codes: 0 all done, 1 a scene failed or the manifest is bad, 2 usage, 130 interrupted.");
  cmd->add_option("MANIFEST", args->manifest, "JSON manifest, list of paths, or quoted glob pattern");
  cmd->add_option("-o,--output", args->outputDir, "Output folder (one sub-folder per scene)");
  cmd->add_option("-j,--jobs", args->jobs, "Scenes solved in parallel (threads per scene: max(1, cores / N) unless set)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "i/n: only scenes i, i+n, i+2n, ... (0-based), to spread a manifest over machines");
  cmd->add_option("--config", args->config, "JSON file of default settings (the manifest's \"defaults\" keys)");
  cmd->add_flag("--print-config", args->printConfig,
                "Print every setting with its default and effective value as JSON, then exit");
  cmd->add_flag("--force", args->force, "Solve every scene, even up-to-date ones");
  args->overrides.add(cmd, app::manifestKeys(), "(overrides the manifest)");
  return [args] { return runBatch(*args); };
}

}  // namespace radmesh::cli
