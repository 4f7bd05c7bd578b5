// Tests of the vertex fit: least-squares vertex values from radiosity sampled over the faces.
#include "display/vertex_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "eval/error.h"
#include "scene/obj_reader.h"
#include "plain_gather.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

/// parallel_squares with its receiver (patch 0, the unit square y = 0) split twice: 16 leaves,
/// 25 vertices, no T-vertices.
struct SplitReceiver {
  Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh{scene};
  SplitReceiver() {
    const ElementId first = mesh.split(mesh.topElement(0));
    for (int k = 0; k < 4; ++k) mesh.split(first + k);
  }
  std::vector<ElementId> receiverLeaves() const {
    std::vector<ElementId> out;
    for (ElementId e : mesh.leaves())
      if (mesh.patch(e) == 0) out.push_back(e);
    return out;
  }
  Vec3 vertex(std::size_t v) const {
    const auto& p = mesh.surface().point(mesh.surface().vertex_handle(static_cast<unsigned>(v)));
    return {p[0], p[1], p[2]};
  }
  /// Every vertex's value from a field.
  template <class Field>
  std::vector<GatherSample> atVertices(Field&& b) const {
    std::vector<GatherSample> out(mesh.surface().n_vertices());
    for (std::size_t v = 0; v < out.size(); ++v) out[v].radiosity = Rgb::grey(b(vertex(v)));
    return out;
  }
};

TEST(VertexFit, ALinearFieldIsKeptExactly) {
  // B = 1 + 0.3 x − 0.2 z is in the span of the fans (a parallelogram's centre value, the
  // corners' mean, is then B at its centre), and every sample agrees with it, so the least
  // squares residual is zero at B's own vertex values: the fit must return them, to rounding.
  const SplitReceiver r;
  auto field = [](const Vec3& x) { return 1 + 0.3 * x.x() - 0.2 * x.z(); };
  const std::vector<ElementId> leaves = r.receiverLeaves();
  VertexFitOptions options;
  options.pointsPerFace = 9;
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, leaves, options);
  ASSERT_EQ(points.size(), leaves.size() * 9);
  std::vector<Rgb> values;
  for (const Vec3& p : points) values.push_back(Rgb::grey(field(p)));
  std::vector<GatherSample> v = r.atVertices(field);
  fitVertexValues(r.mesh, leaves, options, points, values, v);
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (r.vertex(k).y() > 0.5) continue;  // the emitter's vertices: on no listed leaf, kept
    EXPECT_NEAR(v[k].radiosity.r, field(r.vertex(k)), 1e-9) << "vertex at " << r.vertex(k).transpose();
  }
}

TEST(VertexFit, FitsAKinkBetterThanThePointValuesAndKeepsTheMean) {
  // B = 0.1 + max(0, x − 0.4) has a kink inside the second column of faces (x in [0.25, 0.5]),
  // where the point values interpolate a straight line under the true field. The fit minimises
  // the sampled squared error, so on a dense grid its error must be below the interpolation's,
  // and the mean of its displayed surface nearer B's mean (0.1 + 0.18 = 0.28) than theirs.
  SplitReceiver r;
  auto field = [](const Vec3& x) { return 0.1 + std::max(0.0, x.x() - 0.4); };
  const std::vector<ElementId> leaves = r.receiverLeaves();
  VertexFitOptions options;
  options.pointsPerFace = 16;
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, leaves, options);
  std::vector<Rgb> values;
  for (const Vec3& p : points) values.push_back(Rgb::grey(field(p)));
  const std::vector<GatherSample> pointValues = r.atVertices(field);
  std::vector<GatherSample> fitted = pointValues;
  fitVertexValues(r.mesh, leaves, options, points, values, fitted);

  auto displayedError = [&](const std::vector<GatherSample>& v, double& mean) {
    std::vector<Rgb> b;
    for (const GatherSample& s : v) b.push_back(s.radiosity);
    r.mesh.storeRadiosity(std::vector<Rgb>(r.mesh.elementCount(), Rgb::grey(0.28)));
    const ExportMesh exported = r.mesh.toExportMesh(b);
    double squares = 0, sum = 0;
    constexpr int n = 100;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 x((i + 0.5) / n, 0, (j + 0.5) / n);
        const ElementId leaf = r.mesh.leafContaining(r.mesh.topElement(0), x);
        const double g = gouraudRadiosity(r.mesh, exported, leaf, x).r;
        squares += (g - field(x)) * (g - field(x));
        sum += g;
      }
    mean = sum / (n * n);
    return std::sqrt(squares / (n * n));
  };
  double fittedMean = 0, pointMean = 0;
  const double fittedError = displayedError(fitted, fittedMean);
  const double pointError = displayedError(pointValues, pointMean);
  EXPECT_LT(fittedError, pointError);
  // The exact mean of B over the square: 0.1 + ∫_0.4^1 (x − 0.4) dx = 0.1 + 0.18.
  EXPECT_LT(std::abs(fittedMean - 0.28), std::abs(pointMean - 0.28));
}

/// parallel_squares with its receiver split once and its first child twice more (a 4 × 4
/// grid): the two unsplit children beside that grid carry its vertices along the shared sides
/// as T-vertices.
struct TVertexReceiver {
  Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh{scene};
  std::vector<ElementId> leaves;
  TVertexReceiver() {
    const ElementId first = mesh.split(mesh.topElement(0));
    const ElementId second = mesh.split(first);
    for (int k = 0; k < 4; ++k) mesh.split(second + k);
    for (ElementId e : mesh.leaves())
      if (mesh.patch(e) == 0) leaves.push_back(e);
  }
  Vec3 vertex(std::size_t v) const {
    const auto& p = mesh.surface().point(mesh.surface().vertex_handle(static_cast<unsigned>(v)));
    return {p[0], p[1], p[2]};
  }
};

TEST(VertexFit, ALinearFieldIsKeptExactlyOnFacesWithTVertices) {
  // The display's fan centre carries the least-squares plane through a face's corners, which
  // reproduces a linear field whatever T-vertices the face has; the fit uses the same centre
  // weights, so B = 1 + 0.3 x − 0.2 z is in the span and every sample agrees with it: the fit
  // must return B's own vertex values, to rounding. (With the corners' mean as the centre, the
  // T-vertex faces' centres leave the plane and the fit bends to compensate.)
  TVertexReceiver r;
  std::size_t mostCorners = 0;
  for (ElementId e : r.leaves) mostCorners = std::max<std::size_t>(mostCorners, r.mesh.surface().valence(r.mesh.face(e)));
  ASSERT_GE(mostCorners, 5u);
  auto field = [](const Vec3& x) { return 1 + 0.3 * x.x() - 0.2 * x.z(); };
  VertexFitOptions options;
  options.pointsPerFace = 4;  // the fit the test was written for (the default is 16)
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, r.leaves, options);
  std::vector<Rgb> values;
  for (const Vec3& p : points) values.push_back(Rgb::grey(field(p)));
  std::vector<GatherSample> v(r.mesh.surface().n_vertices());
  for (std::size_t k = 0; k < v.size(); ++k) v[k].radiosity = Rgb::grey(field(r.vertex(k)));  // the corners' samples
  fitVertexValues(r.mesh, r.leaves, options, points, values, v);
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (r.vertex(k).y() > 0.5) continue;  // the emitter's vertices: on no listed leaf, kept
    EXPECT_NEAR(v[k].radiosity.r, field(r.vertex(k)), 1e-9) << "vertex at " << r.vertex(k).transpose();
  }
}

TEST(VertexFit, TheDisplayedSurfaceKeepsTheSamplesMeanOnFacesWithTVertices) {
  // At the least-squares optimum the residual is orthogonal to every basis function, so to their
  // sum, 1: Σ_samples w (G(x_s) − B_s) = 0, with G the surface the fit assumes. Evaluated with
  // the surface the display shows (toExportMesh, gouraudRadiosity), this holds only if the two
  // are the same surface. B = 0.5 + 0.4 x² z is curved, mildly enough that no fan centre
  // reaches PolygonFan's clamp. Rounding: conjugate gradients to a relative residual of 1e-10.
  TVertexReceiver r;
  auto field = [](const Vec3& x) { return 0.5 + 0.4 * x.x() * x.x() * x.z(); };
  VertexFitOptions options;
  options.pointsPerFace = 4;  // the fit the test was written for (the default is 16)
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, r.leaves, options);
  std::vector<Rgb> values;
  for (const Vec3& p : points) values.push_back(Rgb::grey(field(p)));
  std::vector<GatherSample> gathered(r.mesh.surface().n_vertices());
  for (std::size_t k = 0; k < gathered.size(); ++k) gathered[k].radiosity = Rgb::grey(field(r.vertex(k)));
  std::vector<GatherSample> fitted = gathered;
  fitVertexValues(r.mesh, r.leaves, options, points, values, fitted);
  std::vector<Rgb> b;
  for (const GatherSample& g : fitted) b.push_back(g.radiosity);
  const ExportMesh exported = r.mesh.toExportMesh(b);
  double residual = 0, total = 0;
  const auto count = static_cast<std::size_t>(options.pointsPerFace);
  for (std::size_t i = 0; i < r.leaves.size(); ++i) {
    const ElementId e = r.leaves[i];
    const double w = r.mesh.area(e) / static_cast<double>(count + r.mesh.surface().valence(r.mesh.face(e)));
    for (std::size_t k = 0; k < count; ++k) {
      const Vec3& x = points[i * count + k];
      residual += w * (gouraudRadiosity(r.mesh, exported, e, x).r - values[i * count + k].r);
      total += w * values[i * count + k].r;
    }
    for (auto vh : r.mesh.surface().fv_range(r.mesh.face(e))) {
      const auto v = static_cast<std::size_t>(vh.idx());
      // The corners' own samples, at their weight in the objective.
      residual += kFitCornerWeight * w * (fitted[v].radiosity.r - gathered[v].radiosity.r);
      total += kFitCornerWeight * w * gathered[v].radiosity.r;
    }
  }
  EXPECT_NEAR(residual / total, 0.0, 1e-8);
}

TEST(VertexFit, AFaceWithManyTVerticesKeepsAConstantField) {
  // The receiver split once, then its first child five levels more: the unsplit children beside
  // it carry 31 T-vertices along that edge (35 corners). A constant field is in the span of any
  // fan, and every sample agrees with it, so the fit must return it at every vertex.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const ElementId first = mesh.split(mesh.topElement(0));
  std::vector<ElementId> level{first};
  for (int depth = 0; depth < 5; ++depth) {
    std::vector<ElementId> next;
    for (ElementId e : level) {
      const ElementId c = mesh.split(e);
      for (int k = 0; k < 4; ++k) next.push_back(c + k);
    }
    level = next;
  }
  std::size_t mostCorners = 0;
  for (ElementId e : mesh.leaves()) mostCorners = std::max<std::size_t>(mostCorners, mesh.surface().valence(mesh.face(e)));
  ASSERT_GT(mostCorners, 32u);
  std::vector<ElementId> leaves;
  for (ElementId e : mesh.leaves())
    if (mesh.patch(e) == 0) leaves.push_back(e);
  VertexFitOptions options;
  options.pointsPerFace = 4;  // the fit the test was written for (the default is 16)
  const std::vector<Vec3> points = vertexFitPoints(mesh, leaves, options);
  const std::vector<Rgb> values(points.size(), Rgb::grey(0.7));
  std::vector<GatherSample> v(mesh.surface().n_vertices());
  for (GatherSample& g : v) g.radiosity = Rgb::grey(0.7);
  fitVertexValues(mesh, leaves, options, points, values, v);
  for (const GatherSample& g : v) EXPECT_NEAR(g.radiosity.r, 0.7, 1e-9);
}

TEST(VertexFit, AVertexSampleFarFromItsFacesFitWeighsLessThanItsNoiseWouldAllow) {
  // A closed gap's face: its interior reads 0 (every fit point), the vertices on its mouth, the
  // edge x = 0, read 1 (they see half the room). With a vertex noise of σ = 1 that sample is
  // within 3σ of any fit, so the fit is plain least squares (run A). Noise-free (run B) it is an
  // outlier: its weight is scaled by trust = (0.1 · fit) / |1 − fit|, fit being A's value there
  // (the first solve is A's), and B minimises Q(v) = Σ_points w G_v(x)² + Σ_corner uses c·trust
  // (v − b)² with c = kFitCornerWeight · w. So Q(v_B) ≤ Q(0) = Σ_uses c·trust: the displayed
  // surface's mean square over the N points is at most kFitCornerWeight · Σ_uses trust / N.
  // A must exceed that bound (it does, 9×), or the test could not tell the two apart.
  SplitReceiver r;
  const std::vector<ElementId> leaves = r.receiverLeaves();
  VertexFitOptions options;  // 16 points per face, the default
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, leaves, options);
  const std::vector<Rgb> values(points.size(), Rgb::grey(0));
  const std::vector<GatherSample> gathered = r.atVertices([](const Vec3& x) { return x.x() < 1e-9 ? 1.0 : 0.0; });
  auto fitted = [&](double variance) {
    std::vector<GatherSample> v = gathered;
    for (GatherSample& g : v) g.luminanceVariance = variance;
    fitVertexValues(r.mesh, leaves, options, points, values, v);
    return v;
  };
  auto meanSquare = [&](const std::vector<GatherSample>& v) {
    std::vector<Rgb> b;
    for (const GatherSample& g : v) b.push_back(g.radiosity);
    r.mesh.storeRadiosity(std::vector<Rgb>(r.mesh.elementCount(), Rgb::grey(0)));
    const ExportMesh exported = r.mesh.toExportMesh(b);
    double sum = 0;
    for (std::size_t i = 0; i < leaves.size(); ++i)
      for (std::size_t k = 0; k < static_cast<std::size_t>(options.pointsPerFace); ++k) {
        const double g = gouraudRadiosity(r.mesh, exported, leaves[i], points[i * options.pointsPerFace + k]).r;
        sum += g * g;
      }
    return sum / static_cast<double>(points.size());
  };
  const std::vector<GatherSample> plain = fitted(1.0), robust = fitted(0.0);
  double bound = 0;  // kFitCornerWeight · Σ_uses trust / N
  for (ElementId e : leaves)
    for (auto vh : r.mesh.surface().fv_range(r.mesh.face(e))) {
      const auto v = static_cast<std::size_t>(vh.idx());
      if (!(gathered[v].radiosity.r > 0)) continue;
      const double fit = plain[v].radiosity.r;
      ASSERT_GT(1 - fit, 0.1 * fit);  // an outlier in run B
      bound += kFitCornerWeight * (0.1 * fit) / (1 - fit);
    }
  bound /= static_cast<double>(points.size());
  EXPECT_LE(meanSquare(robust), bound * (1 + 1e-6));  // 1e-6: the conjugate gradients' residual
  EXPECT_GT(meanSquare(plain), bound);
}

TEST(VertexFit, RefusesMismatchedInputs) {
  SplitReceiver r;
  const std::vector<ElementId> leaves = r.receiverLeaves();
  VertexFitOptions options;
  options.pointsPerFace = 4;  // the fit the test was written for (the default is 16)
  const std::vector<Vec3> points = vertexFitPoints(r.mesh, leaves, options);
  std::vector<Rgb> values(points.size());
  std::vector<GatherSample> v(r.mesh.surface().n_vertices());
  EXPECT_THROW(fitVertexValues(r.mesh, leaves, options, points, std::span(values).first(3), v), std::invalid_argument);
  EXPECT_THROW(fitVertexValues(r.mesh, leaves, options, points, values, std::span(v).first(3)), std::invalid_argument);
}

TEST(VertexFit, SameSeedSameValuesWhateverTheThreads) {
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  const ElementId first = mesh.split(mesh.topElement(0));
  for (int k = 0; k < 4; ++k) mesh.split(first + k);
  std::vector<Rgb> b(mesh.elementCount());
  for (ElementId e = 0; e < mesh.elementCount(); ++e) b[e] = mesh.material(e).emission;
  mesh.storeRadiosity(b);
  const Visibility visibility(scene);
  VertexGatherOptions one = test::plainGather(), two = test::plainGather();
  one.fitPointsPerFace = two.fitPointsPerFace = 4;
  one.threads = 1;
  two.threads = 2;
  const std::vector<Rgb> a = gatherVertexRadiosity(mesh, visibility, one);
  EXPECT_EQ(a, gatherVertexRadiosity(mesh, visibility, two));
  VertexGatherOptions plain = one;
  plain.fitPointsPerFace = 0;
  EXPECT_NE(a, gatherVertexRadiosity(mesh, visibility, plain));  // the fit changed something
}

}  // namespace
}  // namespace radmesh
