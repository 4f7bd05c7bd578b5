// End-to-end tests of `radmesh batch` (manifests, skipping, sharding, -j, Ctrl-C, config) and of
// `radmesh refine --max-faces`: runs the built executable in fresh scratch directories.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A fresh <tmp>/radmesh-batch-<pid>-<test>/ with in/, out/ and capture/, removed afterwards.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            ("radmesh-batch-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(root_);
    for (const char* d : {"in", "out", "capture"}) fs::create_directories(root_ / d);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  const fs::path& root() const { return root_; }
  fs::path in() const { return root_ / "in"; }
  fs::path out() const { return root_ / "out"; }

 private:
  fs::path root_;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

struct RunResult {
  int exitCode = -1;  ///< exit status, or 128 + signal when killed
  std::string out, err, command;
};

/// Starts radmesh in the scratch root with stdout/stderr to files and SIGINT at its default
/// disposition (a shell would ignore it for a background job); returns the pid.
pid_t start(const Scratch& s, const std::vector<std::string>& args) {
  const std::string outPath = (s.root() / "capture" / "stdout").string(), errPath = (s.root() / "capture" / "stderr").string();
  std::vector<std::string> argv = {RADMESH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (::chdir(s.root().c_str()) != 0) ::_exit(127);
    const int o = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
              e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int n = ::open("/dev/null", O_RDONLY);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::dup2(n, 0);
    ::signal(SIGINT, SIG_DFL);
    ::unsetenv("RADMESH_DATA_DIR");  // built-in scenes from the source tree
    std::vector<char*> cargs;
    for (auto& a : argv) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    ::execv(cargs[0], cargs.data());
    ::_exit(127);
  }
  return pid;
}

RunResult finish(const Scratch& s, pid_t pid, const std::vector<std::string>& args) {
  RunResult r;
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  r.out = readFile(s.root() / "capture" / "stdout");
  r.err = readFile(s.root() / "capture" / "stderr");
  r.command = "radmesh";
  for (const auto& a : args) r.command += " " + a;
  return r;
}

RunResult run(const Scratch& s, const std::vector<std::string>& args) { return finish(s, start(s, args), args); }

std::string describe(const RunResult& r) {
  return "command: " + r.command + " (in the scratch root)\nexit code: " + std::to_string(r.exitCode) + "\n--- stdout ---\n" +
         r.out + "\n--- stderr ---\n" + r.err;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// The JSON progress lines (stderr is a file here, so batch writes JSON lines): event by scene.
std::multiset<std::string> events(const RunResult& r, const std::string& event) {
  std::multiset<std::string> scenes;
  std::istringstream lines(r.err);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] != '{') continue;
    const json j = json::parse(line);  // throws (fails the test) on a malformed progress line
    if (j.at("event") == event) scenes.insert(j.at("scene").get<std::string>());
  }
  return scenes;
}

/// Every file below dir whose name starts with '.': AtomicFile temporaries.
std::vector<std::string> hiddenFiles(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().front() == '.') found.push_back(e.path().string());
  return found;
}

/// Face count from a PLY header (the header is ASCII whatever the body's format).
long plyFaces(const fs::path& path) {
  std::istringstream header(readFile(path));
  std::string line;
  while (std::getline(header, line) && line != "end_header")
    if (line.rfind("element face ", 0) == 0) return std::stol(line.substr(13));
  return -1;
}

/// The squares scene copied from the built-ins, as a user's OBJ file.
void copySquares(const fs::path& dir, const std::string& stem) {
  const fs::path data = fs::path(RADMESH_DATA_DIR) / "scenes";
  std::string obj = readFile(data / "parallel_squares.obj");
  writeFile(dir / (stem + ".obj"), obj);
  writeFile(dir / "parallel_squares.mtl", readFile(data / "parallel_squares.mtl"));
}

// Small solves: ~0.1 s each. The scenes' results do not matter here, only what batch does.
// Settings for tests of the batch's bookkeeping, not of accuracy: few rays, and the vertex
// gather without its near-hit gathers and with 4 fit points per face (the defaults take 3-6x
// its rays).
const json kFast = {{"rays", 3000},           {"average", 0},          {"iterations", 5},
                    {"near_hit_radius", 0},   {"vertex_precision", 0}, {"vertex_fit", 4}};

TEST(Batch, BrokenSceneFailsAloneRerunSkipsAndAnEditReruns) {
  Scratch s;
  copySquares(s.in(), "squares");
  writeFile(s.in() / "broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");  // index 7 does not exist
  json manifest = {{"defaults", kFast},
                   {"scenes", {{{"scene", "squares.obj"}}, {{"scene", "furnace-cube"}}, {{"scene", "broken.obj"}}}}};
  writeFile(s.in() / "m.json", manifest.dump());
  const std::vector<std::string> args = {"batch", "in/m.json", "-o", "out/b"};

  const RunResult first = run(s, args);
  ASSERT_EQ(first.exitCode, 1) << describe(first);
  EXPECT_TRUE(fs::is_regular_file(s.out() / "b/squares/squares.ply")) << describe(first);
  EXPECT_TRUE(fs::is_regular_file(s.out() / "b/furnace-cube/furnace-cube.ply"));
  EXPECT_TRUE(fs::is_regular_file(s.out() / "b/squares/report.json"));
  EXPECT_FALSE(fs::exists(s.out() / "b/broken/broken.ply"));
  EXPECT_TRUE(contains(readFile(s.out() / "b/broken/error.txt"), "broken.obj")) << "error.txt names the file";
  EXPECT_TRUE(contains(first.out, "failed broken")) << describe(first);
  EXPECT_EQ(events(first, "failed"), std::multiset<std::string>{"broken"});
  EXPECT_EQ(events(first, "done"), (std::multiset<std::string>{"squares", "furnace-cube"}));
  EXPECT_TRUE(hiddenFiles(s.out()).empty());
  const std::string plyBefore = readFile(s.out() / "b/furnace-cube/furnace-cube.ply");

  const RunResult second = run(s, args);
  EXPECT_EQ(second.exitCode, 1) << describe(second);  // broken still fails
  EXPECT_EQ(events(second, "skipped"), (std::multiset<std::string>{"squares", "furnace-cube"})) << describe(second);
  EXPECT_TRUE(events(second, "done").empty());

  // Editing the OBJ (its contents are hashed, not its time stamp) re-runs that scene only.
  writeFile(s.in() / "squares.obj", readFile(s.in() / "squares.obj") + "# edited\n");
  const RunResult third = run(s, args);
  EXPECT_EQ(events(third, "done"), std::multiset<std::string>{"squares"}) << describe(third);
  EXPECT_EQ(events(third, "skipped"), std::multiset<std::string>{"furnace-cube"});
  EXPECT_EQ(readFile(s.out() / "b/furnace-cube/furnace-cube.ply"), plyBefore);

  // --force re-runs everything; a changed setting re-runs too.
  const RunResult forced = run(s, {"batch", "in/m.json", "-o", "out/b", "--force"});
  EXPECT_EQ(events(forced, "done"), (std::multiset<std::string>{"squares", "furnace-cube"})) << describe(forced);
  const RunResult reseeded = run(s, {"batch", "in/m.json", "-o", "out/b", "--seed", "9"});
  EXPECT_EQ(events(reseeded, "done"), (std::multiset<std::string>{"squares", "furnace-cube"})) << describe(reseeded);
}

TEST(Batch, ManifestErrorsExitOneNamingFileAndKey) {
  // A bad manifest is bad input (exit 1, like a bad scene file), not a bad command line (2).
  Scratch s;
  writeFile(s.in() / "typo.json", json({{"defaults", {{"epss", 1e-3}}}, {"scenes", {"furnace-cube"}}}).dump());
  RunResult r = run(s, {"batch", "in/typo.json", "-o", "out/b"});
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "in/typo.json") && contains(r.err, "'epss'")) << describe(r);

  writeFile(s.in() / "scene_typo.json", json({{"scenes", {{{"scene", "furnace-cube"}, {"outptus", {"ply"}}}}}}).dump());
  r = run(s, {"batch", "in/scene_typo.json", "-o", "out/b"});
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "in/scene_typo.json") && contains(r.err, "scenes[0]") && contains(r.err, "'outptus'"))
      << describe(r);

  writeFile(s.in() / "type.json", json({{"scenes", {{{"scene", "furnace-cube"}, {"rays", "many"}}}}}).dump());
  r = run(s, {"batch", "in/type.json", "-o", "out/b"});
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "'rays'") && contains(r.err, "integer")) << describe(r);

  writeFile(s.in() / "format.json", json({{"scenes", {{{"scene", "furnace-cube"}, {"outputs", {"stl"}}}}}}).dump());
  r = run(s, {"batch", "in/format.json", "-o", "out/b"});
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "\"stl\"")) << describe(r);

  // A number too large for a double: nlohmann throws out_of_range, not parse_error (found by
  // the manifest fuzzer); it must still be an input error naming the file.
  writeFile(s.in() / "overflow.json", R"({"defaults": {"eps": 8e888}, "scenes": ["furnace-cube"]})");
  r = run(s, {"batch", "in/overflow.json", "-o", "out/b"});
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "in/overflow.json") && contains(r.err, "not valid JSON")) << describe(r);
  EXPECT_TRUE(fs::is_empty(s.out())) << "nothing ran";
}

TEST(Batch, BakesLightmapsWithTheManifestsTexelSize) {
  Scratch s;
  copySquares(s.in(), "squares");
  json defaults = kFast;
  defaults["lightmap"] = true;
  defaults["outputs"] = {"obj", "glb"};
  // parallel_squares is two unit squares: texel size 0.05 gives 20 texels per chart side.
  const json manifest = {{"defaults", defaults},
                         {"scenes", {{{"scene", "squares.obj"}, {"texel_size", 0.05}}, {{"scene", "furnace-cube"}}}}};
  writeFile(s.in() / "m.json", manifest.dump());
  const std::vector<std::string> args = {"batch", "in/m.json", "-o", "out/b"};
  const RunResult first = run(s, args);
  ASSERT_EQ(first.exitCode, 0) << describe(first);
  for (const std::string name : {"squares", "furnace-cube"}) {
    const fs::path dir = s.out() / "b" / name;
    EXPECT_TRUE(fs::is_regular_file(dir / (name + ".exr"))) << name;
    EXPECT_TRUE(fs::is_regular_file(dir / (name + ".png"))) << name;
    EXPECT_TRUE(fs::is_regular_file(dir / (name + ".glb"))) << name;
    // The OBJ's material names the atlas's display PNG beside it.
    EXPECT_TRUE(contains(readFile(dir / (name + ".mtl")), "map_Kd " + name + ".png")) << name;
    const json report = json::parse(readFile(dir / "report.json"));
    EXPECT_EQ(report.at("lightmap").at("file"), (fs::path("out/b") / name / (name + ".exr")).string()) << name;
  }
  const json squares = json::parse(readFile(s.out() / "b/squares/report.json"));
  EXPECT_EQ(squares.at("settings").at("texel_size"), 0.05);
  EXPECT_EQ(squares.at("lightmap").at("texel_size"), 0.05);
  EXPECT_EQ(squares.at("lightmap").at("texel_size_automatic"), false);
  const json cube = json::parse(readFile(s.out() / "b/furnace-cube/report.json"));
  EXPECT_EQ(cube.at("lightmap").at("texel_size_automatic"), true);

  // Up to date while the atlas is there; a missing atlas or PNG re-runs that scene.
  const RunResult second = run(s, args);
  EXPECT_EQ(events(second, "skipped"), (std::multiset<std::string>{"squares", "furnace-cube"})) << describe(second);
  fs::remove(s.out() / "b/squares/squares.exr");
  fs::remove(s.out() / "b/furnace-cube/furnace-cube.png");
  const RunResult third = run(s, args);
  EXPECT_EQ(events(third, "done"), (std::multiset<std::string>{"squares", "furnace-cube"})) << describe(third);
  EXPECT_TRUE(fs::is_regular_file(s.out() / "b/squares/squares.exr"));
  EXPECT_TRUE(fs::is_regular_file(s.out() / "b/furnace-cube/furnace-cube.png"));

  // The command line can turn it off again; a texel size without a lightmap is that scene's error.
  const RunResult off = run(s, {"batch", "in/m.json", "-o", "out/c", "--no-lightmap"});
  EXPECT_EQ(off.exitCode, 1) << describe(off);
  EXPECT_EQ(events(off, "failed"), std::multiset<std::string>{"squares"}) << describe(off);
  EXPECT_TRUE(contains(readFile(s.out() / "c/squares/error.txt"), "texel_size")) << describe(off);
  EXPECT_FALSE(fs::exists(s.out() / "c/furnace-cube/furnace-cube.exr"));
  EXPECT_TRUE(fs::is_regular_file(s.out() / "c/furnace-cube/furnace-cube.glb"));
}

TEST(Batch, UsageErrorsExitTwo) {
  Scratch s;
  writeFile(s.in() / "list.txt", "furnace-cube\n");
  for (const auto& args : std::vector<std::vector<std::string>>{{"batch", "in/list.txt", "-o", "out/b", "--shard", "2/2"},
                                                                {"batch", "in/list.txt", "-o", "out/b", "--shard", "1"},
                                                                {"batch", "in/list.txt", "-o", "out/b", "-j", "0"},
                                                                {"batch", "in/list.txt"},
                                                                {"batch", "in/list.txt", "-o", "out/b", "--rays", "lots"},
                                                                {"batch", "in/list.txt", "-o", "out/b", "--eps", "8e888"}}) {
    const RunResult r = run(s, args);
    EXPECT_EQ(r.exitCode, 2) << describe(r);
  }
  const RunResult unknown = run(s, {"bacth"});
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(contains(unknown.err, "known: refine, batch") || contains(unknown.err, "batch")) << describe(unknown);
  EXPECT_TRUE(fs::is_empty(s.out()));
}

TEST(Batch, ShardTakesEveryNthSceneFromAPlainList) {
  Scratch s;
  // A text manifest: built-in names and paths relative to the list's folder, # comments.
  for (const char* stem : {"a", "b", "c", "d", "e"}) copySquares(s.in() / "scenes", stem);
  writeFile(s.in() / "scenes/list.txt", "# five copies\na.obj\nb.obj\n\n  c.obj\nd.obj\ne.obj\n");
  const RunResult r =
      run(s, {"batch", "in/scenes/list.txt", "-o", "out/b", "--shard", "1/2", "--rays", "2000", "--average", "0"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  std::set<std::string> made;
  for (const auto& e : fs::directory_iterator(s.out() / "b")) made.insert(e.path().filename().string());
  EXPECT_EQ(made, (std::set<std::string>{"b", "d"})) << "scenes 1 and 3 of 0..4";
  // A glob over the same folder picks all five; shard 0/2 of it is a, c, e.
  const RunResult g = run(s, {"batch", "in/scenes/*.obj", "-o", "out/g", "--shard", "0/2", "--rays", "2000", "--average", "0"});
  ASSERT_EQ(g.exitCode, 0) << describe(g);
  made.clear();
  for (const auto& e : fs::directory_iterator(s.out() / "g")) made.insert(e.path().filename().string());
  EXPECT_EQ(made, (std::set<std::string>{"a", "c", "e"}));
}

TEST(Batch, ParallelJobsWriteTheSameBytesAsOne) {
  Scratch s;
  json defaults = kFast;
  defaults["outputs"] = {"ply", "obj"};
  const json manifest = {
      {"defaults", defaults},
      {"scenes",
       {"parallel-squares", "furnace-cube", "perpendicular-squares", {{"scene", "closed-cube-lit"}, {"oracle", "power"}}}}};
  writeFile(s.in() / "m.json", manifest.dump());
  const RunResult one = run(s, {"batch", "in/m.json", "-o", "out/j1", "-j", "1"});
  const RunResult two = run(s, {"batch", "in/m.json", "-o", "out/j2", "-j", "2"});
  ASSERT_EQ(one.exitCode, 0) << describe(one);
  ASSERT_EQ(two.exitCode, 0) << describe(two);
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(s.out() / "j1")) {
    const std::string ext = e.path().extension().string();
    if (ext != ".ply" && ext != ".obj") continue;  // reports hold times, which differ
    const fs::path other = s.out() / "j2" / fs::relative(e.path(), s.out() / "j1");
    EXPECT_EQ(readFile(e.path()), readFile(other)) << other;
    ++compared;
  }
  EXPECT_EQ(compared, 8);
}

TEST(Batch, InterruptStopsCleanlyWithExit130) {
  Scratch s;
  // One fast scene, then slow ones (~1-2 s each on one core): the interrupt lands mid-solve.
  json scenes = json::array({{{"scene", "parallel-squares"}, {"rays", 2000}, {"average", 0}}});
  for (int i = 0; i < 5; ++i) scenes.push_back({{"scene", "cornell-box"}, {"name", "slow" + std::to_string(i)}});
  writeFile(s.in() / "m.json", json({{"defaults", {{"rays", 400000}, {"threads", 1}}}, {"scenes", scenes}}).dump());
  const std::vector<std::string> args = {"batch", "in/m.json", "-o", "out/b", "-j", "1"};
  const pid_t pid = start(s, args);
  // Wait until the first scene is done (its JSON line), then a moment so a slow one is solving.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!contains(readFile(s.root() / "capture" / "stderr"), "\"event\":\"done\"") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  const auto sent = std::chrono::steady_clock::now();
  const RunResult r = finish(s, pid, args);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_EQ(r.exitCode, 130) << describe(r);
  EXPECT_LT(seconds, 10.0) << "the running scene is abandoned at its next iteration, not finished";
  EXPECT_TRUE(hiddenFiles(s.out()).empty()) << "temporary files left";
  EXPECT_GT(plyFaces(s.out() / "b/parallel-squares/parallel-squares.ply"), 0) << "the finished scene is intact";
  EXPECT_NO_THROW(json::parse(readFile(s.out() / "b/parallel-squares/report.json")));
  EXPECT_FALSE(fs::exists(s.out() / "b/slow4/slow4.ply")) << "not started after the interrupt";
  EXPECT_TRUE(contains(r.out, "interrupted")) << describe(r);
  // Every scene folder with a mesh has its report (complete), and none has a mesh without one.
  for (const auto& e : fs::directory_iterator(s.out() / "b")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(fs::exists(e.path() / (name + ".ply")), fs::exists(e.path() / "report.json")) << name;
  }
}

TEST(Batch, PrintConfigListsEveryOptionWithItsSource) {
  Scratch s;
  writeFile(s.in() / "config.json", json({{"rays", 5000}, {"oracle", "power"}}).dump());
  const RunResult r = run(s, {"batch", "--config", "in/config.json", "--print-config", "--seed", "7"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const json config = json::parse(r.out);
  // The solver key was added with the gathering solver (a batch must be able to choose it),
  // tonemap with the display mapping's tone curve, lightmap and texel_size so batch bakes
  // lightmaps too, emission, sky and sky_rays with the light for models that have none
  // (issue 11), vertex_rays and display_share with the vertex gather and the display
  // refinement, simplify with the display-mesh simplification (issue 12), and contact_cuts with the
  // contact cuts (issue 10), rays_per_leaf with the averaged iterations' rays that follow the
  // mesh (issue 9), near_hit_radius with the vertex gather's near-hit gathers, vertex_fit with the vertex fit and
  // vertex_precision with its precision pass (issue 10), vertex_error (the stopping rule),
  // fit_rays and vertex_bounce_factor with the display pass's ray budget (issue 23), indirect_reuse
  // with the fit's irradiance caching (issue 23: cost that follows the light).
  const std::vector<std::string> keys = {
      "oracle",   "solver",      "eps",           "samples",  "rays",        "iterations", "average",        "rays_per_leaf",
      "min_area", "max_depth",   "seed",          "threads",  "exposure",    "tonemap",    "triangulate",    "max_faces",
      "emission", "sky",         "sky_rays",      "outputs",  "lightmap",    "texel_size", "lightmap_float", "scene_units",
      "units",    "vertex_rays", "display_share", "simplify", "contact_cuts", "near_hit_radius",
    "vertex_fit", "vertex_precision", "vertex_error", "fit_rays", "vertex_bounce_factor", "indirect_reuse"};
  EXPECT_EQ(config.at("settings").size(), keys.size());
  for (const auto& k : keys) {
    ASSERT_TRUE(config["settings"].contains(k)) << k;
    EXPECT_TRUE(config["settings"][k].contains("default") && config["settings"][k].contains("value")) << k;
  }
  EXPECT_EQ(config["settings"]["rays"]["value"], 5000);
  EXPECT_EQ(config["settings"]["rays"]["default"], 200000);  // SolverOptions' default
  EXPECT_EQ(config["settings"]["oracle"]["value"], "power");
  EXPECT_EQ(config["settings"]["seed"]["value"], 7);
  EXPECT_EQ(config["settings"]["seed"]["source"], "command line");
  EXPECT_EQ(config["settings"]["samples"]["source"], "built-in");

  writeFile(s.in() / "bad_config.json", json({{"ray", 5}}).dump());
  const RunResult bad = run(s, {"batch", "--config", "in/bad_config.json", "--print-config"});
  EXPECT_EQ(bad.exitCode, 1) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "bad_config.json") && contains(bad.err, "'ray'")) << describe(bad);
}

TEST(Batch, PrecedenceSceneOverDefaultsCommandLineOverAll) {
  Scratch s;
  json manifest = {
      {"defaults", {{"rays", 2000}, {"average", 0}, {"seed", 3}}},
      {"scenes", {{{"scene", "furnace-cube"}, {"seed", 4}, {"name", "f"}}, {{"scene", "furnace-cube"}, {"name", "g"}}}}};
  writeFile(s.in() / "m.json", manifest.dump());
  writeFile(s.in() / "c.json", json({{"seed", 2}, {"max_depth", 1}}).dump());
  const RunResult r = run(s, {"batch", "in/m.json", "-o", "out/b", "--config", "in/c.json", "--samples", "4"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const json f = json::parse(readFile(s.out() / "b/f/report.json")), g = json::parse(readFile(s.out() / "b/g/report.json"));
  EXPECT_EQ(f["settings"]["seed"], 4);       // scene over manifest defaults
  EXPECT_EQ(g["settings"]["seed"], 3);       // manifest defaults over config
  EXPECT_EQ(g["settings"]["max_depth"], 1);  // config over built-in
  EXPECT_EQ(g["settings"]["samples"], 4);    // command line over all
  EXPECT_EQ(g["settings"]["rays"], 2000);
}

// "emission" in a manifest is an object of colours, {"NAME": [r, g, b]}: the scene refines as
// `refine --emission NAME=r,g,b` does, byte for byte.
TEST(Batch, EmissionInAManifestIsTheRefineOption) {
  Scratch s;
  const fs::path data = fs::path(RADMESH_DATA_DIR) / "scenes";
  writeFile(s.in() / "dark.obj", readFile(data / "parallel_squares.obj"));
  std::string mtl = readFile(data / "parallel_squares.mtl");
  mtl = mtl.substr(0, mtl.find("Ke "));
  writeFile(s.in() / "parallel_squares.mtl", mtl);
  json manifest = {{"defaults", kFast}, {"scenes", {{{"scene", "dark.obj"}, {"emission", {{"emitter", {1, 1, 1}}}}}}}};
  writeFile(s.in() / "m.json", manifest.dump());
  const RunResult b = run(s, {"batch", "in/m.json", "-o", "out/b"});
  ASSERT_EQ(b.exitCode, 0) << describe(b);
  const RunResult r = run(s, {"refine", "in/dark.obj", "--emission", "emitter=1,1,1", "--rays", "3000", "--average", "0",
                              "--iterations", "5", "--near-hit-radius", "0", "--vertex-precision", "0", "--vertex-fit",
                              "4", "-q", "-o", "out/r.ply"});  // kFast
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_EQ(readFile(s.out() / "b/dark/dark.ply"), readFile(s.out() / "r.ply"));
  // A colour that is not one is an input error naming the entry and the key.
  manifest["scenes"][0]["emission"] = {{"emitter", "bright"}};
  writeFile(s.in() / "m.json", manifest.dump());
  const RunResult bad = run(s, {"batch", "in/m.json", "-o", "out/c"});
  EXPECT_EQ(bad.exitCode, 1) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "scenes[0]: 'emission' for 'emitter' must be a colour")) << describe(bad);
}

// JSON has no integer exponent notation: 2e3 is a float. For a count it is the whole number
// 2000, as `--rays 2e3` is on the command line; a fractional one is still refused.
TEST(Batch, WholeFloatCountsAreIntegersAndFractionalOnesAreRefused) {
  Scratch s;
  writeFile(s.in() / "m.json",
            R"({"defaults": {"rays": 2e3, "average": 0}, "scenes": [{"scene": "furnace-cube", "name": "f"}]})");
  const RunResult r = run(s, {"batch", "in/m.json", "-o", "out/b"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_EQ(json::parse(readFile(s.out() / "b/f/report.json"))["settings"]["rays"], 2000);

  writeFile(s.in() / "half.json", R"({"scenes": [{"scene": "furnace-cube", "samples": 4.5}]})");
  const RunResult half = run(s, {"batch", "in/half.json", "-o", "out/h"});
  EXPECT_EQ(half.exitCode, 1) << describe(half);
  EXPECT_TRUE(contains(half.err, "in/half.json") && contains(half.err, "'samples' must be an integer")) << describe(half);
  EXPECT_FALSE(fs::exists(s.out() / "h/furnace-cube")) << "nothing ran";
}

TEST(RefineMaxFaces, StaysWithinTheBudgetAndReportsTheTrials) {
  Scratch s;
  const RunResult r = run(s, {"refine", "cornell-box", "--max-faces", "300", "--rays", "20000", "--average", "0", "-o",
                              "out/c.ply", "--report", "out/c.json"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const json report = json::parse(readFile(s.out() / "c.json"));
  const json& budget = report.at("face_budget");
  EXPECT_EQ(budget.at("target"), 300);
  const auto faces = budget.at("faces").get<long>();
  EXPECT_LE(faces, 300);
  EXPECT_GE(faces, 150) << "a search that works gets into the budget, not to the 24 unrefined patches";
  EXPECT_LE(budget.at("trials").size(), 12u);
  // The solver's trials aim at its share of the budget (1 − display_share); the display
  // refinement spends the rest, and the report's faces are those written.
  EXPECT_EQ(budget.at("solver_target"), 150);
  EXPECT_LE(budget.at("solver_faces").get<long>(), 150);
  EXPECT_EQ(report["counts"]["leaves"].get<long>(), faces) << "the faces reported are the mesh written";
  EXPECT_EQ(plyFaces(s.out() / "c.ply"), faces);
  EXPECT_DOUBLE_EQ(report["settings"]["eps"].get<double>(), budget["eps"].get<double>());
  EXPECT_TRUE(contains(r.out, "face budget 300")) << describe(r);
  bool chosenIsATrial = false;
  for (const auto& t : budget["trials"])
    chosenIsATrial = chosenIsATrial || (t["eps"] == budget["eps"] && t["faces"] == budget["solver_faces"]);
  EXPECT_TRUE(chosenIsATrial);

  // Without the vertex gather there is no display refinement, so the solver gets the whole
  // budget (it wrote about half of it before: 405 faces for --max-faces 816).
  const RunResult plain = run(s, {"refine", "cornell-box", "--max-faces", "300", "--rays", "20000", "--average", "0",
                                  "--vertex-rays", "0", "-o", "out/p.ply", "--report", "out/p.json"});
  ASSERT_EQ(plain.exitCode, 0) << describe(plain);
  const json plainReport = json::parse(readFile(s.out() / "p.json"));
  EXPECT_EQ(plainReport.at("face_budget").at("solver_target"), 300);
  EXPECT_LE(plyFaces(s.out() / "p.ply"), 300);
  EXPECT_GT(plyFaces(s.out() / "p.ply"), 150) << describe(plain);

  const RunResult tooFew = run(s, {"refine", "cornell-box", "--max-faces", "10", "-o", "out/d.ply"});
  EXPECT_EQ(tooFew.exitCode, 1) << describe(tooFew);
  // 39: the patches meshed, after the contact cuts (24 read; see Refine.CornellBoxWrites...).
  EXPECT_TRUE(contains(tooFew.err, "39 patches")) << describe(tooFew);
  EXPECT_FALSE(fs::exists(s.out() / "d.ply"));
}

}  // namespace
