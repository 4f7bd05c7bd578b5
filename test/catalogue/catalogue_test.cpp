// The malformed-input catalogue: runs the built radmesh on every case of cases.json in a fresh
// scratch directory and checks the exit code, the message, no crash, no hang, and no output or
// temporary left behind by a failed run (and finite, non-negative radiosity from a good one).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

const fs::path kCatalogue = fs::path(RADMESH_TEST_DIR) / "catalogue";

/// One row of cases.json (see its "comment" for the fields).
struct Case {
  std::string name, why;
  std::vector<std::pair<std::string, std::string>> inputs;  ///< destination below the scratch root -> source in inputs/
  std::vector<std::string> dirs;
  std::vector<std::string> args;
  int exit = 0;
  std::vector<std::string> stderrHas, stderrLacks;
  std::vector<std::string> outputs;  ///< expected in out/ after a successful run
  int timeoutSeconds = 0;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Reads cases.json. A malformed table becomes one failing case rather than no tests at all.
std::vector<Case> loadCases() {
  std::vector<Case> cases;
  try {
    const nlohmann::json table = nlohmann::json::parse(readFile(kCatalogue / "cases.json"));
    for (const auto& row : table.at("cases")) {
      Case c;
      c.name = row.at("name").get<std::string>();
      c.why = row.value("why", "");
      const auto& inputs = row.at("inputs");
      if (inputs.is_array()) {
        for (const auto& f : inputs) c.inputs.emplace_back("in/" + f.get<std::string>(), f.get<std::string>());
      } else {
        for (const auto& [to, from] : inputs.items()) c.inputs.emplace_back(to, from.get<std::string>());
      }
      c.dirs = row.value("dirs", std::vector<std::string>{});
      if (row.contains("args")) {
        c.args = row.at("args").get<std::vector<std::string>>();
      } else {
        // Few rays keep a successful case well under a second (0.05 s for the Cornell box).
        c.args = {"refine",   row.at("scene").get<std::string>(),
                  "-o",       "out/a.ply",
                  "-o",       "out/a.obj",
                  "--report", "out/r.json",
                  "--rays",   "20000"};
        for (const auto& a : row.value("extra_args", std::vector<std::string>{})) c.args.push_back(a);
      }
      c.exit = row.at("exit").get<int>();
      c.stderrHas = row.value("stderr", std::vector<std::string>{});
      c.stderrLacks = row.value("stderr_excludes", std::vector<std::string>{});
      c.outputs = row.value("outputs", std::vector<std::string>{"a.obj", "a.ply", "r.json"});
      // Generous: a sanitizer build is ~10x slower; a hang is what this catches, not slowness.
      c.timeoutSeconds = row.value("timeout", 120);
      cases.push_back(std::move(c));
    }
  } catch (const std::exception& e) {
    Case broken;
    broken.name = "CasesJsonIsMalformed";
    broken.why = e.what();
    broken.exit = -1000;
    cases.assign(1, broken);
  }
  return cases;
}

/// POSIX shell single-quoting, safe for spaces, quotes and UTF-8.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Every path below dir (files and directories, hidden ones included), relative, sorted.
std::vector<std::string> tree(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    names.push_back(fs::relative(it->path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Control bytes other than newline and tab make a message unreadable on a terminal.
bool isPrintable(const std::string& text) {
  return std::none_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && u != '\n' && u != '\t') || u == 0x7f;
  });
}

/// What the checks need from a PLY: every radiosity value (vertices and faces, properties named
/// radiosity_*) and each vertex's x y z radiosity_r g b.
struct PlyValues {
  std::vector<double> radiosity;
  std::vector<std::array<double, 6>> vertices;
};

/// Reads a binary little-endian PLY independently of the writer: only the header's declared
/// layout is used. Throws on a malformed file.
PlyValues readPly(const std::string& bytes) {
  const std::string endHeader = "end_header\n";
  const std::size_t headerEnd = bytes.find(endHeader);
  if (bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0) != 0 || headerEnd == std::string::npos)
    throw std::runtime_error("not a binary little-endian PLY");
  struct Property {
    std::string type, countType, name;
  };
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  std::istringstream header(bytes.substr(0, headerEnd));
  std::string line;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword, name;
    words >> keyword;
    if (keyword == "element") {
      elements.emplace_back();
      words >> elements.back().name >> elements.back().count;
    } else if (keyword == "property") {
      if (elements.empty()) throw std::runtime_error("property before element");
      Property p;
      words >> p.type;
      if (p.type == "list") words >> p.countType >> p.type;
      words >> p.name;
      elements.back().properties.push_back(p);
    }
  }
  auto size = [](const std::string& t) -> std::size_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    throw std::runtime_error("unknown PLY type " + t);
  };
  std::size_t at = headerEnd + endHeader.size();
  auto take = [&](std::size_t n) {
    if (at + n > bytes.size()) throw std::runtime_error("PLY body ends early");
    const char* p = bytes.data() + at;
    at += n;
    return p;
  };
  PlyValues values;
  for (const Element& e : elements) {
    for (std::size_t i = 0; i < e.count; ++i) {
      std::array<double, 6> vertex{};
      for (const Property& p : e.properties) {
        if (!p.countType.empty()) {
          if (size(p.countType) != 1) throw std::runtime_error("this reader expects uchar list counts");
          const auto n = static_cast<unsigned char>(*take(1));
          take(n * size(p.type));
          continue;
        }
        const char* raw = take(size(p.type));
        const bool isRadiosity = p.name.rfind("radiosity_", 0) == 0;
        const bool isPosition = p.name == "x" || p.name == "y" || p.name == "z";
        if (!isRadiosity && !isPosition) continue;
        if (p.type != "float" && p.type != "float32") throw std::runtime_error(p.name + " is not float");
        float v;
        std::memcpy(&v, raw, sizeof v);
        if (isRadiosity) values.radiosity.push_back(v);
        static const std::string kSlots[6] = {"x", "y", "z", "radiosity_r", "radiosity_g", "radiosity_b"};
        for (int k = 0; k < 6; ++k)
          if (p.name == kSlots[k]) vertex[k] = v;
      }
      if (e.name == "vertex") values.vertices.push_back(vertex);
    }
  }
  if (at != bytes.size()) throw std::runtime_error("bytes after the last PLY element");
  return values;
}

class Catalogue : public ::testing::TestWithParam<Case> {};

TEST_P(Catalogue, ExitCodeMessageAndNothingLeftBehind) {
  const Case& c = GetParam();
  ASSERT_NE(c.exit, -1000) << "test/catalogue/cases.json: " << c.why;

  // Scratch: <tmp>/radmesh-catalogue-<pid>-<case>/{in,out,capture}.
  const fs::path root = fs::temp_directory_path() / ("radmesh-catalogue-" + std::to_string(::getpid()) + "-" + c.name);
  fs::remove_all(root);
  fs::create_directories(root / "in");
  fs::create_directories(root / "out");
  fs::create_directories(root / "capture");
  struct Cleanup {
    fs::path root;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(root, ignored);
    }
  } cleanup{root};
  for (const auto& [to, from] : c.inputs) {
    const fs::path dest = root / fs::u8path(to);
    fs::create_directories(dest.parent_path());
    fs::copy_file(kCatalogue / "inputs" / from, dest);
  }
  for (const auto& d : c.dirs) fs::create_directories(root / fs::u8path(d));
  const std::vector<std::string> inputsBefore = tree(root / "in");

  // timeout(1) exits 124 when it has to stop radmesh, then kills it 10 s later if need be.
  std::string command = "cd " + quote(root.string()) + " && env -u RADMESH_DATA_DIR timeout -k 10 " +
                        std::to_string(c.timeoutSeconds) + " " + quote(RADMESH_EXE);
  for (const auto& a : c.args) command.append(" ").append(quote(a));
  const fs::path outFile = root / "capture" / "stdout", errFile = root / "capture" / "stderr";
  const int status =
      std::system((command + " >" + quote(outFile.string()) + " 2>" + quote(errFile.string()) + " </dev/null").c_str());
  ASSERT_NE(status, -1) << "std::system failed";
  ASSERT_TRUE(WIFEXITED(status)) << "the shell itself died";
  const int exitCode = WEXITSTATUS(status);  // the shell reports a signal-killed child as 128 + signal
  const std::string out = readFile(outFile), err = readFile(errFile);
  const std::string described = "case " + c.name + " (" + c.why + ")\ncommand: " + command +
                                "\nexit code: " + std::to_string(exitCode) + "\n--- stdout ---\n" + out + "\n--- stderr ---\n" +
                                err;

  ASSERT_NE(exitCode, 124) << "timed out after " << c.timeoutSeconds << " s (a hang)\n" << described;
  ASSERT_LT(exitCode, 128) << "crashed (killed by signal " << exitCode - 128 << ")\n" << described;
  EXPECT_EQ(exitCode, c.exit) << described;
  for (const auto& part : c.stderrHas)
    EXPECT_TRUE(contains(err, part)) << "stderr should contain '" << part << "'\n" << described;
  for (const auto& part : c.stderrLacks)
    EXPECT_FALSE(contains(err, part)) << "stderr must not contain '" << part << "'\n" << described;
  EXPECT_TRUE(isPrintable(err)) << "raw control bytes on stderr\n" << described;
  EXPECT_EQ(tree(root / "in"), inputsBefore) << "radmesh changed or left files among its inputs\n" << described;

  if (c.exit != 0) {
    EXPECT_TRUE(contains(err, "radmesh: error: ") || c.exit == 2) << described;
    EXPECT_EQ(out, "") << "a failed run prints its error on stderr only\n" << described;
    EXPECT_TRUE(tree(root / "out").empty()) << "left in out/: " << ::testing::PrintToString(tree(root / "out")) << "\n"
                                            << described;
    return;
  }
  std::vector<std::string> expected = c.outputs;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(tree(root / "out"), expected) << "outputs (and no temporary)\n" << described;
  for (const auto& name : c.outputs) {
    if (fs::path(name).extension() != ".ply") continue;
    std::vector<double> radiosity;
    ASSERT_NO_THROW(radiosity = readPly(readFile(root / "out" / name)).radiosity) << name << "\n" << described;
    ASSERT_FALSE(radiosity.empty()) << name << " has no radiosity properties";
    const auto bad = std::count_if(radiosity.begin(), radiosity.end(), [](double v) { return !std::isfinite(v) || v < 0; });
    EXPECT_EQ(bad, 0) << bad << " of " << radiosity.size() << " radiosity values in " << name
                      << " are NaN, infinite or negative\n"
                      << described;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Catalogue, ::testing::ValuesIn(loadCases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// The catalogue is meant to cover at least 40 malformed inputs; a table shrunk by accident
// should fail rather than quietly test less.
TEST(CatalogueTable, HasAtLeastFortyCasesWithUniqueNames) {
  const std::vector<Case> cases = loadCases();
  EXPECT_GE(cases.size(), 40u);
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end()) << "duplicate case name";
}

// Watertightness: a closed box (normals inward) whose only light is a quad outside it, facing
// it. Every ray from the light hits the box's outside (a back face: absorbed) or escapes; a
// ray that slipped through a crack along an edge or corner would light the inside. So every
// box vertex must have radiosity exactly 0 after many rays; the light's own vertices lie
// outside the box and keep their emission.
TEST(Watertight, ClosedBoxLitFromOutsideReceivesExactlyNothing) {
  const fs::path root = fs::temp_directory_path() / ("radmesh-catalogue-" + std::to_string(::getpid()) + "-watertight");
  fs::remove_all(root);
  fs::create_directories(root / "out");
  struct Cleanup {
    fs::path root;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(root, ignored);
    }
  } cleanup{root};
  {
    std::ofstream obj(root / "box.obj"), mtl(root / "box.mtl");
    mtl << "newmtl grey\nKd 0.7 0.7 0.7\nnewmtl light\nKd 0 0 0\nKe 5 5 5\n";
    obj << "mtllib box.mtl\n"
           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
           // The light: 2 x 2 at y = 1.5, facing down (-y), over the box's top.
           "v -0.5 1.5 -0.5\nv 1.5 1.5 -0.5\nv 1.5 1.5 1.5\nv -0.5 1.5 1.5\n"
           "usemtl grey\n"
           // Box faces counter-clockwise seen from inside (normals inward).
           "f 1 2 3 4\n"  // z = 0, normal +z
           "f 5 8 7 6\n"  // z = 1, normal -z
           "f 1 4 8 5\n"  // x = 0, normal +x
           "f 2 6 7 3\n"  // x = 1, normal -x
           "f 1 5 6 2\n"  // y = 0, normal +y
           "f 4 3 7 8\n"  // y = 1, normal -y
           "usemtl light\n"
           "f 9 10 11 12\n";  // normal -y: faces the box top
  }
  const std::string command = "cd " + quote(root.string()) + " && timeout -k 10 300 " + quote(RADMESH_EXE) +
                              " refine box.obj -q -o out/box.ply --rays 200000 --threads 2";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  const PlyValues ply = readPly(readFile(root / "out" / "box.ply"));
  std::size_t boxVertices = 0, litLight = 0;
  for (const auto& v : ply.vertices) {
    const bool inBox = v[0] >= 0 && v[0] <= 1 && v[1] >= 0 && v[1] <= 1 && v[2] >= 0 && v[2] <= 1;
    if (inBox) {
      ++boxVertices;
      EXPECT_TRUE(v[3] == 0 && v[4] == 0 && v[5] == 0)
          << "light leaked into the box at (" << v[0] << ", " << v[1] << ", " << v[2] << "): " << v[3];
    } else {
      litLight += v[3] > 0 ? 1 : 0;
    }
  }
  // No energy enters, so nothing drives refinement: the box stays 6 quads, 4 own corners each
  // (corners are shared only within one surface). Fewer would mean faces went missing.
  EXPECT_EQ(boxVertices, 24u);
  EXPECT_EQ(litLight, 4u) << "the light's 4 corners carry its emission";
  for (double r : ply.radiosity) EXPECT_TRUE(std::isfinite(r) && r >= 0) << r;
}

}  // namespace
