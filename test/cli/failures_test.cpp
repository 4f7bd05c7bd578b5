// End-to-end test of `radmesh failures --quick`: the CSV has one row per scene x setting x seed,
// with meshes written; the shared-edge verdicts follow their threshold (the claim: see below).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// Splits one CSV line; double quotes protect commas (an independent reader, not the writer's).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

TEST(Failures, QuickRunWritesEveryRowAndMeshes) {
  const fs::path dir = fs::temp_directory_path() / ("radmesh-failures-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string stdoutPath = (dir.string() + ".md");
  const std::string command =
      std::string("'") + RADMESH_EXE + "' failures --quick -q -o '" + dir.string() + "' > '" + stdoutPath + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  std::ifstream csv(dir / "failures.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* name : {"scene", "oracle", "samples", "seed", "leaves", "verdict", "value", "mesh"})
    ASSERT_TRUE(column.count(name)) << name;

  // 4 scenes x (mi 4, mi 10, power, smooth 4, smooth 10) x 2 seeds (--quick).
  std::set<std::string> keys;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    const auto f = splitCsv(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    ++rows;
    keys.insert(f[column["scene"]] + "/" + f[column["oracle"]] + "/" + f[column["samples"]] + "/" + f[column["seed"]]);
    const std::string verdict = f[column["verdict"]];
    EXPECT_TRUE(verdict == "yes" || verdict == "no") << line;
    EXPECT_GT(std::stoul(f[column["leaves"]]), 0u) << line;
    EXPECT_TRUE(fs::is_regular_file(dir / f[column["mesh"]])) << line;
  }
  EXPECT_EQ(rows, 40u);
  EXPECT_EQ(keys.size(), 40u);  // every row a distinct run
  for (const char* scene : {"shared_edge", "small_occluder", "smooth_floor", "symmetric_room"})
    for (const char* setting : {"mi/4", "mi/10", "power/-", "smooth/4", "smooth/10"})
      for (const char* seed : {"1", "2"})
        EXPECT_TRUE(keys.count(std::string(scene) + "/" + setting + "/" + seed)) << scene << " " << setting << " " << seed;

  // The Markdown table: header, rule, one line per scene x setting (4 x 5).
  std::ifstream md(stdoutPath);
  std::size_t tableLines = 0;
  while (std::getline(md, line)) tableLines += line.rfind("| ", 0) == 0 || line.rfind("|---", 0) == 0;
  EXPECT_EQ(tableLines, 2u + 20u);

  // The paper's claim is that the smooth oracle refines down to the minimum area along the
  // shared edge more often than MI. At each oracle's default eps (what `failures` runs) neither
  // does on this scene (measured: 0 of the runs for every oracle, --quick and full), so only the
  // mechanics are checked: each oracle has its runs (2 mi settings x 2 seeds, ...) and the
  // verdict follows the documented threshold (yes iff the fraction beside the edge >= 0.5).
  std::ifstream again(dir / "failures.csv");
  std::getline(again, line);
  std::map<std::string, int> sharedEdgeRuns;
  while (std::getline(again, line)) {
    const auto f = splitCsv(line);
    if (f[column["scene"]] != "shared_edge") continue;
    ++sharedEdgeRuns[f[column["oracle"]]];
    const double value = std::stod(f[column["value"]]);
    EXPECT_GE(value, 0.0) << line;
    EXPECT_LE(value, 1.0) << line;
    EXPECT_EQ(f[column["verdict"]], value >= 0.5 ? "yes" : "no") << line;
  }
  EXPECT_EQ(sharedEdgeRuns["mi"], 4);
  EXPECT_EQ(sharedEdgeRuns["smooth"], 4);
  EXPECT_EQ(sharedEdgeRuns["power"], 2);

  // The oracle's own mesh: a run's mesh is the one `refine` writes with the solver placing every
  // face (--display-share 0, no vertex gather) at the same settings, byte for byte (the same
  // seed gives the same output). With the display pass on, the display refinement would have
  // added its own splits (at its default share, half the faces) and gathered vertex colours.
  std::string failuresMesh;
  {
    std::ifstream csvAgain(dir / "failures.csv");
    std::getline(csvAgain, line);
    while (std::getline(csvAgain, line)) {
      const auto f = splitCsv(line);
      if (f[column["scene"]] == "small_occluder" && f[column["oracle"]] == "mi" && f[column["samples"]] == "10" &&
          f[column["seed"]] == "1")
        failuresMesh = f[column["mesh"]];
    }
  }
  ASSERT_FALSE(failuresMesh.empty());
  const fs::path oracleOnly = dir / "oracle_only.ply";
  const std::string refine = std::string("'") + RADMESH_EXE + "' refine small_occluder --oracle mi --samples 10 --rays 20000 " +
                             "--seed 1 --display-share 0 --vertex-rays 0 -q -o '" + oracleOnly.string() + "'";
  ASSERT_EQ(std::system(refine.c_str()), 0) << refine;
  auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string expected = bytes(oracleOnly);
  ASSERT_FALSE(expected.empty());
  EXPECT_TRUE(bytes(dir / failuresMesh) == expected) << failuresMesh << " differs from " << refine;
  fs::remove_all(dir);
  fs::remove(stdoutPath);
}

}  // namespace
