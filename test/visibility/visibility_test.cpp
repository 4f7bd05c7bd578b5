// Tests for Visibility: closest hits, self-hit avoidance, watertightness and shadow rays on
// hand-built scenes whose answers are known in closed form.
#include "visibility/visibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/random.h"

namespace radmesh {
namespace {

// Float32 unit roundoff: Embree's arithmetic precision, used to derive tolerances.
constexpr double kFloatU = 0x1.0p-24;

// Builds scenes by hand, computing each patch's normal and area from its corners.
struct SceneBuilder {
  Scene scene;

  SceneBuilder() {
    scene.name = "hand-built";
    scene.materials.push_back(Material{"white", Rgb::grey(0.5), Rgb()});
  }
  std::uint32_t vertex(const Vec3& x) {
    scene.positions.push_back(x);
    return static_cast<std::uint32_t>(scene.positions.size() - 1);
  }
  // Quad over existing vertices, counter-clockwise seen from the lit side.
  std::uint32_t quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const auto& x = scene.positions;
    const Vec3 cross = (x[c] - x[a]).cross(x[d] - x[b]);  // diagonals' cross = 2 × area × n
    Patch p;
    p.corners = {a, b, c, d};
    p.cornerCount = 4;
    p.normal = cross.normalized();
    p.area = 0.5 * cross.norm();
    scene.patches.push_back(p);
    return static_cast<std::uint32_t>(scene.patches.size() - 1);
  }
  std::uint32_t quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return quad(vertex(a), vertex(b), vertex(c), vertex(d));
  }
  std::uint32_t triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 cross = (b - a).cross(c - a);
    Patch p;
    p.corners = {vertex(a), vertex(b), vertex(c), 0};
    p.cornerCount = 3;
    p.normal = cross.normalized();
    p.area = 0.5 * cross.norm();
    scene.patches.push_back(p);
    return static_cast<std::uint32_t>(scene.patches.size() - 1);
  }
  // Quad with the given corner cycle, wound so its normal points along `towards`.
  std::uint32_t orientedQuad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& towards) {
    if ((c - a).cross(d - b).dot(towards) >= 0) return quad(a, b, c, d);
    return quad(a, d, c, b);
  }
  // Axis-aligned box [lo, hi]; faces point inward (a room) or outward (a block). Faces share
  // no vertices (each has its own four coincident corners), as the OBJ reader does at creases.
  void box(const Vec3& lo, const Vec3& hi, bool inward) {
    for (int axis = 0; axis < 3; ++axis) {
      const int j = (axis + 1) % 3, k = (axis + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        Vec3 c[4];
        const double jv[4] = {lo[j], hi[j], hi[j], lo[j]};
        const double kv[4] = {lo[k], lo[k], hi[k], hi[k]};
        for (int q = 0; q < 4; ++q) {
          c[q][axis] = side ? hi[axis] : lo[axis];
          c[q][j] = jv[q];
          c[q][k] = kv[q];
        }
        Vec3 outward = Vec3::Zero();
        outward[axis] = side ? 1.0 : -1.0;
        orientedQuad(c[0], c[1], c[2], c[3], inward ? Vec3(-outward) : outward);
      }
    }
  }
};

// Uniform point on a (planar, convex) patch: a triangle picked by area, then a uniform point in it.
Vec3 randomPointOn(const Scene& s, const Patch& p, RandomStream& rng) {
  Vec3 a = s.corner(p, 0), b = s.corner(p, 1), c = s.corner(p, 2);
  if (p.cornerCount == 4) {
    const Vec3& d = s.corner(p, 3);
    const double first = (b - a).cross(c - a).norm(), second = (c - a).cross(d - a).norm();
    if (rng.uniform() * (first + second) >= first) b = d;  // triangle (a, d, c)
  }
  double u = rng.uniform(), v = rng.uniform();
  if (u + v > 1) u = 1 - u, v = 1 - v;
  return a + u * (b - a) + v * (c - a);
}

Vec3 randomDirection(RandomStream& rng) {
  const double z = 2 * rng.uniform() - 1, phi = 2 * std::numbers::pi * rng.uniform();
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Segments between uniform points on uniformly chosen patches; targetPatch (if given)
// receives the patch each segment ends on.
std::vector<Segment> randomSegments(const Scene& s, std::size_t n, std::uint64_t seed,
                                    std::vector<std::uint32_t>* targetPatch = nullptr) {
  std::vector<Segment> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    RandomStream rng(seed, i);
    const Patch& a = s.patches[rng.nextBits() % s.patches.size()];
    const auto target = static_cast<std::uint32_t>(rng.nextBits() % s.patches.size());
    const Patch& b = s.patches[target];
    out.push_back({randomPointOn(s, a, rng), a.normal, randomPointOn(s, b, rng), b.normal});
    if (targetPatch) targetPatch->push_back(target);
  }
  return out;
}

// Distance between segments [p0,p1] and [q0,q1] (clamped closest points, degenerate-safe).
double segmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) return r.norm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0)
        t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1)
        t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

// Smallest distance from segment [a, b] to any edge of any patch.
double distanceToNearestEdge(const Scene& s, const Vec3& a, const Vec3& b) {
  double best = INFINITY;
  for (const Patch& p : s.patches)
    for (int k = 0; k < p.cornerCount; ++k)
      best = std::min(best, segmentDistance(a, b, s.corner(p, k), s.corner(p, (k + 1) % p.cornerCount)));
  return best;
}

// Two unit squares facing each other across a gap of 1: floor (z = 0, normal +z) and
// ceiling (z = 1, normal −z).
Scene facingSquares() {
  SceneBuilder b;
  b.orientedQuad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, Vec3::UnitZ());
  b.orientedQuad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, -Vec3::UnitZ());
  return b.scene;
}

TEST(Visibility, TriangleCountIsTwoPerQuadOnePerTriangle) {
  SceneBuilder b;
  b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  b.triangle({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  const Visibility vis(b.scene);
  EXPECT_EQ(vis.triangleCount(), 3u);
}

TEST(Visibility, EpsilonIsRelativeToSceneSize) {
  // Unit squares 1 apart: bounding-box diagonal sqrt(3), so ε = 1e-5·sqrt(3).
  const Visibility vis(facingSquares());
  EXPECT_DOUBLE_EQ(vis.epsilon(), 1e-5 * std::sqrt(3.0));
}

TEST(Visibility, ClosestHitFindsFacingPatchAtItsDistance) {
  const Scene s = facingSquares();
  const Visibility vis(s);
  const double eps = vis.epsilon();
  const Vec3 origin(0.3, 0.4, 0);
  for (const Vec3& raw : {Vec3(0, 0, 1), Vec3(0.3, 0.2, 1), Vec3(-0.25, 0.5, 1)}) {
    const Vec3 dir = raw.normalized();
    const SurfaceHit hit = vis.closestHit(origin, Vec3::UnitZ(), dir);
    ASSERT_TRUE(hit.valid());
    EXPECT_EQ(hit.patch, 1u);
    EXPECT_TRUE(hit.frontFacing);
    // Exact answer: the ray meets z = 1 at t = 1/dir.z. The offset ray starts ε higher, which
    // moves the hit sideways by ε·tanθ ≤ ε (tanθ ≤ 0.56 here) and the distance by ≤ ε; float
    // rounding adds a few u at coordinates ≤ 2. Tolerance 2ε covers both with margin.
    const Vec3 expected = origin + dir / dir.z();
    EXPECT_DOUBLE_EQ(hit.point.z(), 1.0);  // projected onto the plane
    EXPECT_NEAR((hit.point - expected).norm(), 0, 2 * eps);
    EXPECT_NEAR(hit.distance, 1 / dir.z(), 2 * eps);
  }
}

TEST(Visibility, EscapingRayIsInvalid) {
  const Visibility vis(facingSquares());
  // Downward from the floor: nothing below.
  EXPECT_FALSE(vis.closestHit({0.5, 0.5, 0}, Vec3::UnitZ(), -Vec3::UnitZ()).valid());
  // Upward but steep enough to pass beside the ceiling (lands at x = 0.5 + 2 > 1).
  EXPECT_FALSE(vis.closestHit({0.5, 0.5, 0}, Vec3::UnitZ(), Vec3(2, 0, 1).normalized()).valid());
  // Empty scene: every ray escapes.
  const Visibility empty(Scene{});
  EXPECT_EQ(empty.triangleCount(), 0u);
  EXPECT_FALSE(empty.closestHit({0, 0, 0}, Vec3::UnitZ(), Vec3::UnitZ()).valid());
}

TEST(Visibility, GrazingRayNeverHitsItsOwnPatch) {
  // A tilted quad away from the origin, so its float vertices do not lie exactly on its
  // double-precision plane: the case the ε offset exists for. It is the only geometry, so
  // any hit at all would be a self-hit.
  SceneBuilder b;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 centre(3.1, -1.7, 2.3);
  auto place = [&](double x, double y) { return Vec3(centre + rot * Vec3(x, y, 0)); };
  b.quad(place(-1, -1), place(1, -1), place(1.2, 0.9), place(-0.8, 1.1));
  const Scene& s = b.scene;
  const Visibility vis(s);
  const Vec3 n = s.patches[0].normal;
  const Vec3 tangent = (s.corner(s.patches[0], 1) - s.corner(s.patches[0], 0)).normalized();
  const Vec3 bitangent = n.cross(tangent);
  int rays = 0;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    RandomStream rng(7, i);
    const Vec3 origin = randomPointOn(s, s.patches[0], rng);
    const double phi = 2 * std::numbers::pi * rng.uniform();
    const Vec3 along = std::cos(phi) * tangent + std::sin(phi) * bitangent;
    // Exactly tangent, and tilted by 1e-7 .. 1e-3 rad to either side.
    for (double tilt : {0.0, 1e-7, -1e-7, 1e-4, -1e-4, 1e-3, -1e-3}) {
      const Vec3 dir = (along + tilt * n).normalized();
      EXPECT_FALSE(vis.closestHit(origin, n, dir).valid()) << "self-hit at ray " << i;
      ++rays;
    }
  }
  // The shadow-ray form: segments between two points on the same patch lie in its plane.
  std::vector<Segment> segs;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    RandomStream rng(8, i);
    segs.push_back({randomPointOn(s, s.patches[0], rng), n, randomPointOn(s, s.patches[0], rng), n});
  }
  std::vector<std::uint8_t> out(segs.size(), 0);
  vis.visible(segs, out);
  EXPECT_EQ(std::count(out.begin(), out.end(), 1), static_cast<long>(segs.size()));
  EXPECT_EQ(rays, 28000);
}

TEST(Visibility, BackFaceFlag) {
  SceneBuilder b;
  b.orientedQuad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, -Vec3::UnitZ());  // faces down
  b.orientedQuad({2, 0, 1}, {3, 0, 1}, {3, 1, 1}, {2, 1, 1}, Vec3::UnitZ());   // faces up
  const Visibility vis(b.scene);
  const SurfaceHit front = vis.closestHit({0.5, 0.5, 0}, Vec3::UnitZ(), Vec3::UnitZ());
  ASSERT_TRUE(front.valid());
  EXPECT_EQ(front.patch, 0u);
  EXPECT_TRUE(front.frontFacing);
  const SurfaceHit back = vis.closestHit({2.5, 0.5, 0}, Vec3::UnitZ(), Vec3::UnitZ());
  ASSERT_TRUE(back.valid());
  EXPECT_EQ(back.patch, 1u);
  EXPECT_FALSE(back.frontFacing);
  // From above, the up-facing quad is seen from its lit side.
  const SurfaceHit above = vis.closestHit({2.5, 0.5, 2}, Vec3::UnitZ(), -Vec3::UnitZ());
  ASSERT_TRUE(above.valid());
  EXPECT_TRUE(above.frontFacing);
}

TEST(Visibility, OccluderBlocksSegmentsThroughItAndNotBeside) {
  // Floor z = 0 and ceiling z = 2 over [0,4]², occluder [1,3]² at z = 1.
  SceneBuilder b;
  b.orientedQuad({0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, Vec3::UnitZ());
  b.orientedQuad({0, 0, 2}, {4, 0, 2}, {4, 4, 2}, {0, 4, 2}, -Vec3::UnitZ());
  b.orientedQuad({1, 1, 1}, {3, 1, 1}, {3, 3, 1}, {1, 3, 1}, -Vec3::UnitZ());
  const Visibility vis(b.scene);
  std::vector<Segment> segs;
  std::vector<std::uint8_t> expected;
  // 37 segments: two full packets and a 5-lane tail, which exercises the valid mask.
  for (std::uint64_t i = 0; i < 37; ++i) {
    RandomStream rng(3, i);
    const Vec3 from(4 * rng.uniform(), 4 * rng.uniform(), 0);
    const Vec3 to(4 * rng.uniform(), 4 * rng.uniform(), 2);
    const Vec3 mid = 0.5 * (from + to);  // where the segment crosses z = 1
    // Keep clear of the occluder's border by far more than ε so the answer is unambiguous.
    const double border = std::min({std::abs(mid.x() - 1), std::abs(mid.x() - 3), std::abs(mid.y() - 1), std::abs(mid.y() - 3)});
    if (border < 1e-3) continue;
    const bool inside = mid.x() > 1 && mid.x() < 3 && mid.y() > 1 && mid.y() < 3;
    segs.push_back({from, Vec3::UnitZ(), to, -Vec3::UnitZ()});
    expected.push_back(inside ? 0 : 1);
  }
  ASSERT_GT(segs.size(), 32u);
  ASSERT_GT(std::count(expected.begin(), expected.end(), 0), 3);
  ASSERT_GT(std::count(expected.begin(), expected.end(), 1), 3);
  std::vector<std::uint8_t> out(segs.size(), 7);
  vis.visible(segs, out);
  for (std::size_t k = 0; k < segs.size(); ++k) EXPECT_EQ(out[k], expected[k]) << "segment " << k;

  // A segment ending ON the occluder is not blocked by it (the end lift keeps it off), and a
  // segment from the occluder's top side to the ceiling is clear.
  const Segment onOccluder{{2, 2, 0}, Vec3::UnitZ(), {2.2, 2.1, 1}, -Vec3::UnitZ()};
  const Segment fromOccluderTop{{2, 2, 1}, -Vec3::UnitZ(), {2.5, 1.5, 2}, -Vec3::UnitZ()};
  const Segment segs2[2] = {onOccluder, fromOccluderTop};
  std::uint8_t out2[2] = {7, 7};
  vis.visible(segs2, out2);
  EXPECT_EQ(out2[0], 1);
  EXPECT_EQ(out2[1], 1);

  std::vector<std::uint8_t> wrongSize(segs.size() + 1);
  EXPECT_THROW(vis.visible(segs, wrongSize), std::invalid_argument);
}

// A floor of 2×2 quads sharing their vertices; rays aimed exactly at vertices, edges and quad
// diagonals must all hit (a watertight test over shared vertices admits no cracks).
void expectFloorIsWatertight(double origin, double size) {
  SceneBuilder b;
  std::uint32_t v[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = b.vertex({origin + size * i, origin + size * j, 0});
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) b.quad(v[i][j], v[i + 1][j], v[i + 1][j + 1], v[i][j + 1]);
  const Visibility vis(b.scene);
  ASSERT_EQ(vis.triangleCount(), 8u);

  std::vector<Vec3> targets;
  const int steps = 256;
  for (int line = 0; line < 3; ++line)
    for (int s = 0; s <= 2 * steps; ++s) {
      const double along = origin + size * s / steps, at = origin + size * line;
      targets.push_back({along, at, 0});  // edges parallel to x (incl. all vertices)
      targets.push_back({at, along, 0});  // edges parallel to y
    }
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int s = 0; s <= steps; ++s) {  // the shared diagonal corner0–corner2 of each quad
        const double f = double(s) / steps;
        targets.push_back({origin + size * (i + f), origin + size * (j + f), 0});
      }

  // Only interior points have a neighbouring triangle on the far side of the edge; rays at
  // the floor's outer border may legitimately slip past it.
  const double lo = origin, hi = origin + 2 * size;
  std::erase_if(targets, [&](const Vec3& t) { return std::min({t.x() - lo, hi - t.x(), t.y() - lo, hi - t.y()}) < 1e-9; });
  ASSERT_GT(targets.size(), 1500u);

  std::vector<Segment> segs;
  int missed = 0;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const Vec3& t = targets[k];
    // Straight up (the axis-aligned worst case) and slightly tilted rays.
    RandomStream rng(11, k);
    const Vec3 tilted(0.3 * (rng.uniform() - 0.5), 0.3 * (rng.uniform() - 0.5), 1);
    for (const Vec3& dir : {Vec3(Vec3::UnitZ()), Vec3(tilted.normalized())}) {
      const Vec3 start = t - dir * (size / dir.z());
      const SurfaceHit hit = vis.closestHit(start, Vec3::UnitZ(), dir);
      if (!hit.valid()) ++missed;
      segs.push_back({start, Vec3::UnitZ(), Vec3(t + dir * (size / dir.z())), -Vec3::UnitZ()});
    }
  }
  EXPECT_EQ(missed, 0) << "of " << 2 * targets.size() << " rays";
  std::vector<std::uint8_t> out(segs.size(), 7);
  vis.visible(segs, out);
  EXPECT_EQ(std::count(out.begin(), out.end(), 1), 0) << "of " << segs.size() << " segments";
}

TEST(Visibility, SharedEdgesDoNotLeak) {
  expectFloorIsWatertight(0.0, 1.0);  // exactly representable coordinates
  expectFloorIsWatertight(0.1, 0.7);  // coordinates that round when converted to float
}

TEST(Visibility, ClosedCubeHasNoLeaks) {
  SceneBuilder b;
  b.box({-1, -1, -1}, {1, 1, 1}, /*inward=*/true);
  const Scene& s = b.scene;
  const Visibility vis(s);
  // Hit points lie on the cube's surface up to float rounding (u at coordinate 1) plus the
  // plane projection, which is exact in the face's normal direction: 1e-6 is ~16 u.
  const double tol = 1e-6;
  int missed = 0, backFacing = 0, offSurface = 0, total = 0;
  auto shoot = [&](const Vec3& origin, const Vec3& dir) {
    ++total;
    const SurfaceHit hit = vis.closestHit(origin, dir, dir);  // origin not on a surface
    if (!hit.valid()) {
      ++missed;
      return;
    }
    if (!hit.frontFacing) ++backFacing;
    if (std::abs(hit.point.cwiseAbs().maxCoeff() - 1) > tol) ++offSurface;
  };
  const Vec3 corners[8] = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, 1}};
  for (std::uint64_t i = 0; i < 4000; ++i) {
    RandomStream rng(5, i);
    const Vec3 origin(1.998 * rng.uniform() - 0.999, 1.998 * rng.uniform() - 0.999, 1.998 * rng.uniform() - 0.999);
    shoot(origin, randomDirection(rng));
    // Aimed exactly at a corner and at a point on an edge: the seams between faces that share
    // coincident but not identical vertices.
    shoot(origin, (corners[i % 8] - origin).normalized());
    Vec3 edgePoint = corners[i % 8];
    edgePoint[i % 3] = 2 * rng.uniform() - 1;
    shoot(origin, (edgePoint - origin).normalized());
  }
  EXPECT_EQ(total, 12000);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(backFacing, 0);
  EXPECT_EQ(offSurface, 0);
}

TEST(Visibility, RayTowardPointOnSamePatchStaysInside) {
  // Directions between two points of one face are tangent only up to rounding (d·n ≈ ±1e-16);
  // a ray lifted to the wrong side would leave the room. A rotated box makes every face
  // oblique, so the rounding happens.
  SceneBuilder b;
  b.box({0.1, -0.3, 0.05}, {0.7, 1.9, 2.2}, /*inward=*/true);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.9, Vec3(2, -1, 3).normalized()).toRotationMatrix();
  for (Vec3& x : b.scene.positions) x = rot * x;
  for (Patch& p : b.scene.patches) p.normal = rot * p.normal;
  const Scene& s = b.scene;
  const Visibility vis(s);
  int escaped = 0, selfHits = 0;
  std::vector<Segment> segs;
  for (std::uint64_t i = 0; i < 6000; ++i) {
    RandomStream rng(41, i);
    const std::uint32_t face = static_cast<std::uint32_t>(i % 6);
    const Patch& p = s.patches[face];
    const Vec3 from = randomPointOn(s, p, rng), to = randomPointOn(s, p, rng);
    const SurfaceHit hit = vis.closestHit(from, p.normal, (to - from).normalized());
    escaped += !hit.valid();
    selfHits += hit.patch == face;
    segs.push_back({from, p.normal, to, p.normal});
  }
  EXPECT_EQ(escaped, 0);
  EXPECT_EQ(selfHits, 0);
  std::vector<std::uint8_t> out(segs.size(), 7);
  vis.visible(segs, out);  // nothing inside the room: every same-face segment is clear
  EXPECT_EQ(std::count(out.begin(), out.end(), 1), static_cast<long>(segs.size()));
}

// A room with a block and a tilted panel inside: enough occlusion to make shadow rays matter.
Scene furnishedRoom() {
  SceneBuilder b;
  b.box({0, 0, 0}, {4, 3, 5}, /*inward=*/true);
  // Floating block: a bottom face lying on the floor would make coincident, opposite-facing
  // patches, where "which side is the end on" has no answer.
  b.box({0.8, 0.3, 1.0}, {2.0, 1.2, 2.2}, /*inward=*/false);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.6, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  const Vec3 c(2.6, 1.8, 3.2);
  b.quad(c + rot * Vec3(-0.7, -0.6, 0), c + rot * Vec3(0.7, -0.6, 0), c + rot * Vec3(0.7, 0.6, 0), c + rot * Vec3(-0.7, 0.6, 0));
  return b.scene;
}

TEST(Visibility, VisibleAgreesWithClosestHit) {
  const Scene s = furnishedRoom();
  const Visibility vis(s);
  const double eps = vis.epsilon();
  std::vector<std::uint32_t> target;
  const auto segs = randomSegments(s, 20000, 21, &target);
  std::vector<std::uint8_t> out(segs.size(), 7);
  vis.visible(segs, out);
  int blocked = 0, unexplained = 0;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const Segment& g = segs[k];
    const double length = (g.to - g.from).norm();
    if (length < 10 * eps) continue;  // too short for a meaningful direction
    const SurfaceHit hit = vis.closestHit(g.from, g.fromNormal, (g.to - g.from) / length);
    // Unblocked means the first hit is the end point's own patch, or nothing before the end.
    // (The hit distance alone is not enough: the lifted ray meets a target plane seen at
    // grazing angle θ up to ε/cosθ away from the end point.)
    const std::uint8_t byHit = (!hit.valid() || hit.patch == target[k] || hit.distance >= length) ? 1 : 0;
    blocked += out[k] == 0;
    if (byHit == out[k]) continue;
    // The two queries differ by the end lift (≤ ε), so they may disagree only for segments
    // that graze a patch edge within a few ε; anything else is a bug.
    if (distanceToNearestEdge(s, g.from, g.to) > 10 * eps) ++unexplained;
  }
  EXPECT_EQ(unexplained, 0);
  // Sanity: the scene really occludes a fair share of segments, but not all.
  EXPECT_GT(blocked, 1000);
  EXPECT_LT(blocked, 19000);
}

TEST(Visibility, PacketClosestHitsAreTheSingleRayHits) {
  // closestHits traces 16-wide packets; each lane must be the hit closestHit finds for the same
  // ray (same patch, same side, the same point to float rounding of the hit distance, which
  // both put back on the patch's plane). About 20 000 rays (not a multiple of 16: the last packet is
  // partial) from random points of the furnished room's patches, in their segments' directions.
  const Scene s = furnishedRoom();
  const Visibility vis(s);
  const auto segs = randomSegments(s, 20000, 33, nullptr);
  std::vector<SurfaceRay> rays;
  for (const Segment& g : segs) {
    const double length = (g.to - g.from).norm();
    if (length > 10 * vis.epsilon()) rays.push_back({g.from, g.fromNormal, (g.to - g.from) / length});
  }
  if (rays.size() % 16 == 0) rays.pop_back();  // keep the last packet partial
  std::vector<SurfaceHit> packet(rays.size());
  vis.closestHits(rays, packet);
  int escaped = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const SurfaceHit single = vis.closestHit(rays[k].origin, rays[k].originNormal, rays[k].direction);
    ASSERT_EQ(packet[k].valid(), single.valid()) << "ray " << k;
    if (!single.valid()) {
      ++escaped;
      continue;
    }
    EXPECT_EQ(packet[k].patch, single.patch) << "ray " << k;
    EXPECT_EQ(packet[k].frontFacing, single.frontFacing) << "ray " << k;
    // Float hit distances: relative rounding 2^-24 of a distance within the room (≤ 7.1).
    EXPECT_LT((packet[k].point - single.point).norm(), 1e-5) << "ray " << k;
  }
  // The room is closed and every ray aims at a point on a patch: (nearly) every ray hits.
  EXPECT_LT(escaped, static_cast<int>(rays.size() / 100));
  EXPECT_THROW(vis.closestHits(rays, std::span(packet).first(3)), std::invalid_argument);
}

TEST(Visibility, TwoThreadsGiveSameResultsAsOne) {
  const Scene s = furnishedRoom();
  const Visibility vis(s);
  const auto segs = randomSegments(s, 10000, 31);
  std::vector<std::uint8_t> single(segs.size()), multi(segs.size());
  std::vector<SurfaceHit> hitsSingle(segs.size()), hitsMulti(segs.size());
  auto hitsFor = [&](std::vector<SurfaceHit>& hits, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k)
      hits[k] = vis.closestHit(segs[k].from, segs[k].fromNormal, (segs[k].to - segs[k].from).normalized());
  };
  vis.visible(segs, single);
  hitsFor(hitsSingle, 0, segs.size());

  // Unaligned split, so the packet boundaries differ between the runs.
  const std::size_t half = segs.size() / 2 + 7;
  const std::span<const Segment> all(segs);
  const std::span<std::uint8_t> outAll(multi);
  std::thread t1([&] {
    vis.visible(all.first(half), outAll.first(half));
    hitsFor(hitsMulti, 0, half);
  });
  std::thread t2([&] {
    vis.visible(all.subspan(half), outAll.subspan(half));
    hitsFor(hitsMulti, half, segs.size());
  });
  t1.join();
  t2.join();
  EXPECT_EQ(single, multi);
  int differing = 0;
  for (std::size_t k = 0; k < segs.size(); ++k)
    differing += hitsSingle[k].patch != hitsMulti[k].patch || hitsSingle[k].point != hitsMulti[k].point ||
                 hitsSingle[k].frontFacing != hitsMulti[k].frontFacing;
  EXPECT_EQ(differing, 0);
}

TEST(Visibility, BadPatchesAreInputErrors) {
  {
    SceneBuilder b;
    b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
    b.scene.patches[0].cornerCount = 5;
    b.scene.patches[0].sourceLine = 12;
    try {
      const Visibility vis(b.scene);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 12u);
      EXPECT_NE(std::string(e.what()).find("only triangles (3) and quads (4)"), std::string::npos);
    }
  }
  {
    SceneBuilder b;
    b.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
    b.scene.patches[0].corners[2] = 99;
    try {
      const Visibility vis(b.scene);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace radmesh
