// End-to-end test of `radmesh compare --quick`: the results files, their consistency, the
// face budgets, the errors against the reference, and the charts (when matplotlib is present).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int exitCode = -1;
  std::string out, err, command;
};

/// Runs radmesh with args, stdout and stderr captured into dir.
RunResult run(const fs::path& dir, const std::vector<std::string>& args) {
  RunResult r;
  r.command = "env -u RADMESH_DATA_DIR " + quote(RADMESH_EXE);
  for (const auto& a : args) r.command.append(" ").append(quote(a));
  const std::string full =
      r.command + " >" + quote((dir / "stdout").string()) + " 2>" + quote((dir / "stderr").string()) + " </dev/null";
  const int status = std::system(full.c_str());
  if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  r.out = readFile(dir / "stdout");
  r.err = readFile(dir / "stderr");
  return r;
}

std::string describe(const RunResult& r) {
  return "command: " + r.command + "\nexit " + std::to_string(r.exitCode) + "\n--- stdout ---\n" + r.out + "\n--- stderr ---\n" +
         r.err;
}

/// A minimal CSV reader (no quoted fields: compare writes none for the built-in scenes), written
/// independently of the command's writer.
std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

/// A scratch directory per test, removed afterwards.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / ("radmesh-compare-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

bool matplotlibPresent() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

/// PNG signature and a non-empty IHDR (width, height > 0), read by hand.
void expectValidPng(const fs::path& path) {
  const std::string bytes = readFile(path);
  ASSERT_GE(bytes.size(), 33u) << path;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(bytes.substr(12, 4), "IHDR") << path;
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  EXPECT_GT(be32(16), 100u) << path << " width";
  EXPECT_GT(be32(20), 100u) << path << " height";
}

const std::vector<std::string> kHeader{"scene",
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

TEST(Compare, QuickRunWritesConsistentResults) {
  Scratch scratch;
  const fs::path out = scratch.root() / "out";
  const RunResult r = run(scratch.root(), {"compare", "cornell-box", "-o", out.string(), "--quick", "--reference-cache",
                                           (scratch.root() / "cache").string()});
  ASSERT_EQ(r.exitCode, 0) << describe(r);

  const auto csv = readCsv(out / "results.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv[0], kHeader);
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < kHeader.size(); ++k) column[kHeader[k]] = k;

  // --quick: oracles mi, power, smooth; samples 4, 10 (power once, "n/a"); budget 300; seed 1;
  // solvers hmc and gather: hmc 2 + 1 + 2, gather 2 + 2 + 2 (its links take form factors from
  // kernel samples, so power has samples there) = 11 runs, each exactly once.
  std::set<std::tuple<std::string, std::string, std::string, std::string, std::string>> expected;
  for (const char* solver : {"hmc", "gather"})
    for (const auto& [oracle, samples] : std::vector<std::pair<std::string, std::string>>{
             {"mi", "4"}, {"mi", "10"}, {"power", "4"}, {"power", "10"}, {"smooth", "4"}, {"smooth", "10"}})
      if (!(std::string(solver) == "hmc" && oracle == "power")) expected.insert({solver, oracle, samples, "300", "1"});
  expected.insert({"hmc", "power", "n/a", "300", "1"});
  std::set<std::tuple<std::string, std::string, std::string, std::string, std::string>> seen;
  int flagged = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const auto& row = csv[i];
    ASSERT_EQ(row.size(), kHeader.size()) << "row " << i;
    auto at = [&](const char* name) { return row[column.at(name)]; };
    auto num = [&](const char* name) { return std::stod(at(name)); };
    EXPECT_TRUE(seen.insert({at("solver"), at("oracle"), at("samples"), at("budget"), at("seed")}).second)
        << "duplicate row " << i;
    // The search never returns an infeasible mesh: faces ≤ budget always; within 2 % below it
    // unless the search hit its noise floor, which the row must flag.
    const double faces = num("faces"), budget = num("budget");
    EXPECT_LE(faces, budget) << "row " << i;
    const bool within = faces >= 0.98 * budget;
    EXPECT_EQ(at("within_tolerance"), within ? "1" : "0") << "row " << i;
    if (!within) {
      ++flagged;
      std::printf("note: %s samples %s got %g faces for budget %g (flagged)\n", at("oracle").c_str(), at("samples").c_str(),
                  faces, budget);
    }
    EXPECT_GT(num("eps"), 0) << "row " << i;
    // total_rays counts every stage (app::RunCost): the kept solve, its oracle, the face-budget
    // trials that were not kept, and the display pass's gather.
    EXPECT_DOUBLE_EQ(num("total_rays"),
                     num("radiosity_rays") + num("oracle_rays") + num("search_rays") + num("gather_rays"));
    // The runs have the display pass (refine's defaults), so it traced rays; a search of more
    // than one trial threw trials away, and their rays are not the kept solve's.
    EXPECT_GT(num("gather_rays"), 0) << "row " << i;
    if (num("trials") > 1) EXPECT_GT(num("search_rays"), 0) << "row " << i;
    // The whole run's seconds hold the kept solve's and the display pass's.
    EXPECT_GE(num("seconds_total"), num("seconds_solve") + num("seconds_display")) << "row " << i;
    if (at("solver") == "hmc") {
      EXPECT_GT(num("radiosity_rays"), 0) << "row " << i;
      // hmc's power oracle traces no shadow rays; mi and smooth trace samples per evaluation.
      if (at("oracle") == "power")
        EXPECT_EQ(num("oracle_rays"), 0) << "row " << i;
      else
        EXPECT_DOUBLE_EQ(num("oracle_rays"), num("oracle_evaluations") * std::stod(at("samples"))) << "row " << i;
    } else {
      // gather shoots no radiosity rays: all its rays are kernel samples (they give the form factors).
      EXPECT_EQ(num("radiosity_rays"), 0) << "row " << i;
      EXPECT_GT(num("oracle_rays"), 0) << "row " << i;
    }
    EXPECT_NEAR(num("mesh_bytes"), num("bytes_per_leaf") * faces, 1e-6 * num("mesh_bytes"));
    EXPECT_GT(num("max_rss_bytes"), num("mesh_bytes"));  // the process holds at least the mesh
    const double noise = num("reference_noise");
    for (const char* e : {"flat_rel_l2_luminance", "gouraud_rel_l2_luminance", "flat_rel_l2_r", "gouraud_rel_l2_b",
                          "flat_p95_luminance", "gouraud_p95_luminance"}) {
      EXPECT_TRUE(std::isfinite(num(e)) && num(e) > 0) << e << " = " << at(e) << " in row " << i;
    }
    // The reference's noise must be below the errors for a ranking to mean anything; if it is
    // not, that is a finding about the quick settings (more reference paths are needed).
    EXPECT_LT(noise, num("gouraud_rel_l2_luminance")) << "FINDING: reference noise not below the Gouraud error, row " << i;
    EXPECT_LT(noise, num("flat_rel_l2_luminance")) << "FINDING: reference noise not below the flat error, row " << i;
    EXPECT_GT(noise, 0);
    // The Cornell box has all three regions (the blocks' penumbrae, its concave corners, the lit
    // floor between the blocks), so each has probes and a finite, positive error in every run.
    for (const char* region : {"penumbra", "concave_edges", "open_lit_floor"}) {
      const std::string name = region;
      EXPECT_GT(std::stoi(at((name + "_probes").c_str())), 0) << name << " in row " << i;
      for (const char* kind : {"_flat_rel_l2_luminance", "_gouraud_rel_l2_luminance"}) {
        const double e = num((name + kind).c_str());
        EXPECT_TRUE(std::isfinite(e) && e > 0) << name + kind << " in row " << i;
      }
    }
  }
  EXPECT_EQ(seen, expected);
  std::printf("%d of %zu runs flagged (not within 2 %% of the budget)\n", flagged, csv.size() - 1);

  // results.json parses and agrees with the CSV.
  const auto json = nlohmann::json::parse(readFile(out / "results.json"));
  ASSERT_EQ(json["runs"].size(), csv.size() - 1);
  for (std::size_t i = 0; i < json["runs"].size(); ++i) {
    const auto& run = json["runs"][i];
    EXPECT_EQ(std::to_string(run["faces"].get<long long>()), csv[i + 1][column["faces"]]);
    EXPECT_EQ(run["report"]["counts"]["leaves"], run["faces"]);
    EXPECT_TRUE(fs::exists(out / "meshes" / run["mesh"].get<std::string>()));
    const auto& penumbra = run["report"]["error"]["regions"]["penumbra"];
    EXPECT_EQ(std::to_string(penumbra["probes"].get<long long>()), csv[i + 1][column["penumbra_probes"]]);
    EXPECT_NEAR(std::stod(csv[i + 1][column["penumbra_gouraud_rel_l2_luminance"]]),
                penumbra["gouraud"]["rel_l2_luminance"].get<double>(), 1e-8);  // CSV keeps 9 digits
  }
  EXPECT_EQ(json["reference"]["paths_per_probe"], 256);  // --quick's
  EXPECT_GE(json["reference"]["probes"].get<int>(), 2000);
  EXPECT_GT(json["machine"]["nproc"].get<int>(), 0);
  // The summary table has a line per (oracle, samples).
  EXPECT_NE(r.out.find("median eps"), std::string::npos) << r.out;

  if (matplotlibPresent()) {
    for (const char* png : {"error_vs_time.png", "error_vs_faces.png", "error_vs_rays.png", "stability.png", "faces_vs_eps.png"})
      expectValidPng(out / png);
  } else {
    std::printf("matplotlib missing: charts not checked\n");
    EXPECT_NE(r.out.find("python3-matplotlib"), std::string::npos) << r.out;
  }
  // No temporaries left behind.
  for (const auto& entry : fs::directory_iterator(out)) EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();

  // tools/results_section.py (what tools/results.sh writes into README "Results") on this CSV:
  // it replaces exactly the text between the markers, with one table row per (solver, oracle,
  // samples) — the 11 runs above at one budget and seed — and a findings line per solver.
  const fs::path readme = scratch.root() / "README.md";
  const std::string before = "# Title\n\nkept above\n<!-- results:begin -->\nstale text\n<!-- results:end -->\nkept below\n";
  {
    std::ofstream f(readme);
    f << before;
  }
  const std::string script = std::string(RADMESH_TOOLS_DIR) + "/results_section.py";
  const std::string command =
      "/usr/bin/python3 '" + script + "' --readme '" + readme.string() + "' '" + (out / "results.csv").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const std::string after = readFile(readme);
  EXPECT_EQ(after.find("stale text"), std::string::npos) << after;
  EXPECT_EQ(after.rfind("# Title\n\nkept above\n<!-- results:begin -->\n", 0), 0u) << after;
  EXPECT_NE(after.find("\n<!-- results:end -->\nkept below\n"), std::string::npos) << after;
  EXPECT_NE(after.find("### Cornell box"), std::string::npos) << after;
  std::size_t rows = 0;
  std::istringstream lines(after);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("| hmc | ", 0) == 0 || line.rfind("| gather | ", 0) == 0) ++rows;
  EXPECT_EQ(rows, csv.size() - 1) << after;  // one seed: a row per run
  for (const char* finding : {"**hmc, 300 faces**", "**gather, 300 faces**"})
    EXPECT_NE(after.find(finding), std::string::npos) << finding;

  // A --failures table (caption line + `radmesh failures` Markdown) is included as it is, with a
  // blank line after the caption so that Markdown sees a table.
  const fs::path failures = scratch.root() / "failures.md";
  {
    std::ofstream f(failures);
    f << "At the default eps:\n| scene | yes |\n|---|---|\n| shared_edge | 0 |\n";
  }
  {
    std::ofstream f(readme);
    f << before;
  }
  ASSERT_EQ(std::system((command + " --failures '" + failures.string() + "'").c_str()), 0);
  EXPECT_NE(readFile(readme).find("At the default eps:\n\n| scene | yes |\n|---|---|\n| shared_edge | 0 |\n"), std::string::npos)
      << readFile(readme);

  // Without the markers it refuses (exit 1) and leaves the file as it was.
  {
    std::ofstream f(readme);
    f << "no markers here\n";
  }
  EXPECT_NE(std::system((command + " 2>/dev/null").c_str()), 0);
  EXPECT_EQ(readFile(readme), "no markers here\n");
}

// --rays a,b is a cost axis for hmc: one hmc run per count (more first-iteration rays trace more
// radiosity rays in all), each with its own mesh; gather shoots no radiosity rays, so it runs
// once and says "n/a".
TEST(Compare, SeveralRayCountsRunHmcPerCountAndGatherOnce) {
  Scratch scratch;
  const fs::path out = scratch.root() / "out";
  const RunResult r =
      run(scratch.root(), {"compare", "cornell-box", "-o", out.string(), "--quick", "--oracles", "power", "--samples", "4",
                           "--rays", "2e4,40000", "--no-charts", "--reference-cache", (scratch.root() / "cache").string()});
  ASSERT_EQ(r.exitCode, 0) << describe(r);
  const auto csv = readCsv(out / "results.csv");
  ASSERT_EQ(csv.size(), 4u) << "header + hmc power at 2 ray counts + gather power once";
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < csv[0].size(); ++k) column[csv[0][k]] = k;
  std::map<std::string, double> hmcRadiosityRays;
  int gatherRows = 0;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const auto& row = csv[i];
    if (row[column["solver"]] == "gather") {
      ++gatherRows;
      EXPECT_EQ(row[column["rays_setting"]], "n/a");
    } else {
      hmcRadiosityRays[row[column["rays_setting"]]] = std::stod(row[column["radiosity_rays"]]);
    }
  }
  EXPECT_EQ(gatherRows, 1);
  ASSERT_EQ(hmcRadiosityRays.size(), 2u);
  // The first iteration alone shoots the setting's rays; later ones add more.
  EXPECT_GE(hmcRadiosityRays.at("20000"), 20000);
  EXPECT_GE(hmcRadiosityRays.at("40000"), 40000);
  EXPECT_GT(hmcRadiosityRays.at("40000"), hmcRadiosityRays.at("20000"));
  const auto json = nlohmann::json::parse(readFile(out / "results.json"));
  std::set<std::string> meshes;
  for (const auto& run : json["runs"]) {
    meshes.insert(run["mesh"].get<std::string>());
    EXPECT_TRUE(fs::exists(out / "meshes" / run["mesh"].get<std::string>()));
  }
  EXPECT_EQ(meshes, (std::set<std::string>{"hmc-power-r20000-b300-seed1.ply", "hmc-power-r40000-b300-seed1.ply",
                                           "gather-power-s4-b300-seed1.ply"}));
}

TEST(Compare, BadListsAreUsageErrors) {
  Scratch scratch;
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--oracles", "mi,bogus"},
                                               {"--samples", "4,x"},
                                               {"--budgets", "0"},
                                               {"--budgets", "2.5e0"},
                                               {"--rays", "0"},
                                               {"--rays", "1000,"},
                                               // Listed twice (2e4 is 20000): the runs would overwrite each other's meshes.
                                               {"--rays", "2e4,20000"},
                                               {"--budgets", "300,300"},
                                               {"--oracles", "mi,mi"},
                                               {"--solvers", "nope"}}) {
    std::vector<std::string> all{"compare", "cornell-box", "-o", (scratch.root() / "out").string()};
    all.insert(all.end(), args.begin(), args.end());
    const RunResult r = run(scratch.root(), all);
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find(args[0]), std::string::npos) << describe(r);
    EXPECT_FALSE(fs::exists(scratch.root() / "out" / "results.csv"));
  }
}

}  // namespace
