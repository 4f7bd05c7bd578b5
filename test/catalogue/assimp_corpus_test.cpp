// The assimp-testmodels corpus: `radmesh refine` over every OBJ file Debian's assimp-testmodels
// ships (files real exporters wrote), each against its expected outcome in a table.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

// Where Debian's assimp-testmodels puts its models (tools/bootstrap.sh installs it).
const fs::path kModels = "/usr/share/assimp/models";

/// One model and what radmesh must do with it: refine it into `patches` input patches (exit
/// 0), or refuse it (exit 1) with every string of `stderrHas` in the message.
struct Model {
  std::string file;                    ///< below kModels
  std::vector<std::string> extraArgs;  ///< e.g. a light for a model without emitters
  int exit = 0;
  std::size_t patches = 0;             ///< input patches (report counts.patches) when exit is 0
  std::vector<std::string> stderrHas;  ///< substrings of stderr (errors, or warnings on success)
};

void PrintTo(const Model& m, std::ostream* os) { *os << m.file; }

// clang-format off
const std::vector<Model> kTable = {
  // Read without complaint, but no material emits and radmesh has no light of its own yet.
  {"OBJ/WusonOBJ.obj", {}, 1, 0, {"WusonOBJ.obj: scene has no emitter"}},
  {"OBJ/box.obj", {}, 1, 0, {"box.obj: scene has no emitter"}},
  {"OBJ/box_longline.obj", {}, 1, 0, {"box_longline.obj: scene has no emitter"}},
  {"OBJ/box_mat_with_spaces.obj", {}, 1, 0, {"box_mat_with_spaces.obj: scene has no emitter"}},
  {"OBJ/box_without_lineending.obj", {}, 1, 0, {"box_without_lineending.obj: scene has no emitter"}},
  {"OBJ/concave_polygon.obj", {}, 1, 0, {"concave_polygon.obj: scene has no emitter"}},
  {"OBJ/cube_mtllib_after_g.obj", {}, 1, 0, {"cube_mtllib_after_g.obj: scene has no emitter"}},
  {"OBJ/cube_usemtl.obj", {}, 1, 0, {"cube_usemtl.obj: scene has no emitter"}},
  {"OBJ/cube_with_vertexcolors.obj", {}, 1, 0, {"cube_with_vertexcolors.obj: scene has no emitter"}},
  {"OBJ/cube_with_vertexcolors_uni.obj", {}, 1, 0, {"cube_with_vertexcolors_uni.obj: scene has no emitter"}},
  {"OBJ/empty_mat.obj", {}, 1, 0, {"empty_mat.obj: scene has no emitter"}},
  {"OBJ/multiple_spaces.obj", {}, 1, 0, {"multiple_spaces.obj: scene has no emitter"}},
  {"OBJ/regr01.obj", {}, 1, 0, {"regr01.obj: scene has no emitter"}},
  {"OBJ/regr_3429812.obj", {}, 1, 0, {"regr_3429812.obj: scene has no emitter"}},
  {"OBJ/space_in_material_name.obj", {}, 1, 0, {"space_in_material_name.obj: scene has no emitter"}},
  {"OBJ/spider.obj", {}, 1, 0, {"spider.obj: scene has no emitter"}},
  {"OBJ/testmixed.obj", {}, 1, 0, {"testmixed.obj: scene has no emitter"}},
  // Refused for what is really wrong with them.
  {"OBJ/box_UTF16BE.obj", {}, 1, 0, {"box_UTF16BE.obj:1: the file is UTF-16 encoded text"}},
  {"OBJ/number_formats.obj", {}, 1, 0, {"number_formats.obj:11: cannot read '3.1+e2' as a number"}},
  {"OBJ/point_cloud.obj", {}, 1, 0, {"point_cloud.obj: scene has no faces"}},
  {"OBJ/testline.obj", {}, 1, 0, {"testline.obj: scene has no faces (it holds only points 'p' or lines 'l'"}},
  {"OBJ/testpoints.obj", {}, 1, 0, {"testpoints.obj: scene has no faces (it holds only points 'p' or lines 'l'"}},
  {"invalid/empty.obj", {}, 1, 0, {"empty.obj: scene has no faces"}},
  {"invalid/malformed.obj", {}, 1, 0, {"malformed.obj:23: vertex index 12 is out of range: 8 v statements so far"}},
  {"invalid/malformed2.obj", {}, 1, 0, {"malformed2.obj:23: face has 0 vertices"}},
};
// clang-format on

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class AssimpCorpus : public ::testing::TestWithParam<Model> {};

TEST_P(AssimpCorpus, RefinesOrIsRefusedAsExpected) {
  const Model& m = GetParam();
  if (!fs::exists(kModels / m.file)) GTEST_SKIP() << kModels / m.file << " is missing: install assimp-testmodels (tools/bootstrap.sh does)";
  const fs::path dir = fs::temp_directory_path() / ("radmesh-corpus-" + std::to_string(::getpid()) + "-" + fs::path(m.file).stem().string());
  fs::remove_all(dir);
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{dir};
  // 20000 rays: enough to refine every model, a few seconds at most; timeout(1) catches a hang.
  std::string command = "env -u RADMESH_DATA_DIR timeout -k 10 300 " + quote(RADMESH_EXE) + " refine " + quote((kModels / m.file).string()) +
                        " -o " + quote((dir / "a.ply").string()) + " --report " + quote((dir / "r.json").string()) + " --rays 20000";
  for (const auto& a : m.extraArgs) command += " " + quote(a);
  const fs::path err = dir / "stderr";
  const int status = std::system((command + " >/dev/null 2>" + quote(err.string()) + " </dev/null").c_str());
  ASSERT_TRUE(status != -1 && WIFEXITED(status)) << command;
  const int exitCode = WEXITSTATUS(status);
  const std::string stderrText = readFile(err);
  const std::string described = "command: " + command + "\nexit code: " + std::to_string(exitCode) + "\n--- stderr ---\n" + stderrText;
  ASSERT_NE(exitCode, 124) << "timed out (a hang)\n" << described;
  ASSERT_LT(exitCode, 128) << "crashed\n" << described;
  EXPECT_EQ(exitCode, m.exit) << described;
  for (const auto& part : m.stderrHas) EXPECT_NE(stderrText.find(part), std::string::npos) << "stderr should contain '" << part << "'\n" << described;
  if (m.exit == 0 && exitCode == 0) {
    const auto report = nlohmann::json::parse(readFile(dir / "r.json"));
    EXPECT_EQ(report.at("counts").at("patches").get<std::size_t>(), m.patches) << described;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, AssimpCorpus, ::testing::ValuesIn(kTable), [](const auto& info) {
  std::string name = info.param.file;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
});

// A model added to the package (or the table going stale) must not go unnoticed.
TEST(AssimpCorpusTable, CoversEveryObjFileOfThePackage) {
  if (!fs::exists(kModels)) GTEST_SKIP() << kModels << " is missing: install assimp-testmodels (tools/bootstrap.sh does)";
  std::set<std::string> inTable, onDisk;
  for (const Model& m : kTable) inTable.insert(m.file);
  for (const char* sub : {"OBJ", "invalid"})
    for (const auto& entry : fs::directory_iterator(kModels / sub))
      if (entry.path().extension() == ".obj") onDisk.insert(std::string(sub) + "/" + entry.path().filename().string());
  EXPECT_EQ(inTable, onDisk);
  EXPECT_EQ(onDisk.size(), 25u);  // 22 under OBJ/, 3 under invalid/ in assimp-testmodels 5.2.5
}

}  // namespace
