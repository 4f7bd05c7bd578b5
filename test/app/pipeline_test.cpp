// The refine pipeline as a library: a typed result that the report serialises, outputs that are
// all or nothing, cancellation, and the in-memory hand-off render uses.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/pipeline.h"
#include "app/report.h"
#include "core/cancel.h"
#include "core/error.h"

namespace radmesh::app {
namespace {

namespace fs = std::filesystem;

/// A scratch folder removed afterwards.
struct Scratch {
  fs::path root = fs::temp_directory_path() / ("radmesh-app-" + std::to_string(::getpid()) + "-" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Scratch() {
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(root, ignored);
  }
};

/// A small, fast job: the furnace cube (6 patches) at few rays.
RefineJob smallJob() {
  RefineJob job;
  job.scene = "furnace-cube";
  job.solver.monteCarlo.rays = 5000;
  job.solver.monteCarlo.averagingIterations = 0;
  job.solver.monteCarlo.iterations = 3;
  return job;
}

TEST(Pipeline, TheReportSerialisesTheTypedResult) {
  Scratch s;
  RefineJob job = smallJob();
  job.outputs = {(s.root / "a.ply").string(), (s.root / "a.obj").string()};
  job.report = (s.root / "r.json").string();
  const RefineResult r = runJob(job, {});
  EXPECT_EQ(r.patches, 6u);
  EXPECT_GE(r.stats.leaves, r.patches);
  EXPECT_EQ(r.facesWritten, r.stats.leaves) << "polygons: one face per leaf";
  EXPECT_FALSE(r.job.epsilon.has_value() && *r.job.epsilon != r.job.solver.epsilon);
  EXPECT_EQ(r.job.solver.epsilon, defaultEpsilon(job.solver.oracle)) << "unset eps resolves to the oracle's default";
  EXPECT_FALSE(r.polygons.has_value()) << "kept only on request";
  std::ifstream in(job.report);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["counts"]["leaves"], r.stats.leaves);
  EXPECT_EQ(report["counts"]["faces_written"], r.facesWritten);
  EXPECT_EQ(report["settings"]["eps"], r.job.solver.epsilon);
  EXPECT_EQ(report["settings"]["oracle"], "mi");
  EXPECT_EQ(report["settings"]["rays"], 5000);
  EXPECT_EQ(report["exposure"], r.exposure);
  EXPECT_TRUE(fs::exists(s.root / "a.ply") && fs::exists(s.root / "a.obj"));
}

TEST(Pipeline, TheToneCurveReachesTheFilesAndTheClippedAreaTheReport) {
  // The closed lit cube: only the ceiling emits, so the automatic exposure maps the 95th
  // percentile of the walls and floor to white. Under clip the brightest faces (at or above that
  // percentile, a few per cent) have channels at 255; the shoulder keeps every grey below 255 up
  // to 56 times white, and no face here is 56 times brighter than the 95th percentile (B varies
  // by a factor of a few over a unit cube lit from one side).
  Scratch s;
  RefineJob job = smallJob();
  job.scene = "closed-cube-lit";
  job.outputs = {(s.root / "clip.ply").string()};
  job.report = (s.root / "clip.json").string();
  job.tonemap = ToneCurve::Clip;
  const RefineResult clip = runJob(job, {});
  EXPECT_GT(clip.clippedAreaFraction, 0.0);
  EXPECT_LT(clip.clippedAreaFraction, 0.5);
  std::ifstream clipReport(job.report);
  const nlohmann::json report = nlohmann::json::parse(clipReport);
  EXPECT_EQ(report["settings"]["tonemap"], "clip");
  EXPECT_EQ(report["display"]["tonemap"], "clip");
  EXPECT_EQ(report["display"]["exposure"], clip.exposure);
  EXPECT_EQ(report["display"]["clipped_area_fraction"], clip.clippedAreaFraction);

  job.tonemap = ToneCurve::Shoulder;
  job.outputs = {(s.root / "shoulder.ply").string()};
  job.report.clear();
  const RefineResult shoulder = runJob(job, {});
  EXPECT_EQ(shoulder.exposure, clip.exposure) << "the curve does not change the exposure";
  EXPECT_EQ(shoulder.clippedAreaFraction, 0.0);
  std::ifstream ply(s.root / "shoulder.ply", std::ios::binary);
  std::string header;
  std::getline(ply, header, '\0');
  EXPECT_NE(header.substr(0, 1000).find("tonemap shoulder"), std::string::npos);
}

TEST(Pipeline, KeepsThePolygonsInMemoryWithoutAnyOutput) {
  RefineJob job = smallJob();
  const RefineResult r = runJob(job, {}, {.keepPolygons = true});
  ASSERT_TRUE(r.polygons.has_value());
  EXPECT_EQ(r.polygons->faceCount(), r.stats.leaves);
  EXPECT_EQ(r.polygons->faceRadiosity.size(), r.polygons->faceCount());
  EXPECT_GT(r.exposure, 0);
  EXPECT_THROW(runJob(job, {}), UsageError) << "without the in-memory request a run needs an output";
}

TEST(Pipeline, ACancelledRunThrowsCancelledAndLeavesNoOutput) {
  Scratch s;
  RefineJob job = smallJob();
  job.outputs = {(s.root / "a.ply").string()};
  job.report = (s.root / "r.json").string();
  CancelToken token;
  token.cancel();
  JobCallbacks callbacks;
  callbacks.cancel = &token;
  EXPECT_THROW(runJob(job, callbacks), Cancelled);
  EXPECT_TRUE(fs::is_empty(s.root));
}

TEST(Pipeline, BadSettingsAreSettingErrorsNamingTheKeyBeforeAnyWork) {
  RefineJob job = smallJob();
  job.outputs = {"never-written.ply"};
  job.solver.kernelSamples = 1;
  try {
    checkJob(job);
    FAIL() << "samples 1 accepted";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "samples");
  }
  job = smallJob();
  job.outputs = {"never-written.ply"};
  job.texelSize = 0.5;  // without a lightmap
  try {
    checkJob(job);
    FAIL() << "texel size without a lightmap accepted";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "texel_size");
  }
  job.texelSize = 0;
  job.outputs = {"mesh.stl"};
  EXPECT_THROW(checkJob(job), UsageError);
  EXPECT_FALSE(fs::exists("never-written.ply"));
}

}  // namespace
}  // namespace radmesh::app
