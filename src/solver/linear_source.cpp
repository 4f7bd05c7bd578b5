// Least-squares radiosity gradients over the leaves' vertex neighbourhoods, limited; the sampler of their density.
#include "solver/linear_source.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace radmesh {

namespace {

/// At most this many distinct neighbours are used (a leaf with T-vertices on every side of a
/// refined region has about 12; the rest add little to the fit).
constexpr int kMaxNeighbours = 32;

double channel(const Rgb& b, int c) { return c == 0 ? b.r : c == 1 ? b.g : b.b; }

/// Whether neighbour m continues leaf e's surface: the same plane (normals equal, centroid
/// offset in the plane) and the same material.
bool sameSurface(const RadiosityMesh& mesh, ElementId e, ElementId m) {
  if (&mesh.material(e) != &mesh.material(m)) return false;
  const Vec3& n = mesh.normal(e);
  if (n.dot(mesh.normal(m)) < 1.0 - 1e-9) return false;
  const Vec3 offset = mesh.centroid(m) - mesh.centroid(e);
  // Centroids are stored in float: allow their rounding (about 1e-7 of the coordinates).
  return std::abs(offset.dot(n)) <= 1e-5 * offset.norm();
}

RadiosityGradient gradientOf(const RadiosityMesh& mesh, ElementId e, std::span<const Rgb> radiosity, SlopeLimit slopeLimit) {
  const SurfaceMesh& surface = mesh.surface();
  std::array<ElementId, kMaxNeighbours> neighbours;
  int count = 0;
  for (const auto v : surface.fv_range(mesh.face(e))) {
    for (const auto f : surface.vf_range(v)) {
      const ElementId m = mesh.elementOfFace(f);
      if (m == e || count == kMaxNeighbours) continue;
      if (std::find(neighbours.begin(), neighbours.begin() + count, m) != neighbours.begin() + count) continue;
      if (sameSurface(mesh, e, m)) neighbours[count++] = m;
    }
  }
  RadiosityGradient gradient;
  if (count < 2) return gradient;

  // Least squares in the leaf's plane, each neighbour weighted by 1/distance² (near ones
  // describe the slope at this leaf best).
  const Vec3& n = mesh.normal(e);
  const Vec3 t1 = n.unitOrthogonal();
  const Vec3 t2 = n.cross(t1);
  const Vec3 c = mesh.centroid(e);
  const Rgb& mean = radiosity[e];
  double m11 = 0, m12 = 0, m22 = 0;
  std::array<Vec2, 3> rhs{Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  std::array<double, 3> lowest{}, highest{};  // over the leaf and its neighbours
  for (int k = 0; k < 3; ++k) lowest[k] = highest[k] = channel(mean, k);
  for (int i = 0; i < count; ++i) {
    const Vec3 offset = mesh.centroid(neighbours[i]) - c;
    const Vec2 d(offset.dot(t1), offset.dot(t2));
    const double w = 1.0 / d.squaredNorm();
    m11 += w * d.x() * d.x();
    m12 += w * d.x() * d.y();
    m22 += w * d.y() * d.y();
    for (int k = 0; k < 3; ++k) {
      const double value = channel(radiosity[neighbours[i]], k);
      rhs[k] += w * (value - channel(mean, k)) * d;
      lowest[k] = std::min(lowest[k], value);
      highest[k] = std::max(highest[k], value);
    }
  }
  // The weights make M dimensionless; neighbours along one line only leave it singular.
  const double det = m11 * m22 - m12 * m12;
  if (!(det > 1e-6 * (m11 + m22) * (m11 + m22))) return gradient;

  const int corners = mesh.cornerCount(e);
  for (int k = 0; k < 3; ++k) {
    const Vec2 g((m22 * rhs[k].x() - m12 * rhs[k].y()) / det, (m11 * rhs[k].y() - m12 * rhs[k].x()) / det);
    Vec3 slope = g.x() * t1 + g.y() * t2;
    // The largest fraction of the slope that keeps every corner (and so the whole convex hull
    // of the leaf) at or above 0, or with WithinNeighbours within [lowest, highest]. The
    // source uses NonNegative: a flux limiter flattens a leaf at a surface's edge wherever
    // the light rises or falls towards it (it is the extreme of its neighbours), such as the
    // floor's leaves along a block's base, which are the ones whose slope a dark face beside
    // them sees. Measured on the Cornell box (8e5 rays, seeds 1-6, in the commit that made
    // this), the worst block face came out 3.2 % bright with NonNegative sources against
    // 4.7 % with the limiter (6.1 % with constant leaves).
    const double b = channel(mean, k);
    const double floor = slopeLimit == SlopeLimit::WithinNeighbours ? lowest[k] : 0.0;
    const double ceiling = slopeLimit == SlopeLimit::WithinNeighbours ? highest[k] : std::numeric_limits<double>::infinity();
    double limit = 1.0;
    for (int j = 0; j < corners; ++j) {
      const double delta = slope.dot(mesh.corner(e, j) - c);
      if (delta < 0)
        limit = std::min(limit, (b - floor) / -delta);
      else if (delta > 0)
        limit = std::min(limit, (ceiling - b) / delta);
    }
    gradient.channel[k] = slope * std::max(limit, 0.0);
  }
  return gradient;
}

/// Beta(2, 2), the density 6t(1 − t): the median of three uniforms.
double beta22(double a, double b, double c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); }

/// A point of triangle (p0, p1, p2) with density ∝ the linear function of corner values s[0..2]
/// (not all zero): corner i by `pick`, λ_i = `lambda` (Beta(2, 2)), the rest at `along` on the
/// opposite side.
Vec3 sampleLinearTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, double s0, double s1, double s2, double pick,
                          double lambda, double along) {
  const double target = pick * (s0 + s1 + s2);
  const Vec3 *a = &p0, *b = &p1, *c = &p2;
  if (target >= s0 + s1) {
    a = &p2, b = &p0, c = &p1;
  } else if (target >= s0) {
    a = &p1, b = &p2, c = &p0;
  }
  return *a * lambda + (*b + (*c - *b) * along) * (1.0 - lambda);
}

LinearDensity densityOf(const RadiosityMesh& mesh, ElementId e, const RadiosityGradient& gradient, const Rgb& mean) {
  LinearDensity d;
  const Vec3 c = mesh.centroid(e);
  const int n = mesh.cornerCount(e);
  for (int k = 0; k < n; ++k)
    d.corner[k] = std::max(0.0, gradient.at(mean, mesh.corner(e, k) - c).sum());  // >= 0 already; rounding aside
  if (n == 4) {
    // A quad as triangles (0, 1, 2) and (0, 2, 3), as samplePoint splits it: each's ∫s is its
    // area times the mean of its corner values.
    const double f = mesh.firstTriangleFraction(e);
    const double w1 = f * (d.corner[0] + d.corner[1] + d.corner[2]), w2 = (1 - f) * (d.corner[0] + d.corner[2] + d.corner[3]);
    d.firstTriangle = w1 + w2 > 0 ? w1 / (w1 + w2) : 1.0;
  }
  return d;
}

}  // namespace

Vec3 sampleLinearDensity(const RadiosityMesh& mesh, ElementId e, const LinearDensity& density,
                         const std::array<double, 6>& u) {
  const std::array<double, 4>& s = density.corner;
  const double lambda = beta22(u[2], u[3], u[4]);
  if (mesh.cornerCount(e) == 4 && u[0] >= density.firstTriangle) {
    if (!(s[0] + s[2] + s[3] > 0)) return mesh.samplePoint(e, u[0], u[5]);
    return sampleLinearTriangle(mesh.corner(e, 0), mesh.corner(e, 2), mesh.corner(e, 3), s[0], s[2], s[3], u[1], lambda, u[5]);
  }
  if (!(s[0] + s[1] + s[2] > 0)) return mesh.samplePoint(e, u[0], u[5]);
  return sampleLinearTriangle(mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2), s[0], s[1], s[2], u[1], lambda, u[5]);
}

std::vector<LinearDensity> linearDensities(const RadiosityMesh& mesh, std::span<const ElementId> leaves,
                                           std::span<const RadiosityGradient> gradients, std::span<const Rgb> radiosity) {
  std::vector<LinearDensity> densities(leaves.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 256), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i)
      if (!gradients[i].flat()) densities[i] = densityOf(mesh, leaves[i], gradients[i], radiosity[leaves[i]]);
  });
  return densities;
}

std::vector<RadiosityGradient> radiosityGradients(const RadiosityMesh& mesh, std::span<const ElementId> leaves,
                                                  std::span<const Rgb> radiosity, SlopeLimit limit) {
  std::vector<RadiosityGradient> gradients(leaves.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 256), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) gradients[i] = gradientOf(mesh, leaves[i], radiosity, limit);
  });
  return gradients;
}

}  // namespace radmesh
