// Newell normals, polygon diameters and ear clipping for the OBJ reader.
#include "scene/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace radmesh::obj {

Vec3 newellVector(const std::vector<Vec3>& p) {
  Vec3 n = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) n += p[i].cross(p[(i + 1) % p.size()]);
  return n;
}

double diameter(const std::vector<Vec3>& p) {
  double d2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) d2 = std::max(d2, (p[i] - p[j]).squaredNorm());
  return std::sqrt(d2);
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); }

namespace {

bool samePoint(const Vec2& a, const Vec2& b) { return a.x() == b.x() && a.y() == b.y(); }

// Closed segments ab and cd share a point (O'Rourke 1998, "Computational Geometry in C", 1.5).
bool between(const Vec2& a, const Vec2& b, const Vec2& c) {
  if (orient(a, b, c) != 0) return false;
  if (a.x() != b.x()) return (a.x() <= c.x() && c.x() <= b.x()) || (a.x() >= c.x() && c.x() >= b.x());
  return (a.y() <= c.y() && c.y() <= b.y()) || (a.y() >= c.y() && c.y() >= b.y());
}
bool intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double abc = orient(a, b, c), abd = orient(a, b, d), cda = orient(c, d, a), cdb = orient(c, d, b);
  if (((abc > 0 && abd < 0) || (abc < 0 && abd > 0)) && ((cda > 0 && cdb < 0) || (cda < 0 && cdb > 0))) return true;
  return between(a, b, c) || between(a, b, d) || between(c, d, a) || between(c, d, b);
}

// The diagonal from ring[i] to point c leaves ring[i] into the polygon's interior: inside the
// cone between ring[i]'s own two edges (O'Rourke's InCone). Asked per ring position, not per
// point, so the two copies of a keyhole's bridge vertex, which have different cones, differ.
bool inCone(const std::vector<Vec2>& q, const std::vector<int>& ring, std::size_t i, const Vec2& c) {
  const std::size_t n = ring.size();
  const Vec2& a = q[ring[i]];
  const Vec2& prev = q[ring[(i + n - 1) % n]];
  const Vec2& next = q[ring[(i + 1) % n]];
  if (orient(a, next, prev) >= 0) return orient(a, c, prev) > 0 && orient(c, a, next) > 0;  // convex corner
  return !(orient(a, c, next) >= 0 && orient(c, a, prev) >= 0);                           // reflex corner
}

// Corner k of the ring is an ear: its triangle (a, b, c) turns left by more than areaEps, the
// diagonal a-c lies inside the polygon at both ends, crosses or touches no edge, and no corner
// lies strictly inside the triangle. Edges and corners at the same point as a, b or c are
// exempt: a keyhole polygon visits its bridge's ends twice, and those copies touch the ear
// without crossing it.
bool isEar(const std::vector<Vec2>& q, const std::vector<int>& ring, std::size_t k, double areaEps) {
  const std::size_t n = ring.size();
  const std::size_t ia = (k + n - 1) % n, ic = (k + 1) % n;
  const Vec2 &a = q[ring[ia]], &b = q[ring[k]], &c = q[ring[ic]];
  if (orient(a, b, c) <= areaEps) return false;  // reflex or flat corner
  if (!inCone(q, ring, ia, c) || !inCone(q, ring, ic, a)) return false;
  auto atCorner = [&](const Vec2& p) { return samePoint(p, a) || samePoint(p, b) || samePoint(p, c); };
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2 &p = q[ring[e]], &r = q[ring[(e + 1) % n]];
    if (!atCorner(p) && orient(a, b, p) > 0 && orient(b, c, p) > 0 && orient(c, a, p) > 0) return false;
    if (samePoint(p, a) || samePoint(p, c) || samePoint(r, a) || samePoint(r, c)) continue;
    if (intersect(a, c, p, r)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::array<int, 3>> earClip(const std::vector<Vec2>& q, double areaEps) {
  std::vector<int> ring(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) ring[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> tris;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    bool clipped = false;
    for (std::size_t k = 0; k < n && !clipped; ++k) {
      if (!isEar(q, ring, k, areaEps)) continue;
      tris.push_back({ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (clipped) continue;
    // No ear: drop a flat corner (collinear, or the tip of a zero-width spike) if there is one;
    // its triangle has no area, so the covered region is unchanged. Otherwise the polygon
    // self-intersects.
    for (std::size_t k = 0; k < n && !clipped; ++k) {
      const Vec2 &a = q[ring[(k + n - 1) % n]], &b = q[ring[k]], &c = q[ring[(k + 1) % n]];
      if (std::fabs(orient(a, b, c)) > areaEps) continue;
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) return {};
  }
  if (orient(q[ring[0]], q[ring[1]], q[ring[2]]) > areaEps) tris.push_back({ring[0], ring[1], ring[2]});
  return tris;
}

}  // namespace radmesh::obj
