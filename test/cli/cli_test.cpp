// End-to-end tests of the radmesh command line: runs the built executable in a fresh scratch
// directory per test and checks exit codes, messages, stdout/stderr separation and the files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Scratch directories and running the executable

/// A fresh <tmp>/radmesh-cli-<pid>-<suite>-<test>/ with in/ (inputs), out/ (outputs) and
/// capture/ (stdout, stderr), removed afterwards. Outputs go to out/ so that "nothing was left
/// behind" is simply "out/ is empty", hidden temporaries included.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised test names contain '/'
    root_ = fs::temp_directory_path() / ("radmesh-cli-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(root_);
    fs::create_directories(root_ / "in");
    fs::create_directories(root_ / "out");
    fs::create_directories(root_ / "capture");
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  const fs::path& root() const { return root_; }
  fs::path in() const { return root_ / "in"; }
  fs::path out() const { return root_ / "out"; }
  fs::path capture() const { return root_ / "capture"; }

 private:
  fs::path root_;
};

/// Names of all entries of dir (hidden ones included), sorted; empty if dir does not exist.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << "cannot write test input " << path;
}

/// POSIX shell single-quoting: 'it'\''s' — safe for spaces, non-ASCII and quotes.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int exitCode = -1;  ///< the process's exit status; 128 + signal if it was killed (a crash)
  std::string out, err;
  std::string command;
};

/// Runs radmesh with args in the scratch root (so relative paths like out/a.ply work), with
/// stdout and stderr captured separately. RADMESH_DATA_DIR is removed from the environment so
/// built-in scenes come from the source tree whatever the caller's environment holds; env
/// entries ("NAME=value") are then added.
RunResult run(const Scratch& scratch, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  RunResult r;
  r.command = "cd " + quote(scratch.root().string()) + " && env -u RADMESH_DATA_DIR";
  for (const auto& e : env) r.command.append(" ").append(quote(e));
  r.command.append(" ").append(quote(RADMESH_EXE));
  // append() rather than `" " + quote(a)`: GCC 12 warns falsely (-Wrestrict) on the latter.
  for (const auto& a : args) r.command.append(" ").append(quote(a));
  const fs::path outFile = scratch.capture() / "stdout", errFile = scratch.capture() / "stderr";
  const std::string full = r.command + " >" + quote(outFile.string()) + " 2>" + quote(errFile.string()) + " </dev/null";
  const int status = std::system(full.c_str());
  if (status == -1) throw std::runtime_error("std::system failed for: " + full);
  if (WIFEXITED(status))
    r.exitCode = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    r.exitCode = 128 + WTERMSIG(status);
  r.out = readFile(outFile);
  r.err = readFile(errFile);
  return r;
}

/// Everything a failed expectation needs to be reproduced by hand.
std::string describe(const RunResult& r) {
  return "command: " + r.command + "\nexit code: " + std::to_string(r.exitCode) + "\n--- stdout ---\n" + r.out +
         "\n--- stderr ---\n" + r.err;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// True when text has no control bytes other than newline and tab (bytes >= 0x80 are allowed:
/// UTF-8 file names). A message with raw NULs or escape codes is unreadable on a terminal.
bool isPrintable(const std::string& text) {
  return std::none_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && u != '\n' && u != '\t') || u == 0x7f;
  });
}

// ---------------------------------------------------------------------------------------------
// Independent minimal readers for the outputs (not the writers' code)

struct PlyProperty {
  std::string type;       ///< scalar type, or the index type of a list
  std::string countType;  ///< list count type; empty for scalars
  std::string name;
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};
struct Ply {
  std::vector<PlyElement> elements;
  std::vector<std::array<double, 3>> vertexRadiosity;
  std::vector<std::array<int, 3>> vertexColour;
  std::vector<std::array<double, 3>> vertexPosition;
  std::vector<std::vector<long long>> faces;
  const PlyElement* element(const std::string& name) const {
    for (const auto& e : elements)
      if (e.name == name) return &e;
    return nullptr;
  }
  bool hasProperty(const std::string& elementName, const std::string& type, const std::string& name) const {
    const PlyElement* e = element(elementName);
    if (!e) return false;
    return std::any_of(e->properties.begin(), e->properties.end(),
                       [&](const PlyProperty& p) { return p.name == name && p.type == type && p.countType.empty(); });
  }
};

std::size_t plySize(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {
      {"char", 1}, {"uchar", 1}, {"int8", 1},  {"uint8", 1},  {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
      {"int", 4},  {"uint", 4},  {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  if (it == sizes.end()) throw std::runtime_error("PLY: unknown type " + type);
  return it->second;
}

/// Reads one little-endian value of a PLY type as a double (the test machine is little-endian,
/// checked in parsePly by reading a known header).
double plyValue(const std::string& bytes, std::size_t& at, const std::string& type) {
  const std::size_t n = plySize(type);
  if (at + n > bytes.size()) throw std::runtime_error("PLY: body ends early");
  const char* p = bytes.data() + at;
  at += n;
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return v;
  };
  if (type == "char" || type == "int8") return load(std::int8_t{});
  if (type == "uchar" || type == "uint8") return load(std::uint8_t{});
  if (type == "short" || type == "int16") return load(std::int16_t{});
  if (type == "ushort" || type == "uint16") return load(std::uint16_t{});
  if (type == "int" || type == "int32") return load(std::int32_t{});
  if (type == "uint" || type == "uint32") return load(std::uint32_t{});
  if (type == "float" || type == "float32") return load(float{});
  return load(double{});
}

/// Parses a binary_little_endian PLY with any vertex/face layout; throws on malformed files.
Ply parsePly(const std::string& bytes) {
  const std::uint16_t probe = 1;
  std::uint8_t first;
  std::memcpy(&first, &probe, 1);
  if (first != 1) throw std::runtime_error("test reader assumes a little-endian machine");

  const std::string endHeader = "end_header\n";
  const std::size_t headerEnd = bytes.find(endHeader);
  if (bytes.rfind("ply\n", 0) != 0 || headerEnd == std::string::npos) throw std::runtime_error("PLY: no ply/end_header");
  std::istringstream header(bytes.substr(0, headerEnd));
  Ply ply;
  std::string line;
  bool sawFormat = false;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") throw std::runtime_error("PLY: format " + format);
      sawFormat = true;
    } else if (keyword == "element") {
      PlyElement e;
      words >> e.name >> e.count;
      ply.elements.push_back(e);
    } else if (keyword == "property") {
      if (ply.elements.empty()) throw std::runtime_error("PLY: property before element");
      PlyProperty p;
      words >> p.type;
      if (p.type == "list") words >> p.countType >> p.type;
      words >> p.name;
      ply.elements.back().properties.push_back(p);
    }
  }
  if (!sawFormat) throw std::runtime_error("PLY: no format line");

  std::size_t at = headerEnd + endHeader.size();
  for (const auto& e : ply.elements) {
    for (std::size_t i = 0; i < e.count; ++i) {
      std::array<double, 3> radiosity{}, position{};
      std::array<int, 3> colour{};
      std::vector<long long> indices;
      for (const auto& p : e.properties) {
        if (!p.countType.empty()) {
          const auto n = static_cast<std::size_t>(plyValue(bytes, at, p.countType));
          for (std::size_t k = 0; k < n; ++k) indices.push_back(static_cast<long long>(plyValue(bytes, at, p.type)));
          continue;
        }
        const double v = plyValue(bytes, at, p.type);
        if (p.name == "x") position[0] = v;
        if (p.name == "y") position[1] = v;
        if (p.name == "z") position[2] = v;
        if (p.name == "radiosity_r") radiosity[0] = v;
        if (p.name == "radiosity_g") radiosity[1] = v;
        if (p.name == "radiosity_b") radiosity[2] = v;
        if (p.name == "red") colour[0] = static_cast<int>(v);
        if (p.name == "green") colour[1] = static_cast<int>(v);
        if (p.name == "blue") colour[2] = static_cast<int>(v);
      }
      if (e.name == "vertex") {
        ply.vertexRadiosity.push_back(radiosity);
        ply.vertexColour.push_back(colour);
        ply.vertexPosition.push_back(position);
      }
      if (e.name == "face") ply.faces.push_back(indices);
    }
  }
  if (at != bytes.size()) throw std::runtime_error("PLY: " + std::to_string(bytes.size() - at) + " bytes after the last element");
  return ply;
}

struct Obj {
  std::size_t vertices = 0;  ///< `v` lines, each with exactly x y z r g b
  std::size_t faces = 0;
  bool coloursInUnitRange = true;
  bool indicesInRange = true;
  bool everyVertexHasColour = true;
};

Obj parseObj(const std::string& text) {
  Obj obj;
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<long long>> faces;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "v") {
      std::vector<double> values;
      double v;
      while (words >> v) values.push_back(v);
      ++obj.vertices;
      if (values.size() != 6 || !words.eof()) {
        obj.everyVertexHasColour = false;
        continue;
      }
      for (int c = 3; c < 6; ++c) obj.coloursInUnitRange &= values[c] >= 0 && values[c] <= 1;
    } else if (keyword == "f") {
      std::vector<long long> face;
      std::string corner;
      while (words >> corner) face.push_back(std::stoll(corner.substr(0, corner.find('/'))));
      faces.push_back(face);
    }
  }
  obj.faces = faces.size();
  for (const auto& f : faces)
    for (long long i : f) obj.indicesInRange &= i >= 1 && i <= static_cast<long long>(obj.vertices);
  return obj;
}

nlohmann::json readJson(const fs::path& path) { return nlohmann::json::parse(readFile(path)); }

// ---------------------------------------------------------------------------------------------
// Small scenes written by the tests

/// Two opposed unit squares: the top one emits (Ke = 1), the bottom one reflects (Kd = 0.5).
/// Line numbers matter to the error tests: `v 1 0 1` is line 4, `f 1 2 3 4` line 11,
/// `usemtl white` line 10, `mtllib` line 1.
std::string twoSquaresObj(const std::string& mtl = "squares.mtl") {
  return "mtllib " + mtl +
         "\n"
         "v 0 0 0\n"
         "v 0 0 1\n"
         "v 1 0 1\n"
         "v 1 0 0\n"
         "v 0 1 0\n"
         "v 1 1 0\n"
         "v 1 1 1\n"
         "v 0 1 1\n"
         "usemtl white\n"
         "f 1 2 3 4\n"
         "usemtl light\n"
         "f 5 6 7 8\n";
}
const char* const kSquaresMtl =
    "newmtl white\n"
    "Kd 0.5 0.5 0.5\n"
    "newmtl light\n"
    "Kd 0 0 0\n"
    "Ke 1 1 1\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test bug: '" + from + "' not in scene text");
  return text.replace(at, from.size(), to);
}

// Small settings keep every run well under a second: 20000 first-iteration rays on the
// Cornell box take ~0.05 s on one core.
// Settings for tests of the command line, not of accuracy: fewer rays, and the vertex gather
// without its near-hit gathers and with 4 fit points per face (the defaults take 3-6x its rays).
const std::vector<std::string> kFast = {"--rays",           "20000", "--near-hit-radius", "0",
                                        "--vertex-precision", "0",   "--vertex-fit",      "4"};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ---------------------------------------------------------------------------------------------
// Help, version, usage errors

// Every option `refine` accepts; --help must document each.
const std::vector<std::string> kRefineOptions = {"-o",       "--output",      "--oracle",   "--eps",      "--samples",
                                                 "--rays",   "--iterations",  "--average",  "--min-area", "--max-depth",
                                                 "--seed",   "--threads",     "--exposure", "--tonemap",  "--triangulate",
                                                 "--units",  "--scene-units", "--report",   "-q",         "--quiet",
                                                 "--solver", "SCENE"};

TEST(Help, TopLevelHelpExitsZeroAndNamesTheSubcommandAndExitCodes) {
  Scratch s;
  const RunResult r = run(s, {"--help"});
  EXPECT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, "refine")) << describe(r);
  EXPECT_TRUE(contains(r.out, "--version")) << describe(r);
  EXPECT_TRUE(contains(r.out, "Exit codes")) << describe(r);
  EXPECT_EQ(r.err, "") << describe(r);
}

TEST(Help, RefineHelpExitsZeroAndMentionsEveryOption) {
  Scratch s;
  const RunResult r = run(s, {"refine", "--help"});
  EXPECT_EQ(r.exitCode, 0) << describe(r);
  for (const auto& option : kRefineOptions) EXPECT_TRUE(contains(r.out, option)) << option << " missing\n" << describe(r);
  // The oracle names are the allowed values of --oracle; the user has to be able to find them.
  for (const char* oracle : {"power", "smooth", "mi"}) EXPECT_TRUE(contains(r.out, oracle)) << describe(r);
  EXPECT_EQ(r.err, "") << describe(r);
  EXPECT_TRUE(entries(s.out()).empty());
}

TEST(Help, VersionPrintsTheProjectVersion) {
  Scratch s;
  const RunResult r = run(s, {"--version"});
  EXPECT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_TRUE(contains(r.out, RADMESH_EXPECTED_VERSION)) << describe(r);
}

struct UsageCase {
  std::string name;
  std::vector<std::string> args;  ///< the whole command line after the executable
  std::string mentions;           ///< the message must name this (the option at fault)
};

/// gtest prints a failing parameter with this instead of a hex dump.
void PrintTo(const UsageCase& c, std::ostream* os) { *os << c.name; }

class UsageError : public ::testing::TestWithParam<UsageCase> {};

// A usage error exits 2 before any work, says which option is wrong on stderr (nothing on
// stdout) and writes neither the mesh nor the report.
TEST_P(UsageError, ExitsTwoNamingTheOptionAndWritesNothing) {
  Scratch s;
  const RunResult r = run(s, GetParam().args);
  EXPECT_EQ(r.exitCode, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, GetParam().mentions)) << "message should name " << GetParam().mentions << "\n" << describe(r);
  EXPECT_EQ(r.out, "") << describe(r);
  // "  iteration N (at most M)" is the solver's progress line.
  EXPECT_FALSE(contains(r.err, "  iteration ")) << "work started before the usage error\n" << describe(r);
  EXPECT_TRUE(entries(s.out()).empty()) << "left in out/: " << ::testing::PrintToString(entries(s.out())) << "\n" << describe(r);
}

std::vector<std::string> refineWith(const std::vector<std::string>& extra) {
  return concat({"refine", "cornell-box", "-o", "out/a.ply", "--report", "out/r.json"}, extra);
}

INSTANTIATE_TEST_SUITE_P(
    Cli, UsageError,
    ::testing::Values(UsageCase{"NoSubcommand", {}, "subcommand"}, UsageCase{"UnknownSubcommand", {"frobnicate"}, "frobnicate"},
                      UsageCase{"UnknownOption", refineWith({"--bogus"}), "--bogus"},
                      UsageCase{"MissingOutput", {"refine", "cornell-box"}, "--output"},
                      UsageCase{"MissingScene", {"refine", "-o", "out/a.ply"}, "SCENE"},
                      UsageCase{"UnknownOracle", refineWith({"--oracle", "foo"}), "--oracle"},
                      UsageCase{"UnknownSolver", refineWith({"--solver", "foo"}), "--solver"},
                      UsageCase{"EpsNotANumber", refineWith({"--eps", "abc"}), "--eps"},
                      UsageCase{"EpsZero", refineWith({"--eps", "0"}), "--eps"},
                      UsageCase{"EpsNaN", refineWith({"--eps", "nan"}), "--eps"},
                      UsageCase{"SamplesOne", refineWith({"--samples", "1"}), "--samples"},
                      UsageCase{"SamplesNotInteger", refineWith({"--samples", "2.5"}), "--samples"},
                      UsageCase{"MinAreaZero", refineWith({"--min-area", "0"}), "--min-area"},
                      UsageCase{"RaysZero", refineWith({"--rays", "0"}), "--rays"},
                      UsageCase{"RaysNegative", refineWith({"--rays", "-5"}), "--rays"},
                      // Exponent notation is accepted for counts only when it names a whole number.
                      UsageCase{"RaysFractionalExponent", refineWith({"--rays", "2.5e0"}), "--rays"},
                      UsageCase{"RaysExponentGarbage", refineWith({"--rays", "2e4x"}), "--rays"},
                      UsageCase{"MaxFacesNegativeExponent", refineWith({"--max-faces", "-1e3"}), "--max-faces"},
                      UsageCase{"IterationsZero", refineWith({"--iterations", "0"}), "--iterations"},
                      UsageCase{"AverageNegative", refineWith({"--average", "-1"}), "--average"},
                      UsageCase{"MaxDepthTooDeep", refineWith({"--max-depth", "25"}), "--max-depth"},
                      UsageCase{"ThreadsNegative", refineWith({"--threads", "-1"}), "--threads"},
                      // A negative seed must not silently wrap to 2^64 - 1 (the help says UINT).
                      UsageCase{"SeedNegative", refineWith({"--seed", "-1"}), "--seed"},
                      // Exposure is a positive scale or 0 (automatic); a negative or NaN one is meaningless.
                      UsageCase{"ExposureNegative", refineWith({"--exposure", "-1"}), "--exposure"},
                      UsageCase{"ExposureNaN", refineWith({"--exposure", "nan"}), "--exposure"},
                      // The format comes from the extension; an unknown one is refused before the solve.
                      UsageCase{
                          "UnknownOutputExtension", {"refine", "cornell-box", "-o", "out/a.ply", "-o", "out/b.stl"}, ".stl"},
                      UsageCase{"OutputWithoutExtension", {"refine", "cornell-box", "-o", "out/mesh"}, "out/mesh"}),
    [](const ::testing::TestParamInfo<UsageCase>& p) { return p.param.name; });

// One settings schema: the same bad value is refused with the same words by every front end
// that takes the setting — refine, render SCENE, compare (as a list item), a batch override and
// a manifest (which names the key as written there) — each before any work starts.
TEST(Settings, TheSameBadValueGetsTheSameMessageEverywhere) {
  struct Case {
    std::string flag, key, value, problem;
  };
  const std::vector<Case> cases{{"--samples", "samples", "1", "must be between 2 and 1024 (got 1)"},
                                {"--rays", "rays", "0", "must be between 1 and 1e10 (got 0)"},
                                {"--min-area", "min_area", "2", "must be between 1e-8 and 1 (got 2"},
                                {"--oracle", "oracle", "foo", "must be one of power, smooth, mi, uniform (got \"foo\")"}};
  for (const auto& c : cases) {
    Scratch s;
    const std::string expected = c.flag + " " + c.problem;
    const std::vector<std::vector<std::string>> commands{
        {"refine", "cornell-box", "-o", "out/a.ply", c.flag, c.value},
        {"render", "cornell-box", "-o", "out/a.png", c.flag, c.value},
        {"batch", "in/m.json", "-o", "out/batch", c.flag, c.value},
    };
    writeFile(s.in() / "m.json", R"({"scenes": ["furnace-cube"]})");
    for (const auto& args : commands) {
      const RunResult r = run(s, args);
      EXPECT_EQ(r.exitCode, 2) << describe(r);
      EXPECT_TRUE(contains(r.err, expected)) << "expected '" << expected << "'\n" << describe(r);
      EXPECT_TRUE(entries(s.out()).empty()) << describe(r);
    }
    // compare takes lists: each item is checked as refine checks the one value.
    const std::string listFlag = c.flag == "--oracle" ? "--oracles" : c.flag == "--min-area" ? "" : c.flag;
    if (!listFlag.empty()) {
      const RunResult r = run(s, {"compare", "cornell-box", "-o", "out/cmp", "--quick", listFlag, c.value});
      EXPECT_EQ(r.exitCode, 2) << describe(r);
      EXPECT_TRUE(contains(r.err, listFlag + " " + c.problem)) << describe(r);
      EXPECT_FALSE(contains(r.err, "reference")) << "the reference was computed before the usage error\n" << describe(r);
    }
    // A manifest names the key (and the file and entry): the problem's words are the same.
    const std::string value = c.key == "oracle" ? "\"" + c.value + "\"" : c.value;
    writeFile(s.in() / "bad.json", R"({"scenes": [{"scene": "furnace-cube", ")" + c.key + "\": " + value + "}]}");
    const RunResult m = run(s, {"batch", "in/bad.json", "-o", "out/batch"});
    EXPECT_EQ(m.exitCode, 1) << describe(m);
    EXPECT_TRUE(contains(m.err, "in/bad.json: scenes[0]: '" + c.key + "' " + c.problem)) << describe(m);
  }
}

// ---------------------------------------------------------------------------------------------
// A successful run

TEST(Refine, CornellBoxWritesConsistentPlyObjAndReport) {
  Scratch s;
  const RunResult r =
      run(s, concat({"refine", "cornell-box", "-o", "out/a.ply", "-o", "out/a.obj", "--report", "out/r.json"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_EQ(entries(s.out()), (std::vector<std::string>{"a.obj", "a.ply", "r.json"})) << describe(r);

  const nlohmann::json report = readJson(s.out() / "r.json");
  const auto leaves = report.at("counts").at("leaves").get<std::size_t>();
  EXPECT_EQ(report.at("settings").at("rays").get<unsigned long long>(), 20000u);
  EXPECT_EQ(report.at("counts").at("patches").get<std::size_t>(), 24u);  // data/scenes/cornell_box.obj
  // The floor is split away from the blocks, then cut along their footprints: 20 pieces, and the
  // 4 under the blocks are removed (app/scene_preparation.h): 24 − 1 + 20 − 4.
  EXPECT_EQ(report.at("counts").at("contact_pieces").get<std::size_t>(), 20u);
  EXPECT_EQ(report.at("counts").at("hidden_pieces_removed").get<std::size_t>(), 4u);
  EXPECT_EQ(report.at("counts").at("patches_meshed").get<std::size_t>(), 39u);
  EXPECT_GT(leaves, 24u) << "the default oracle should refine the Cornell box";

  const Ply ply = parsePly(readFile(s.out() / "a.ply"));
  for (const char* c : {"red", "green", "blue"}) EXPECT_TRUE(ply.hasProperty("vertex", "uchar", c)) << c;
  for (const char* c : {"radiosity_r", "radiosity_g", "radiosity_b"}) EXPECT_TRUE(ply.hasProperty("vertex", "float", c)) << c;
  ASSERT_NE(ply.element("vertex"), nullptr);
  ASSERT_NE(ply.element("face"), nullptr);
  EXPECT_EQ(ply.faces.size(), leaves) << "one face per leaf element";
  EXPECT_EQ(report.at("counts").at("faces_written").get<std::size_t>(), ply.faces.size());
  const auto vertexCount = static_cast<long long>(ply.vertexRadiosity.size());
  for (const auto& face : ply.faces) {
    EXPECT_GE(face.size(), 3u);
    for (long long i : face) EXPECT_TRUE(i >= 0 && i < vertexCount) << i;
  }
  bool lit = false;
  for (std::size_t v = 0; v < ply.vertexRadiosity.size(); ++v) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isfinite(ply.vertexRadiosity[v][c]) && ply.vertexRadiosity[v][c] >= 0) << ply.vertexRadiosity[v][c];
      lit |= ply.vertexColour[v][c] > 0;
    }
  }
  EXPECT_TRUE(lit) << "every vertex colour is black";

  const Obj obj = parseObj(readFile(s.out() / "a.obj"));
  EXPECT_TRUE(obj.everyVertexHasColour) << "every v line must be 'v x y z r g b'";
  EXPECT_TRUE(obj.coloursInUnitRange);
  EXPECT_TRUE(obj.indicesInRange);
  EXPECT_EQ(obj.vertices, ply.vertexRadiosity.size()) << "both formats write the same mesh";
  EXPECT_EQ(obj.faces, ply.faces.size());

  // stdout: the summary only, agreeing with the report; stderr: settings and progress.
  EXPECT_TRUE(contains(r.out, ": " + std::to_string(leaves) + " leaves")) << describe(r);
  EXPECT_TRUE(contains(r.out, "wrote out/a.ply")) << describe(r);
  EXPECT_TRUE(contains(r.out, "wrote out/a.obj")) << describe(r);
  char display[128];
  std::snprintf(display, sizeof display, "tonemap shoulder, clipped non-emitter area %.2f %%",
                100 * report.at("display").at("clipped_area_fraction").get<double>());
  EXPECT_TRUE(contains(r.out, display)) << display << "\n" << describe(r);
  EXPECT_FALSE(contains(r.out, "iteration 1")) << "progress belongs on stderr\n" << describe(r);
  EXPECT_FALSE(contains(r.out, "oracle mi, eps")) << "settings belong on stderr\n" << describe(r);
  EXPECT_TRUE(contains(r.err, "oracle mi")) << describe(r);
  EXPECT_TRUE(contains(r.err, "rays 20000")) << describe(r);
  EXPECT_TRUE(contains(r.err, "iteration 1")) << describe(r);
  EXPECT_FALSE(contains(r.err, "wrote")) << describe(r);
  EXPECT_TRUE(isPrintable(r.err)) << "no terminal control codes when stderr is a file\n" << describe(r);
}

// Issue 12's target: with the automatic exposure and the default tone curve, under 1 % of the
// non-emitter area of either built-in scene has an 8-bit channel at 255; clip left 19 % (Cornell
// box) and 8.5 % (cube room) at these settings, which also shows the measure sees clipping.
TEST(Refine, QualityDraftSetsItsPresetAndExplicitOptionsOverrideIt) {
  Scratch s;
  const RunResult r = run(s, {"refine", "cornell-box", "-o", "out/a.ply", "--quality", "draft", "--vertex-rays", "64",
                              "--report", "out/r.json"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const nlohmann::json settings = readJson(s.out() / "r.json").at("settings");
  // The preset's values (tools/radmesh/cmd_refine.cpp, applyDraftQuality) ...
  EXPECT_EQ(settings.at("rays").get<long long>(), 20000);
  EXPECT_EQ(settings.at("iterations").get<int>(), 4);
  EXPECT_EQ(settings.at("average").get<int>(), 0);
  EXPECT_EQ(settings.at("vertex_fit").get<int>(), 0);
  EXPECT_EQ(settings.at("vertex_bounce_factor").get<int>(), 4);
  EXPECT_EQ(settings.at("display_share").get<double>(), 0.0);
  // ... but the option given beside it wins.
  EXPECT_EQ(settings.at("vertex_rays").get<int>(), 64);
  const nlohmann::json report = readJson(s.out() / "r.json");
  EXPECT_FALSE(report.contains("display_refine")) << "draft runs no display refinement";

  const RunResult bad = run(s, {"refine", "cornell-box", "-o", "out/b.ply", "--quality", "best"});
  EXPECT_EQ(bad.exitCode, 2) << describe(bad);
  EXPECT_NE(bad.err.find("--quality"), std::string::npos) << describe(bad);
  EXPECT_FALSE(fs::exists(s.out() / "b.ply"));
}

TEST(Refine, BuiltinScenesAtDefaultSettingsClipUnderOnePercent) {
  Scratch s;
  for (const std::string scene : {"cornell-box", "cube-room"}) {
    for (const std::string curve : {"shoulder", "clip"}) {
      const RunResult r = run(s, {"refine", scene, "-q", "-o", "out/m.ply", "--report", "out/r.json", "--tonemap", curve});
      ASSERT_EQ(r.exitCode, 0) << describe(r);
      const double clipped = readJson(s.out() / "r.json").at("display").at("clipped_area_fraction").get<double>();
      if (curve == "shoulder")
        EXPECT_LT(clipped, 0.01) << scene;
      else
        EXPECT_GT(clipped, 0.05) << scene;
    }
  }
}

TEST(Refine, GatherSolverRefinesDeterministicallyAndReportsLinks) {
  // The deterministic solver: same mesh for 1 and 2 threads (byte-identical PLY), the report
  // names the solver, counts links and no radiosity rays.
  Scratch s;
  const RunResult a = run(s, {"refine", "cornell-box", "--solver", "gather", "--max-depth", "5", "--threads", "1", "-o",
                              "out/a.ply", "--report", "out/a.json"});
  ASSERT_EQ(a.exitCode, 0) << describe(a);
  const RunResult b =
      run(s, {"refine", "cornell-box", "--solver", "gather", "--max-depth", "5", "--threads", "2", "-o", "out/b.ply"});
  ASSERT_EQ(b.exitCode, 0) << describe(b);
  EXPECT_EQ(readFile(s.out() / "a.ply"), readFile(s.out() / "b.ply"));
  const nlohmann::json report = readJson(s.out() / "a.json");
  EXPECT_EQ(report.at("settings").at("solver"), "gather");
  EXPECT_EQ(report.at("counts").at("radiosity_rays").get<unsigned long long>(), 0u);
  EXPECT_GT(report.at("counts").at("links").get<unsigned long long>(), 0u);
  EXPECT_GT(report.at("counts").at("leaves").get<std::size_t>(), 24u);
  EXPECT_TRUE(contains(a.err, "solver gather")) << describe(a);
}

// Scripts write ray counts and budgets as 2e4; that is the whole number 20000, exactly.
TEST(Refine, CountsAcceptExponentNotation) {
  Scratch s;
  const RunResult r = run(s, {"refine", "cornell-box", "-q", "-o", "out/a.ply", "--report", "out/r.json", "--oracle", "power",
                              "--rays", "2e4", "--max-faces", "1.5E2", "--iterations", "3"});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const nlohmann::json report = readJson(s.out() / "r.json");
  EXPECT_EQ(report.at("settings").at("rays").get<unsigned long long>(), 20000u);
  EXPECT_EQ(report.at("settings").at("max_faces").get<unsigned long long>(), 150u);
  EXPECT_EQ(report.at("face_budget").at("target").get<unsigned long long>(), 150u);
  EXPECT_LE(report.at("counts").at("leaves").get<unsigned long long>(), 150u);
}

/// A PNG's width and height from its IHDR chunk (bytes 16-23, big-endian), or {0, 0}.
std::pair<std::uint32_t, std::uint32_t> pngSize(const fs::path& path) {
  const std::string bytes = readFile(path);
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST(Render, ReferenceAddsTheTruthAndTheDifferenceAndPrintsTheMetrics) {
  Scratch s;
  // The furnace cube from its inside camera: B = 2 on every wall, mesh and truth alike.
  const RunResult r = run(s, concat({"render", "furnace-cube", "--reference", "--reference-paths", "16", "--width", "24",
                                     "--height", "20", "-o", "out/f.png"},
                                    kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  // --mode both (wireframe, Gouraud) and the two --reference panels: four 24-pixel panels.
  EXPECT_EQ(pngSize(s.out() / "f.png"), (std::pair<std::uint32_t, std::uint32_t>{4 * 24, 20})) << describe(r);
  EXPECT_TRUE(contains(r.out, "Gouraud vs the path-traced truth")) << describe(r);
  EXPECT_TRUE(contains(r.out, "SSIM")) << describe(r);
  // --mode gouraud: the Gouraud image, the truth and the difference.
  const RunResult g = run(s, concat({"render", "furnace-cube", "--reference", "--reference-paths", "16", "--width", "24",
                                     "--height", "20", "--mode", "gouraud", "-o", "out/g.png"},
                                    kFast));
  ASSERT_EQ(g.exitCode, 0) << describe(g);
  EXPECT_EQ(pngSize(s.out() / "g.png"), (std::pair<std::uint32_t, std::uint32_t>{3 * 24, 20})) << describe(g);
}

TEST(Render, ReferenceOfAPlyNeedsTheSceneAndRefusesBeforeAnyWork) {
  Scratch s;
  writeFile(s.in() / "m.ply", "ply\nformat ascii 1.0\nelement vertex 0\nelement face 0\nend_header\n");
  const RunResult r = run(s, {"render", "in/m.ply", "--reference", "--camera", "0", "0", "5", "0", "0", "-1", "0", "1", "0",
                              "40", "-o", "out/m.png"});
  EXPECT_EQ(r.exitCode, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "--reference path traces the scene itself: for a PLY input give the scene with --scene"))
      << describe(r);
  EXPECT_TRUE(entries(s.out()).empty()) << describe(r);
}

TEST(Refine, QuietPrintsNothing) {
  Scratch s;
  const RunResult r = run(s, concat({"refine", "cornell-box", "-q", "-o", "out/a.ply"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_EQ(r.out, "") << describe(r);
  EXPECT_EQ(r.err, "") << describe(r);
  EXPECT_EQ(entries(s.out()), std::vector<std::string>{"a.ply"});
}

TEST(Refine, SceneWarningsGoToStderrAndQuietSilencesThem) {
  Scratch s;
  writeFile(s.in() / "squares.mtl", kSquaresMtl);
  writeFile(s.in() / "scene.obj", twoSquaresObj() + "l 1 2\n");  // an unsupported statement on line 14
  const RunResult loud = run(s, concat({"refine", "in/scene.obj", "-o", "out/a.ply"}, kFast));
  ASSERT_EQ(loud.exitCode, 0) << describe(loud);
  EXPECT_TRUE(contains(loud.err, "warning")) << describe(loud);
  EXPECT_TRUE(contains(loud.err, "scene.obj:14")) << describe(loud);
  EXPECT_FALSE(contains(loud.out, "warning")) << describe(loud);
  const RunResult quiet = run(s, concat({"refine", "in/scene.obj", "-q", "-o", "out/b.ply"}, kFast));
  ASSERT_EQ(quiet.exitCode, 0) << describe(quiet);
  EXPECT_EQ(quiet.err, "") << describe(quiet);
  EXPECT_EQ(quiet.out, "") << describe(quiet);
}

// --emission NAME=R,G,B is `Ke R G B` in the MTL without editing it: the same bytes out.
TEST(Refine, EmissionOverrideLightsAMaterialExactlyAsKeWould) {
  Scratch s;
  writeFile(s.in() / "squares.mtl", kSquaresMtl);
  writeFile(s.in() / "dark.mtl", replaced(kSquaresMtl, "Ke 1 1 1\n", ""));
  writeFile(s.in() / "scene.obj", twoSquaresObj());
  writeFile(s.in() / "dark.obj", twoSquaresObj("dark.mtl"));
  const RunResult lit = run(s, concat({"refine", "in/scene.obj", "-q", "-o", "out/a.ply"}, kFast));
  ASSERT_EQ(lit.exitCode, 0) << describe(lit);
  const RunResult unlit = run(s, concat({"refine", "in/dark.obj", "-q", "-o", "out/u.ply"}, kFast));
  EXPECT_EQ(unlit.exitCode, 1) << describe(unlit);
  EXPECT_TRUE(contains(unlit.err, "no emitter")) << describe(unlit);
  EXPECT_TRUE(contains(unlit.err, "--emission")) << describe(unlit);
  EXPECT_TRUE(contains(unlit.err, "--sky")) << describe(unlit);
  // The option before SCENE: one item per occurrence, so SCENE is not taken for a second one.
  const RunResult overridden = run(
      s,
      concat({"refine", "--emission", "light=1,1,1", "in/dark.obj", "-q", "-o", "out/b.ply", "--report", "out/r.json"}, kFast));
  ASSERT_EQ(overridden.exitCode, 0) << describe(overridden);
  EXPECT_EQ(readFile(s.out() / "a.ply"), readFile(s.out() / "b.ply"));
  EXPECT_EQ(readJson(s.out() / "r.json")["settings"]["emission"], nlohmann::json({{"light", {1.0, 1.0, 1.0}}}));
  const RunResult two = run(
      s, concat({"refine", "in/dark.obj", "--emission", "light=1", "--emission", "white=0,0,0", "-q", "-o", "out/c.ply"}, kFast));
  ASSERT_EQ(two.exitCode, 0) << describe(two);
  EXPECT_EQ(readFile(s.out() / "a.ply"), readFile(s.out() / "c.ply")) << "light=1 is grey 1,1,1; white=0 changes nothing";
}

TEST(Refine, EmissionErrorsNameTheMaterialAndTheFlag) {
  Scratch s;
  writeFile(s.in() / "squares.mtl", kSquaresMtl);
  writeFile(s.in() / "scene.obj", twoSquaresObj());
  const RunResult unknown = run(s, concat({"refine", "in/scene.obj", "--emission", "Lamp=1,1,1", "-o", "out/a.ply"}, kFast));
  EXPECT_EQ(unknown.exitCode, 1) << describe(unknown);
  EXPECT_TRUE(contains(unknown.err, "scene.obj: --emission names material 'Lamp'")) << describe(unknown);
  EXPECT_TRUE(contains(unknown.err, "the scene's materials are 'white', 'light'")) << describe(unknown);
  for (const char* bad : {"Lamp", "light=1,2", "light=-1,0,0", "light=nan,1,1"}) {
    const RunResult r = run(s, concat({"refine", "in/scene.obj", "--emission", bad, "-o", "out/a.ply"}, kFast));
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "--emission ")) << describe(r);
  }
  const RunResult twice =
      run(s, concat({"refine", "in/scene.obj", "--emission", "light=1", "--emission", "light=2", "-o", "out/a.ply"}, kFast));
  EXPECT_EQ(twice.exitCode, 2) << describe(twice);
  EXPECT_TRUE(contains(twice.err, "--emission names 'light' twice")) << describe(twice);
  EXPECT_EQ(entries(s.out()), std::vector<std::string>{});
}

// --sky lights a model that has no emitter; a closed scene is left as it was (same bytes),
// with a warning that the sky lights nothing there.
TEST(Refine, SkyLightsAnOpenModelAndLeavesAClosedSceneAsItWas) {
  Scratch s;
  writeFile(s.in() / "dark.mtl", replaced(kSquaresMtl, "Ke 1 1 1\n", ""));
  writeFile(s.in() / "dark.obj", twoSquaresObj("dark.mtl"));
  const RunResult open =
      run(s, concat({"refine", "in/dark.obj", "--sky", "1,1,1", "-o", "out/a.ply", "--report", "out/r.json"}, kFast));
  ASSERT_EQ(open.exitCode, 0) << describe(open);
  const nlohmann::json report = readJson(s.out() / "r.json");
  EXPECT_EQ(report["settings"]["sky"], nlohmann::json({1.0, 1.0, 1.0}));
  EXPECT_EQ(report["settings"]["sky_rays"], 256);
  EXPECT_GT(report["counts"]["sky_rays"].get<double>(), 0);
  EXPECT_GT(report["power"]["sky"].get<double>(), 0);
  EXPECT_FALSE(contains(open.err, "lights nothing")) << describe(open);
  const Ply ply = parsePly(readFile(s.out() / "a.ply"));
  // The white floor (ρ = 0.5) sees the sky but where the black top square hides it, so
  // 0 < B ≤ ρ·B_sky on it; the black square stays 0.
  std::size_t lit = 0;
  for (const auto& v : ply.vertexRadiosity) {
    lit += v[0] > 0;
    EXPECT_LE(v[0], 0.5 + 1e-6);
  }
  EXPECT_GE(lit, 4u);

  const RunResult closed = run(s, concat({"refine", "closed-cube-lit", "-q", "-o", "out/c.ply"}, kFast));
  const RunResult closedSky = run(s, concat({"refine", "closed-cube-lit", "--sky", "1", "-o", "out/d.ply"}, kFast));
  ASSERT_EQ(closed.exitCode, 0) << describe(closed);
  ASSERT_EQ(closedSky.exitCode, 0) << describe(closedSky);
  EXPECT_EQ(readFile(s.out() / "c.ply"), readFile(s.out() / "d.ply"));
  EXPECT_TRUE(contains(closedSky.err, "warning: the sky lights nothing")) << describe(closedSky);

  for (const char* bad : {"1,1", "-1,0,0", "x", "1e21,0,0"}) {
    const RunResult r = run(s, concat({"refine", "in/dark.obj", "--sky", bad, "-o", "out/e.ply"}, kFast));
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "--sky must")) << describe(r);
  }
  const RunResult rays = run(s, concat({"refine", "in/dark.obj", "--sky", "1", "--sky-rays", "0", "-o", "out/e.ply"}, kFast));
  EXPECT_EQ(rays.exitCode, 2) << describe(rays);
  EXPECT_TRUE(contains(rays.err, "--sky-rays must be between 1 and 1e6")) << describe(rays);
}

TEST(Refine, TriangulateWritesOnlyTrianglesFannedFromEachPolygon) {
  Scratch s;
  const RunResult polygons = run(s, concat({"refine", "cornell-box", "-q", "-o", "out/p.ply"}, kFast));
  const RunResult triangles = run(s, concat({"refine", "cornell-box", "-q", "--triangulate", "-o", "out/t.ply"}, kFast));
  ASSERT_EQ(polygons.exitCode, 0) << describe(polygons);
  ASSERT_EQ(triangles.exitCode, 0) << describe(triangles);
  const Ply p = parsePly(readFile(s.out() / "p.ply"));
  const Ply t = parsePly(readFile(s.out() / "t.ply"));
  for (const auto& face : t.faces) ASSERT_EQ(face.size(), 3u);

  // Same seed, same mesh (determinism); writers.h: a triangle is copied, an n-gon (n > 3) gets
  // one centre vertex and n triangles. So the counts follow exactly from the polygon mesh.
  std::size_t expectedFaces = 0, polygonsAboveThree = 0;
  for (const auto& face : p.faces) {
    expectedFaces += face.size() == 3 ? 1 : face.size();
    polygonsAboveThree += face.size() > 3 ? 1 : 0;
  }
  ASSERT_GT(polygonsAboveThree, 0u) << "the Cornell box's quads should give polygons, else this test checks nothing";
  EXPECT_EQ(t.faces.size(), expectedFaces);
  EXPECT_EQ(t.vertexRadiosity.size(), p.vertexRadiosity.size() + polygonsAboveThree);
}

TEST(Refine, GlbHoldsTheTriangulatedMeshAndTinygltfLoadsIt) {
  Scratch s;
  // No --triangulate: .glb is always the triangle mesh, so it must match the triangulated PLY.
  const RunResult r = run(s, concat({"refine", "cornell-box", "-q", "-o", "out/c.glb"}, kFast));
  const RunResult t = run(s, concat({"refine", "cornell-box", "-q", "--triangulate", "-o", "out/t.ply"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  ASSERT_EQ(t.exitCode, 0) << describe(t);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (s.out() / "c.glb").string())) << err;
  EXPECT_EQ(warn, "");
  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  const tinygltf::Primitive& primitive = model.meshes[0].primitives[0];
  const Ply ply = parsePly(readFile(s.out() / "t.ply"));  // same seed: the same mesh
  for (const char* name : {"POSITION", "NORMAL", "COLOR_0"}) {
    ASSERT_EQ(primitive.attributes.count(name), 1u) << name;
    EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(primitive.attributes.at(name))).count, ply.vertexRadiosity.size())
        << name;
  }
  ASSERT_GE(primitive.indices, 0);
  EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(primitive.indices)).count, 3 * ply.faces.size());
}

/// The largest |coordinate| of a .glb's POSITION accessor, from its max/min (which the writer
/// computes from the stored floats).
double glbExtent(const fs::path& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) throw std::runtime_error(err);
  const tinygltf::Accessor& p = model.accessors.at(model.meshes.at(0).primitives.at(0).attributes.at("POSITION"));
  double extent = 0;
  for (double v : p.maxValues) extent = std::max(extent, std::fabs(v));
  for (double v : p.minValues) extent = std::max(extent, std::fabs(v));
  return extent;
}
double plyExtent(const Ply& ply) {
  double extent = 0;
  for (const auto& p : ply.vertexPosition)
    for (double v : p) extent = std::max(extent, std::fabs(v));
  return extent;
}

TEST(Refine, TheCornellBoxInMillimetresIsWrittenInMetresForGltfOnly) {
  // data/scenes/cornell_box.obj says '# radmesh units mm'; its largest coordinate is 559.2 mm
  // (the back wall's z). glTF is in metres, so the glb's is 0.5592 (float: within 1e-7); PLY and
  // OBJ have no unit and keep the scene's.
  Scratch s;
  const RunResult r =
      run(s, concat({"refine", "cornell-box", "-o", "out/a.glb", "-o", "out/a.ply", "--report", "out/r.json"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_NEAR(glbExtent(s.out() / "a.glb"), 0.5592, 1e-7);
  const std::string plyBytes = readFile(s.out() / "a.ply");
  EXPECT_NEAR(plyExtent(parsePly(plyBytes)), 559.2, 1e-4);
  EXPECT_TRUE(contains(plyBytes.substr(0, 1000), "\ncomment units: mm\n"));
  const nlohmann::json units = readJson(s.out() / "r.json").at("units");
  EXPECT_EQ(units.at("scene"), "mm");
  EXPECT_EQ(units.at("scene_source"), "file");
  EXPECT_EQ(units.at("outputs").at(0).at("unit"), "m");
  EXPECT_EQ(units.at("outputs").at(0).at("scale"), 0.001);
  EXPECT_EQ(units.at("outputs").at(1).at("unit"), "mm");
  EXPECT_EQ(units.at("outputs").at(1).at("scale"), 1.0);
  EXPECT_TRUE(contains(r.out, "wrote out/a.glb (positions in m)")) << describe(r);
  EXPECT_TRUE(contains(r.err, "units: scene in mm (from the scene file)")) << describe(r);
  // The PLY is in mm, which Blender would read as metres: the run says so, and how to avoid it.
  EXPECT_TRUE(contains(r.out, "note: positions not in metres")) << describe(r);
  EXPECT_TRUE(contains(r.out, "--units m writes metres")) << describe(r);
  const RunResult metres = run(s, concat({"refine", "cornell-box", "-o", "out/n.ply", "--units", "m"}, kFast));
  ASSERT_EQ(metres.exitCode, 0) << describe(metres);
  EXPECT_FALSE(contains(metres.out, "not in metres")) << describe(metres);

  // --units scene keeps millimetres in the glb too; --units m converts every file.
  ASSERT_EQ(run(s, concat({"refine", "cornell-box", "-q", "-o", "out/b.glb", "--units", "scene"}, kFast)).exitCode, 0);
  EXPECT_NEAR(glbExtent(s.out() / "b.glb"), 559.2, 1e-4);
  ASSERT_EQ(run(s, concat({"refine", "cornell-box", "-q", "-o", "out/m.ply", "--units", "m"}, kFast)).exitCode, 0);
  EXPECT_NEAR(plyExtent(parsePly(readFile(s.out() / "m.ply"))), 0.5592, 1e-7);
  // A scene declared in cm by the user: 559.2 cm = 5.592 m in the glb, with a warning that the
  // setting overrides the file.
  const RunResult cm = run(s, concat({"refine", "cornell-box", "-o", "out/c.glb", "--scene-units", "cm"}, kFast));
  ASSERT_EQ(cm.exitCode, 0) << describe(cm);
  EXPECT_NEAR(glbExtent(s.out() / "c.glb"), 5.592, 1e-6);
  EXPECT_TRUE(contains(cm.err, "scene_units cm overrides the scene file's own unit mm")) << describe(cm);
  const RunResult bad = run(s, concat({"refine", "cornell-box", "-o", "out/d.glb", "--units", "furlong"}, kFast));
  EXPECT_EQ(bad.exitCode, 2) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "--units must be one of auto, scene, m, cm, mm, km, in, ft")) << describe(bad);
}

TEST(Refine, ASceneWithoutAUnitIsAssumedInMetresAndSaysSo) {
  Scratch s;
  const RunResult r = run(s, concat({"refine", "furnace-cube", "-o", "out/a.glb", "--report", "out/r.json"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_TRUE(contains(r.err, "units: scene in m (assumed")) << describe(r);
  EXPECT_EQ(readJson(s.out() / "r.json").at("units").at("scene_source"), "assumed");
  EXPECT_NEAR(glbExtent(s.out() / "a.glb"), 1.0, 1e-7);  // the unit cube, as written
}

// ---------------------------------------------------------------------------------------------
// Determinism

TEST(Determinism, SameSeedGivesIdenticalBytesForAnyThreadCountAndAnotherSeedDiffers) {
  Scratch s;
  const auto base = concat({"refine", "cornell-box", "-q"}, kFast);
  const RunResult one = run(s, concat(base, {"--seed", "7", "--threads", "1", "-o", "out/one.ply"}));
  const RunResult two = run(s, concat(base, {"--seed", "7", "--threads", "2", "-o", "out/two.ply"}));
  const RunResult other = run(s, concat(base, {"--seed", "8", "--threads", "2", "-o", "out/other.ply"}));
  ASSERT_EQ(one.exitCode, 0) << describe(one);
  ASSERT_EQ(two.exitCode, 0) << describe(two);
  ASSERT_EQ(other.exitCode, 0) << describe(other);
  const std::string a = readFile(s.out() / "one.ply"), b = readFile(s.out() / "two.ply"), c = readFile(s.out() / "other.ply");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "--threads 1 and --threads 2 with the same seed differ (" << a.size() << " vs " << b.size() << " bytes)";
  // Monte Carlo radiosity with 20000+ rays: another seed changes the float radiosities (the
  // chance that every float is bit-identical under different rays is nil).
  EXPECT_TRUE(a != c) << "--seed 7 and --seed 8 gave the same file";
}

// ---------------------------------------------------------------------------------------------
// Output paths

TEST(Output, MissingDirectoriesAreCreated) {
  Scratch s;
  const RunResult r =
      run(s, concat({"refine", "cornell-box", "-q", "-o", "out/new/deeper/a.ply", "--report", "out/reports/r.json"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_TRUE(fs::is_regular_file(s.out() / "new" / "deeper" / "a.ply"));
  EXPECT_TRUE(fs::is_regular_file(s.out() / "reports" / "r.json"));
  EXPECT_EQ(entries(s.out() / "new" / "deeper"), std::vector<std::string>{"a.ply"}) << "no temporary left";
}

TEST(Output, AnOutputPathThatIsADirectoryFailsWithExitOne) {
  Scratch s;
  fs::create_directories(s.out() / "d.ply");
  const RunResult r = run(s, concat({"refine", "cornell-box", "-o", "out/d.ply"}, kFast));
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "out/d.ply")) << describe(r);
  EXPECT_TRUE(contains(r.err, "directory")) << describe(r);
  EXPECT_TRUE(fs::is_directory(s.out() / "d.ply"));
  EXPECT_TRUE(entries(s.out() / "d.ply").empty());
  EXPECT_EQ(entries(s.out()), std::vector<std::string>{"d.ply"}) << "no temporary left";
}

// A failed run must not leave part of its outputs: with one good and one impossible output,
// neither is written (the impossible one is known before the solve).
TEST(Output, AFailedOutputLeavesNoOtherOutputBehind) {
  Scratch s;
  fs::create_directories(s.out() / "d.ply");
  const RunResult r =
      run(s, concat({"refine", "cornell-box", "-o", "out/a.ply", "-o", "out/d.ply", "--report", "out/r.json"}, kFast));
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "out/d.ply")) << describe(r);
  EXPECT_EQ(entries(s.out()), std::vector<std::string>{"d.ply"}) << describe(r);
}

// ---------------------------------------------------------------------------------------------
// Scene reader errors through the command line

struct SceneErrorCase {
  std::string name;
  std::map<std::string, std::string> files;  ///< written into in/ (name -> bytes)
  std::string scene;                         ///< SCENE argument
  std::vector<std::string> mentions;         ///< substrings the message must contain ("file:line:" first)
};

void PrintTo(const SceneErrorCase& c, std::ostream* os) { *os << c.name; }

class SceneError : public ::testing::TestWithParam<SceneErrorCase> {};

// Bad input: exit 1, a readable "radmesh: error: file[:line]: ..." on stderr, nothing on
// stdout, and out/ still empty — no mesh, no report, no temporary.
TEST_P(SceneError, ExitsOneWithFileAndLineAndLeavesNothing) {
  Scratch s;
  for (const auto& [name, bytes] : GetParam().files) writeFile(s.in() / name, bytes);
  const RunResult r =
      run(s, concat({"refine", GetParam().scene, "-o", "out/a.ply", "-o", "out/a.obj", "--report", "out/r.json"}, kFast));
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "radmesh: error: ")) << describe(r);
  for (const auto& part : GetParam().mentions) EXPECT_TRUE(contains(r.err, part)) << "expected '" << part << "'\n" << describe(r);
  EXPECT_TRUE(isPrintable(r.err)) << "raw control bytes in the message\n" << describe(r);
  EXPECT_EQ(r.out, "") << describe(r);
  EXPECT_TRUE(entries(s.out()).empty()) << "left in out/: " << ::testing::PrintToString(entries(s.out())) << "\n" << describe(r);
}

std::map<std::string, std::string> squaresWith(const std::string& obj, const std::string& mtl = kSquaresMtl) {
  return {{"scene.obj", obj}, {"squares.mtl", mtl}};
}

/// Deterministic binary junk: every byte value, NULs and CRs included, no valid statement.
std::string binaryJunk() {
  std::mt19937 random(12345);
  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes += static_cast<char>(random() & 0xff);
  return bytes;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, SceneError,
    ::testing::Values(SceneErrorCase{"MissingSceneFile", {}, "in/nothere.obj", {"in/nothere.obj", "no such"}},
                      SceneErrorCase{"UnknownBuiltinNameListsTheBuiltins", {}, "cornell-boxx", {"cornell-boxx", "cornell-box,"}},
                      SceneErrorCase{"UnreadableNumber",
                                     squaresWith(replaced(twoSquaresObj(), "v 1 0 1\n", "v 1 0 x\n")),
                                     "in/scene.obj",
                                     {"scene.obj:4:", "'x'"}},
                      SceneErrorCase{"IndexOutOfRange",
                                     squaresWith(replaced(twoSquaresObj(), "f 1 2 3 4\n", "f 1 2 3 9\n")),
                                     "in/scene.obj",
                                     {"scene.obj:11:", "9"}},
                      // An unknown usemtl name is a warning (default grey); naming the light's
                      // material wrongly leaves the scene unlit, and the error names it.
                      SceneErrorCase{"UnknownMaterialOfTheLight",
                                     squaresWith(replaced(twoSquaresObj(), "usemtl light\n", "usemtl nosuch\n")),
                                     "in/scene.obj",
                                     {"scene.obj", "no emitter", "'nosuch'"}},
                      SceneErrorCase{"MissingMaterialLibrary",
                                     {{"scene.obj", twoSquaresObj("missing.mtl")}},
                                     "in/scene.obj",
                                     {"scene.obj:1:", "missing.mtl"}},
                      // Kd >= 1 is clamped with a warning (test/catalogue); negative or unreadable Kd is an error.
                      SceneErrorCase{"ReflectanceNegative",
                                     squaresWith(twoSquaresObj(), replaced(kSquaresMtl, "Kd 0.5 0.5 0.5\n", "Kd -1 0.5 0.5\n")),
                                     "in/scene.obj",
                                     {"squares.mtl:2:", "Kd"}},
                      SceneErrorCase{"ReflectanceNotANumber",
                                     squaresWith(twoSquaresObj(), replaced(kSquaresMtl, "Kd 0.5 0.5 0.5\n", "Kd 0.5 x 0.5\n")),
                                     "in/scene.obj",
                                     {"squares.mtl:2:", "'x'"}},
                      SceneErrorCase{"NegativeEmission",
                                     squaresWith(twoSquaresObj(), replaced(kSquaresMtl, "Ke 1 1 1\n", "Ke 1 -1 1\n")),
                                     "in/scene.obj",
                                     {"squares.mtl:5:", "Ke"}},
                      SceneErrorCase{"NaNCoordinate",
                                     squaresWith(replaced(twoSquaresObj(), "v 1 0 1\n", "v 1 0 nan\n")),
                                     "in/scene.obj",
                                     {"scene.obj:4:", "nan"}},
                      SceneErrorCase{"OverflowingCoordinate",
                                     squaresWith(replaced(twoSquaresObj(), "v 1 0 1\n", "v 1 0 1e999\n")),
                                     "in/scene.obj",
                                     {"scene.obj:4:", "1e999"}},
                      SceneErrorCase{"NoEmitter",
                                     squaresWith(replaced(twoSquaresObj(), "usemtl light\n", "usemtl white\n")),
                                     "in/scene.obj",
                                     {"scene.obj", "emitter"}},
                      SceneErrorCase{"EmptyFile", {{"scene.obj", ""}}, "in/scene.obj", {"scene.obj", "no faces"}},
                      SceneErrorCase{
                          "CommentsOnly", {{"scene.obj", "# nothing here\n\n   \n"}}, "in/scene.obj", {"scene.obj", "no faces"}},
                      SceneErrorCase{"BinaryJunk", {{"scene.obj", binaryJunk()}}, "in/scene.obj", {"scene.obj"}},
                      // The offending token holds a NUL and a 0xff byte: the message must still be whole
                      // (a raw NUL cuts it off in printf) and printable.
                      SceneErrorCase{"NulByteInNumber",
                                     squaresWith(replaced(twoSquaresObj(), "v 1 0 1\n",
                                                          std::string("v 1 0 \0\xff"
                                                                      "1\n",
                                                                      10))),
                                     "in/scene.obj",
                                     {"scene.obj:4:", "number"}},
                      SceneErrorCase{"SceneIsADirectory", {{"dir.obj/x", "x"}}, "in/dir.obj", {"in/dir.obj"}}),
    [](const ::testing::TestParamInfo<SceneErrorCase>& p) { return p.param.name; });

// ---------------------------------------------------------------------------------------------
// Built-in scene lookup

// $RADMESH_DATA_DIR/scenes replaces the built-in directory: its scenes are found by name
// ('-' for '_'), and the source tree's are then unknown.
TEST(BuiltinScenes, DataDirectoryFromTheEnvironmentIsUsed) {
  Scratch s;
  writeFile(s.in() / "data" / "scenes" / "squares.mtl", kSquaresMtl);
  writeFile(s.in() / "data" / "scenes" / "two_squares.obj", twoSquaresObj());
  const std::string env = "RADMESH_DATA_DIR=" + (s.in() / "data").string();
  const RunResult found = run(s, concat({"refine", "two-squares", "-q", "-o", "out/a.ply"}, kFast), {env});
  EXPECT_EQ(found.exitCode, 0) << describe(found);
  EXPECT_TRUE(fs::is_regular_file(s.out() / "a.ply")) << describe(found);
  const RunResult missing = run(s, concat({"refine", "cornell-box", "-q", "-o", "out/b.ply"}, kFast), {env});
  EXPECT_EQ(missing.exitCode, 1) << describe(missing);
  EXPECT_TRUE(contains(missing.err, "two-squares")) << "the message lists the built-ins found\n" << describe(missing);
  EXPECT_FALSE(fs::exists(s.out() / "b.ply"));
}

// ---------------------------------------------------------------------------------------------
// Unusual but valid paths

struct PathCase {
  std::string name;
  std::string directory;  ///< below in/
  std::string objName;
  std::string mtlName;  ///< no whitespace: `mtllib a b` names two libraries
  std::string output;   ///< below out/
};

void PrintTo(const PathCase& c, std::ostream* os) { *os << c.name; }

class UnusualPath : public ::testing::TestWithParam<PathCase> {};

TEST_P(UnusualPath, Works) {
  Scratch s;
  const PathCase& c = GetParam();
  const fs::path dir = s.in() / fs::path(c.directory);
  writeFile(dir / fs::path(c.mtlName), kSquaresMtl);
  writeFile(dir / fs::path(c.objName), twoSquaresObj(c.mtlName));
  const std::string scene = "in/" + c.directory + "/" + c.objName, output = "out/" + c.output;
  const RunResult r = run(s, concat({"refine", scene, "-o", output, "--report", "out/r.json"}, kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const Ply ply = parsePly(readFile(s.out() / fs::path(c.output)));
  EXPECT_EQ(ply.faces.size(), readJson(s.out() / "r.json").at("counts").at("leaves").get<std::size_t>());
  EXPECT_GE(ply.faces.size(), 2u);
  EXPECT_TRUE(contains(r.out, output)) << describe(r);
}

INSTANTIATE_TEST_SUITE_P(Cli, UnusualPath,
                         ::testing::Values(PathCase{"Spaces", "my scenes", "two squares.obj", "squares.mtl", "lit mesh.ply"},
                                           PathCase{"NonAscii", "scènes", "carrés ☀.obj", "matériaux.mtl", "maillage é.ply"}),
                         [](const ::testing::TestParamInfo<PathCase>& p) { return p.param.name; });

// ---------------------------------------------------------------------------------------------
// Lightmaps (--lightmap): the EXR itself is checked with OpenEXR's reader in test/lightmap;
// here the command's files, their cross-references and the report.

/// Counts the lines of an OBJ that start with `key `.
std::size_t objLines(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += line.rfind(key + " ", 0) == 0;
  return n;
}

/// The value of the first `key value` line of an MTL/OBJ, empty if none.
std::string lineValue(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
  return {};
}

TEST(Lightmap, ObjMtlAndExrReferToEachOtherAndTheReportDescribesTheAtlas) {
  Scratch s;
  const RunResult r = run(s, concat({"refine", "cornell-box", "-o", "out/mesh/c.obj", "-o", "out/mesh/c.ply", "--lightmap",
                                     "out/maps/c.exr", "--texel-size", "5", "--report", "out/r.json"},
                                    kFast));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  EXPECT_EQ(entries(s.out() / "mesh"), (std::vector<std::string>{"c.mtl", "c.obj", "c.ply"}));
  // The display PNG comes with the EXR, beside it.
  EXPECT_EQ(entries(s.out() / "maps"), (std::vector<std::string>{"c.exr", "c.png"}));
  // OpenEXR magic number 76 2f 31 01 (little-endian 20000630).
  const std::string exr = readFile(s.out() / "maps" / "c.exr");
  ASSERT_GE(exr.size(), 4u);
  EXPECT_EQ(exr.substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
  const std::string obj = readFile(s.out() / "mesh" / "c.obj"), mtl = readFile(s.out() / "mesh" / "c.mtl");
  EXPECT_EQ(lineValue(obj, "mtllib"), "c.mtl");
  EXPECT_EQ(lineValue(mtl, "newmtl"), lineValue(obj, "usemtl"));
  // map_Kd is the PNG (OBJ viewers load it, not EXR), relative to the OBJ's directory; a comment
  // names the EXR.
  EXPECT_EQ(lineValue(mtl, "map_Kd"), "../maps/c.png");
  EXPECT_TRUE(contains(mtl, "\n# linear radiosity B (radiance B/pi), OpenEXR: ../maps/c.exr\n")) << mtl;
  EXPECT_TRUE(contains(mtl, "tonemap shoulder")) << mtl;
  EXPECT_EQ(readFile(s.out() / "maps" / "c.png").substr(1, 3), "PNG");
  EXPECT_TRUE(contains(r.out, "wrote out/maps/c.png")) << describe(r);
  EXPECT_GT(objLines(obj, "v"), 0u);
  EXPECT_EQ(objLines(obj, "vt"), objLines(obj, "v"));
  const nlohmann::json report = readJson(s.out() / "r.json");
  const auto& l = report.at("lightmap");
  EXPECT_EQ(l.at("texel_size").get<double>(), 5.0);
  // One chart per meshed patch (after the contact cuts; counts.patches is the patches read).
  EXPECT_EQ(l.at("charts").get<std::size_t>(), report.at("counts").at("patches_meshed").get<std::size_t>());
  // The Cornell box is ~550 units across: at 5 units per texel the atlas is a few hundred
  // texels wide (its area is ~ 6 walls of 110² texels plus blocks and gutters).
  EXPECT_GT(l.at("width").get<int>(), 100);
  EXPECT_LT(l.at("width").get<int>(), 2000);
  EXPECT_GT(l.at("chart_texels").get<std::size_t>(), 0u);
  EXPECT_TRUE(contains(r.out, "out/maps/c.exr")) << describe(r);
}

TEST(Lightmap, BadLightmapOptionsAreUsageErrorsAndWriteNothing) {
  Scratch s;
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--lightmap", "out/c.png"},                        // not an EXR
                                             {"--texel-size", "2"},                              // no --lightmap
                                             {"--lightmap-float", "32"},                         // no --lightmap
                                             {"--lightmap", "out/c.exr", "--texel-size", "-1"},  // negative
                                             {"--lightmap", "out/c.exr", "-o", "out/c.mtl"}}) {  // .mtl is no mesh format
    const RunResult r = run(s, concat(concat({"refine", "cornell-box", "-o", "out/c.obj"}, args), kFast));
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(entries(s.out()).empty()) << describe(r);
  }
}

TEST(Lightmap, AnImpossibleLightmapPathFailsBeforeTheSolveAndLeavesNothing) {
  Scratch s;
  fs::create_directories(s.out() / "c.exr");
  const RunResult r = run(s, concat({"refine", "cornell-box", "-o", "out/c.obj", "--lightmap", "out/c.exr"}, kFast));
  EXPECT_EQ(r.exitCode, 1) << describe(r);
  EXPECT_TRUE(contains(r.err, "out/c.exr")) << describe(r);
  EXPECT_EQ(entries(s.out()), std::vector<std::string>{"c.exr"}) << describe(r);
}

TEST(Lightmap, RadiosityBeyondHalfFloatWarnsAndLightmapFloat32KeepsIt) {
  // The two squares with an emitter of Ke 30000 and Kd 0: its B is exactly E = π·30000 =
  // 94 247.8, above half float's 65 504. Every texel of the emitter's chart (and its gutter) has
  // it; the receiver's B is at most ρ·E·F with F below 0.24 (a point under the centre of a unit
  // square at distance 1), so under 0.5·94 248·0.24 = 11 310, far below.
  Scratch s;
  writeFile(s.in() / "squares.mtl", replaced(kSquaresMtl, "Ke 1 1 1", "Ke 30000 30000 30000"));
  writeFile(s.in() / "bright.obj", twoSquaresObj());
  const RunResult half = run(s, concat({"refine", "in/bright.obj", "-o", "out/h.glb", "--lightmap", "out/h.exr", "--texel-size",
                                        "0.05", "--report", "out/h.json"},
                                       kFast));
  ASSERT_EQ(half.exitCode, 0) << describe(half);
  EXPECT_TRUE(contains(half.err, "warning: lightmap out/h.exr:")) << describe(half);
  EXPECT_TRUE(contains(half.err, "above 65504")) << describe(half);
  EXPECT_TRUE(contains(half.err, "--lightmap-float 32")) << describe(half);
  const nlohmann::json h = readJson(s.out() / "h.json").at("lightmap");
  EXPECT_EQ(h.at("float_bits"), 16);
  // The two squares have the same chart; the emitter's is half of the atlas's used texels.
  const auto used = h.at("chart_texels").get<std::uint64_t>() + h.at("gutter_texels").get<std::uint64_t>();
  EXPECT_EQ(h.at("clamped_texels").get<std::uint64_t>(), used / 2);
  EXPECT_NEAR(h.at("largest_radiosity").get<double>(), 94247.78, 0.01);  // float of π·30000

  const RunResult full = run(s, concat({"refine", "in/bright.obj", "-o", "out/f.glb", "--lightmap", "out/f.exr", "--texel-size",
                                        "0.05", "--lightmap-float", "32", "--report", "out/f.json"},
                                       kFast));
  ASSERT_EQ(full.exitCode, 0) << describe(full);
  EXPECT_FALSE(contains(full.err, "above 65504")) << describe(full);
  const nlohmann::json f = readJson(s.out() / "f.json");
  EXPECT_EQ(f.at("lightmap").at("float_bits"), 32);
  EXPECT_EQ(f.at("lightmap").at("clamped_texels"), 0);
  EXPECT_EQ(f.at("settings").at("lightmap_float"), 32);
  // Full floats are twice the bytes of half floats (ZIP compresses both, so only roughly).
  EXPECT_GT(fs::file_size(s.out() / "f.exr"), fs::file_size(s.out() / "h.exr"));

  const RunResult bad =
      run(s, concat({"refine", "in/bright.obj", "-o", "out/b.glb", "--lightmap", "out/b.exr", "--lightmap-float", "24"}, kFast));
  EXPECT_EQ(bad.exitCode, 2) << describe(bad);
  EXPECT_TRUE(contains(bad.err, "--lightmap-float must be 16 or 32 (got 24)")) << describe(bad);
}

TEST(Refine, TheDefaultCornellBoxStaysAsAccurateAsItWasMeasured) {
  // A regression bound on the default pipeline's accuracy (issue 25), so that speed work
  // cannot lose accuracy unseen. The default refine of the Cornell box, seeds 1-3, against a
  // 2000-probe x 8192-path reference (noise 0.0074; computed once into the scratch cache, about
  // 15 s on 2 cores). The bound, from the binary of 491bc8e (well-shaped contact cuts, the
  // fit's corner weight 0.25) over seeds 1-6 with this reference: raw Gouraud errors 0.00985
  // 0.01017 0.01068 0.01078 0.01062 0.01009, mean 0.01037, sample standard deviation 0.00038, so
  // the mean of 3 seeds has standard deviation 0.00038/sqrt(3) = 0.00022; the bound is the mean
  // + 3 of those, 0.0110 (a 3-sigma one-sided bound; a change that makes the mesh 10 % worse,
  // 0.0114, is past it). The same derivation at 921120d gave a mean of 0.01154 and a bound of
  // 0.0125; 6312ffd's mean was 0.01176. Re-derived at 206179e (the robust fit): 0.01032 0.01036
  // 0.01112 0.01058 0.01023 0.01044, mean 0.01051, standard deviation 0.00032, bound 0.01107, so
  // 0.0110 stands (this reference's noise, 0.0074, is most of each error: the true errors are
  // about 0.0075, and a 10 % worse mesh adds about 0.0005 to the raw mean). The run is
  // deterministic, so a pass or a fail repeats for the same code.
  Scratch s;
  double sum = 0;
  for (const char* seed : {"1", "2", "3"}) {
    const RunResult r = run(s, {"refine", "cornell-box", "-q", "-o", "out/a.ply", "--report", "out/r.json", "--seed", seed,
                                "--reference", "--reference-probes", "2000", "--reference-paths", "8192",
                                "--discretisation-lines", "0", "--reference-cache", "cache"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    const nlohmann::json error = readJson(s.out() / "r.json").at("error");
    EXPECT_NEAR(error.at("reference_noise").get<double>(), 0.0074, 0.0005) << "the reference the bound was derived with";
    sum += error.at("gouraud").at("rel_l2_luminance").get<double>();
  }
  EXPECT_LT(sum / 3, 0.0110) << "the default Cornell box's mean raw Gouraud error over seeds 1-3";
}

TEST(Refine, ReferenceReportsRegionsAndDiscretisationError) {
  // A tiny reference (cached under the scratch root, not in out/) keeps this fast; the
  // numbers' meaning is tested in test/eval, here that they reach the report consistently.
  Scratch s;
  const std::vector<std::string> reference = {"--reference", "--reference-probes", "600",  "--reference-paths",
                                              "8",           "--reference-cache",  "cache"};
  // --max-depth 1: at most 96 leaves, so 100k lines sample every leaf pair many times and Δ
  // is well inside (0, 1) (fine meshes need far more lines; the report says "reliable").
  RunResult r = run(s, concat(concat({"refine", "cornell-box", "-q", "-o", "out/a.ply", "--report", "out/r.json", "--max-depth",
                                      "1", "--discretisation-lines", "100000"},
                                     kFast),
                              reference));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  nlohmann::json error = readJson(s.out() / "r.json").at("error");
  EXPECT_EQ(error.at("reference").at("paths_per_probe").get<int>(), 8);  // as asked, and as traced
  std::size_t inRegions = 0;
  for (const char* name : {"penumbra", "concave_edges", "open_lit_floor"}) {
    const auto& region = error.at("regions").at(name);
    const auto probes = region.at("probes").get<std::size_t>();
    EXPECT_GT(probes, 0u) << name;  // the Cornell box has all three
    inRegions += probes;
    EXPECT_GE(region.at("flat").at("rel_l2_luminance").get<double>(), 0.0) << name;
  }
  EXPECT_LT(error.at("regions").at("penumbra").at("probes").get<std::size_t>(), 600u);
  const auto& delta = error.at("discretisation");
  EXPECT_EQ(delta.at("lines").get<unsigned long long>(), 100000u);
  EXPECT_GT(delta.at("delta").get<double>(), 0.0);
  EXPECT_LT(delta.at("delta").get<double>(), 1.0);
  EXPECT_TRUE(delta.at("reliable").get<bool>());
  EXPECT_GT(delta.at("continuous_mi_bits").get<double>(), delta.at("discrete_mi_bits").get<double>());

  // 0 lines: no discretisation entry, the rest unchanged.
  fs::remove(s.out() / "r.json");
  r = run(
      s,
      concat(concat({"refine", "cornell-box", "-q", "-o", "out/a.ply", "--report", "out/r.json", "--discretisation-lines", "0"},
                    kFast),
             reference));
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  error = readJson(s.out() / "r.json").at("error");
  EXPECT_FALSE(error.contains("discretisation"));
  EXPECT_TRUE(error.contains("regions"));
}

}  // namespace
