// The refine pipeline as a library: a typed result that the report serialises, outputs that are
// all or nothing, cancellation, and the in-memory hand-off render uses.
#include <gtest/gtest.h>
#include <png.h>
#include <tiny_gltf.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "app/report.h"
#include "display/display_refine.h"
#include "display/vertex_fit.h"
#include "core/cancel.h"
#include "core/error.h"
#include "mesh/simplify.h"
#include "surface/triangulate.h"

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

/// The display pass at a test's cost: these tests check what reaches the report and the files,
/// not accuracy, so they pin a cheap gather (32 rays a point, 4 fit points a face, no near hits,
/// no extra vertex bounce rays) and keep every stage of the pass running. At refine's defaults
/// the furnace cube's display pass (every surface emits, so every point is noisy and the
/// refinement spends its whole budget) took 7 s in Release and about 95 s under the sanitizers.
void pinCheapDisplayPass(RefineJob& job) {
  job.vertexRays = 32;
  job.vertexFit = 4;
  job.nearHitRadius = 0;
  job.vertexBounceFactor = 1;
}

/// A small, fast job: the furnace cube (6 patches) at few rays.
RefineJob smallJob() {
  RefineJob job;
  job.scene = "furnace-cube";
  job.solver.monteCarlo.rays = 5000;
  job.solver.monteCarlo.averagingIterations = 0;
  job.solver.monteCarlo.iterations = 3;
  pinCheapDisplayPass(job);
  return job;
}

/// The key of the SettingError checkJob throws for `job`; "" when it accepts the job, so that
/// the caller's EXPECT_EQ fails and says which key it expected.
std::string refusedSetting(const RefineJob& job) {
  try {
    checkJob(job);
  } catch (const SettingError& e) {
    return e.key();
  }
  return "";
}

TEST(Defaults, TheLibrarysDisplayGatherIsRefines) {
  // One home for the display pass's defaults: a default job's gather is the library's default
  // gather, field by field (the defaulted operator==), and the fit the library derives from it
  // is the fit's default; a default changed on one side only fails here.
  const RefineJob job;
  EXPECT_EQ(displayGatherOptions(job, job.solver), VertexGatherOptions{});
  EXPECT_EQ(fitOptions(VertexGatherOptions{}), VertexFitOptions{});
  EXPECT_EQ(DisplayRefineOptions{}.maxDepth, job.solver.maxDepth);
  // Each of the job's display settings reaches its field.
  RefineJob other;
  other.vertexRays = 101;
  other.nearHitRadius = 1.5;
  other.vertexPrecision = 0.02;
  other.vertexError = 0.03;
  other.fitRays = 77;
  other.vertexBounceFactor = 2;
  other.indirectReuse = 0.4;
  other.vertexFit = 9;
  other.solver.seed = 5;
  other.solver.threads = 1;
  const VertexGatherOptions g = displayGatherOptions(other, other.solver);
  EXPECT_EQ(g.lightSamples, 50);
  EXPECT_EQ(g.bounceRays, 51);
  EXPECT_EQ(g.nearHitRadius, 1.5);
  EXPECT_EQ(g.relativeError, 0.02);
  EXPECT_EQ(g.adaptiveError, 0.03);
  EXPECT_EQ(g.fitRaysPerPoint, 77);
  EXPECT_EQ(g.vertexBounceFactor, 2);
  EXPECT_EQ(g.indirectReuse, 0.4);
  EXPECT_EQ(g.fitPointsPerFace, 9);
  EXPECT_EQ(g.seed, 5u);
  EXPECT_EQ(g.threads, 1);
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
  // The cost block: the run's every stage, and the stages as the typed result has them.
  const RunCost c = runCost(r);
  ASSERT_TRUE(r.displayRefine.has_value()) << "refine's defaults run the display pass";
  EXPECT_GT(c.gatherRays(), 0u);
  EXPECT_EQ(c.gatherRays(), r.displayRefine->rays);
  EXPECT_EQ(report["cost"]["rays"]["total"], c.totalRays());
  EXPECT_EQ(report["cost"]["rays"]["total"].get<std::uint64_t>(),
            r.stats.radiosityRays + r.stats.oracleShadowRays + r.displayRefine->rays);
  EXPECT_GE(report["cost"]["seconds"]["total"].get<double>(), r.stats.secondsTotal + r.seconds.display);
  EXPECT_LE(report["cost"]["seconds"]["total"].get<double>(), r.seconds.total);
  // The irradiance caching's counts: of the vertices gathered and of the faces the fit covered.
  const auto& d = report["display_refine"];
  EXPECT_EQ(d["vertices"], r.displayRefine->vertices);
  EXPECT_EQ(d["vertices_interpolated"], r.displayRefine->verticesInterpolated);
  EXPECT_EQ(d["fit_faces"], r.facesWritten) << "the fit covers every final leaf, one face each";
  EXPECT_EQ(d["fit_faces_reusing_corners"], r.displayRefine->fitFacesReusing);
  EXPECT_LE(r.displayRefine->verticesInterpolated, r.displayRefine->vertices);
  EXPECT_LE(r.displayRefine->fitFacesReusing, r.displayRefine->fitFaces);
}

TEST(Pipeline, TheReportCountsTheLeavesAtTheAreaFloor) {
  // A leaf is at the area floor when its children would fall below --min-area (or it is at
  // --max-depth): tools/paper_claims.sh reads it as the sign of an oracle refining to the
  // floor. The furnace cube's six faces are each 1/6 of the scene's area, so with min-area 0.5
  // none can split and all six are at the floor; with min-area 1e-5 and an ε of 10^6 × the
  // strongest emitter's power no interaction asks for a split, and none is at the floor.
  Scratch s;
  RefineJob job = smallJob();
  job.vertexRays = 0;
  job.displayShare = 0;
  job.outputs = {(s.root / "a.ply").string()};
  job.report = (s.root / "r.json").string();
  job.solver.minArea = 0.5;
  const RefineResult floor = runJob(job, {});
  EXPECT_EQ(floor.stats.leaves, 6u);
  EXPECT_EQ(floor.leavesAtAreaFloor, 6u);
  EXPECT_DOUBLE_EQ(floor.areaShareAtFloor, 1.0);
  std::ifstream in(job.report);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["mesh_quality"]["leaves_at_area_floor"], 6u);
  EXPECT_DOUBLE_EQ(report["mesh_quality"]["area_share_at_area_floor"].get<double>(), 1.0);

  job.solver.minArea = 1e-5;
  job.epsilon = 1e6;
  const RefineResult open = runJob(job, {});
  EXPECT_EQ(open.stats.leaves, 6u);
  EXPECT_EQ(open.leavesAtAreaFloor, 0u);
  EXPECT_EQ(open.areaShareAtFloor, 0.0);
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

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Pipeline, TheLightmapPngIsTheExrThroughTheExposureAndCurveItsHeaderNamesAndTheGlbHoldsIt) {
  Scratch s;
  RefineJob job;
  job.scene = "cornell-box";
  job.solver.monteCarlo.rays = 20000;
  pinCheapDisplayPass(job);
  job.lightmap = (s.root / "l.exr").string();
  job.texelSize = 8;           // mm: a 1 000-texel-wide atlas would only be slower
  job.lightmapFloatBits = 32;  // the EXR then holds exactly the floats the PNG was made from
  job.outputs = {(s.root / "l.glb").string(), (s.root / "l.obj").string()};
  const RefineResult r = runJob(job, {});
  ASSERT_TRUE(r.lightmap.has_value());
  const int width = r.lightmap->width, height = r.lightmap->height;

  // The EXR: 32-bit R, G, B, and the display mapping in its header.
  Imf::InputFile exr((s.root / "l.exr").string().c_str());
  const auto* exposureText = exr.header().findTypedAttribute<Imf::StringAttribute>("radmeshExposure");
  const auto* curveText = exr.header().findTypedAttribute<Imf::StringAttribute>("radmeshTonemap");
  const auto* uvText = exr.header().findTypedAttribute<Imf::StringAttribute>("radmeshUvConvention");
  ASSERT_TRUE(exposureText && curveText && uvText);
  EXPECT_NE(uvText->value().find("top-left"), std::string::npos) << uvText->value();
  const std::optional<ToneCurve> curve = toneCurveFromName(curveText->value());
  ASSERT_TRUE(curve.has_value()) << curveText->value();
  const DisplayMapping display{std::stod(exposureText->value()), *curve};
  EXPECT_EQ(display.exposure, r.exposure) << "%.17g round-trips the exposure";
  std::vector<float> texels(3 * static_cast<std::size_t>(width) * height);
  Imf::FrameBuffer frame;
  for (int c = 0; c < 3; ++c)
    frame.insert(c == 0   ? "R"
                 : c == 1 ? "G"
                          : "B",
                 Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(texels.data() + c), 3 * sizeof(float),
                            3 * sizeof(float) * static_cast<std::size_t>(width)));
  exr.setFrameBuffer(frame);
  exr.readPixels(0, height - 1);

  // The PNG, decoded by libpng: same size, and every texel is exactly the EXR's through the
  // mapping (the same floats, the same function: no tolerance).
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, (s.root / "l.png").string().c_str())) << png.message;
  png.format = PNG_FORMAT_RGB;
  ASSERT_EQ(static_cast<int>(png.width), width);
  ASSERT_EQ(static_cast<int>(png.height), height);
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr)) << png.message;
  ASSERT_EQ(pixels.size(), texels.size());
  std::size_t lit = 0;
  for (std::size_t t = 0; t < texels.size(); t += 3) {
    const auto expected = display.toSrgb8(Rgb(texels[t], texels[t + 1], texels[t + 2]));
    for (int c = 0; c < 3; ++c) ASSERT_EQ(pixels[t + c], expected[c]) << "texel " << t / 3 << " channel " << c;
    lit += expected[0] > 0;
  }
  EXPECT_GT(lit, texels.size() / 6) << "most of the atlas is charts, and lit";

  // The glb embeds exactly that PNG as the unlit material's base colour, on TEXCOORD_1, and has
  // no COLOR_0 (glTF would multiply the texture by it).
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (s.root / "l.glb").string())) << err;
  ASSERT_EQ(model.images.size(), 1u);
  const tinygltf::Image& image = model.images[0];
  EXPECT_EQ(image.mimeType, "image/png");
  ASSERT_GE(image.bufferView, 0);
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(image.bufferView));
  const std::vector<unsigned char>& bin = model.buffers.at(static_cast<std::size_t>(view.buffer)).data;
  const std::string embedded(bin.begin() + static_cast<std::ptrdiff_t>(view.byteOffset),
                             bin.begin() + static_cast<std::ptrdiff_t>(view.byteOffset + view.byteLength));
  EXPECT_EQ(embedded, fileBytes(s.root / "l.png"));
  ASSERT_EQ(model.textures.size(), 1u);
  EXPECT_EQ(model.textures[0].source, 0);
  const tinygltf::Material& material = model.materials.at(0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.index, 0);
  EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.texCoord, 1);
  EXPECT_EQ(material.extensions.count("KHR_materials_unlit"), 1u);
  const auto& attributes = model.meshes.at(0).primitives.at(0).attributes;
  EXPECT_EQ(attributes.count("TEXCOORD_1"), 1u);
  EXPECT_EQ(attributes.count("COLOR_0"), 0u);

  // The OBJ's material names the PNG too (OBJ viewers cannot read EXR).
  EXPECT_NE(fileBytes(s.root / "l.mtl").find("\nmap_Kd l.png\n"), std::string::npos);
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

TEST(Pipeline, SimplifyOnTheCornellBoxKeepsBoundariesAndColoursAndWritesWhatItMeasures) {
  // The default solver settings at a test-sized ray count, and the display refinement on a
  // cheap gather (the mesh's shape is the default's: T-vertices, display splits; its colours
  // are noisier, which the simplification's checks below do not depend on). With the default
  // gather this test took 108 s under the sanitizers.
  RefineJob job;
  job.scene = "cornell-box";
  job.solver.monteCarlo.rays = 20000;
  pinCheapDisplayPass(job);
  const RefineResult plain = runJob(job, {}, {.keepPolygons = true});
  ASSERT_TRUE(plain.polygons.has_value());
  const ExportMesh triangles = triangulated(*plain.polygons);
  SimplifyOptions options;
  options.tolerance = 2;
  options.display = DisplayMapping{plain.exposure, job.tonemap};
  SimplifyStats stats;
  const SimplifiedMesh s = simplified(triangles, options, &stats);
  EXPECT_LT(s.mesh.faceCount(), triangles.faceCount());

  // Every surface-boundary vertex (on an edge of one triangle) is kept.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t f = 0; f < triangles.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles.faceVertices[3 * f + k], b = triangles.faceVertices[3 * f + (k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  const std::set<std::uint32_t> kept(s.sourceVertex.begin(), s.sourceVertex.end());
  std::size_t boundary = 0;
  for (const auto& [edge, count] : uses) {
    if (count != 1) continue;
    ++boundary;
    EXPECT_TRUE(kept.count(edge.first) && kept.count(edge.second)) << "boundary edge " << edge.first << "-" << edge.second;
  }
  ASSERT_GT(boundary, 0u);

  // The colour shown at every removed vertex's position, interpolated on the simplified mesh
  // (its surface's triangle holding it; linear display values interpolated as a GPU does), is within the tolerance of the
  // vertex's own. Both Gouraud fields are piecewise linear and agree at the kept vertices, so the removed ones are where the
  // original holds what the simplified mesh may have lost. 1e-9 levels: barycentric rounding.
  std::vector<std::uint32_t> surfaceOf(triangles.positions.size());
  for (std::size_t f = 0; f < triangles.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) surfaceOf[triangles.faceVertices[3 * f + k]] = s.inputTriangleSurface[f];
  std::size_t removed = 0;
  for (std::uint32_t v = 0; v < triangles.positions.size(); ++v) {
    if (kept.count(v)) continue;
    ++removed;
    const Vec3& p = triangles.positions[v];
    double best = -1e300;
    std::array<double, 3> shown{};
    for (std::size_t f = 0; f < s.mesh.faceCount(); ++f) {
      if (s.triangleSurface[f] != surfaceOf[v]) continue;
      const std::uint32_t* c = s.mesh.faceVertices.data() + 3 * f;
      const Vec3 &a = s.mesh.positions[c[0]], &b = s.mesh.positions[c[1]], &d = s.mesh.positions[c[2]];
      const Vec3 n = (b - a).cross(d - a);
      const double w[3] = {(b - p).cross(d - p).dot(n) / n.squaredNorm(), (d - p).cross(a - p).dot(n) / n.squaredNorm(),
                           (a - p).cross(b - p).dot(n) / n.squaredNorm()};
      if (std::min({w[0], w[1], w[2]}) <= best) continue;
      best = std::min({w[0], w[1], w[2]});
      std::array<double, 3> linear{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const auto corner = options.display.toLinear(s.mesh.vertexRadiosity[c[k]]);
        for (int ch = 0; ch < 3; ++ch) linear[ch] += w[k] * corner[ch];
      }
      for (int ch = 0; ch < 3; ++ch) shown[ch] = 255 * linear[ch];
    }
    ASSERT_GT(best, -1e-9) << "removed vertex " << v << " outside its surface's triangles";
    const auto own = options.display.toLinear(triangles.vertexRadiosity[v]);
    for (int ch = 0; ch < 3; ++ch) EXPECT_LE(std::abs(shown[ch] - 255 * own[ch]), options.tolerance + 1e-9) << "vertex " << v;
  }
  EXPECT_EQ(removed, triangles.positions.size() - s.mesh.positions.size());

  // The run with simplify writes exactly these triangles (the same solve: same seed) and the
  // report says how many, before and after, at which tolerance.
  Scratch dir;
  job.simplify = 2;
  job.outputs = {(dir.root / "s.ply").string()};
  job.report = (dir.root / "r.json").string();
  const RefineResult r = runJob(job, {});
  ASSERT_TRUE(r.simplify.has_value());
  EXPECT_EQ(r.facesWritten, s.mesh.faceCount());
  EXPECT_EQ(r.simplify->stats.trianglesBefore, triangles.faceCount());
  EXPECT_EQ(r.simplify->stats.trianglesAfter, s.mesh.faceCount());
  const auto report = nlohmann::json::parse(fileBytes(dir.root / "r.json"));
  EXPECT_EQ(report["simplify"]["triangles_before"], triangles.faceCount());
  EXPECT_EQ(report["simplify"]["triangles_after"], s.mesh.faceCount());
  EXPECT_EQ(report["simplify"]["tolerance_display_levels"], 2.0);
  EXPECT_EQ(report["settings"]["simplify"], 2.0);

  // A lightmap is cut from the leaves, not from these triangles: refused before any work.
  job.lightmap = (dir.root / "l.exr").string();
  EXPECT_EQ(refusedSetting(job), "simplify");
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
  EXPECT_EQ(refusedSetting(job), "samples");
  job = smallJob();
  job.outputs = {"never-written.ply"};
  job.texelSize = 0.5;  // without a lightmap
  EXPECT_EQ(refusedSetting(job), "texel_size");
  job.texelSize = 0;
  job.lightmapFloatBits = 32;  // without a lightmap: it would do nothing
  EXPECT_EQ(refusedSetting(job), "lightmap_float");
  job.lightmapFloatBits = 16;
  job.outputs = {"mesh.stl"};
  EXPECT_THROW(checkJob(job), UsageError);
  EXPECT_FALSE(fs::exists("never-written.ply"));
}

}  // namespace
}  // namespace radmesh::app
