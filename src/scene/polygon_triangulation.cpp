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

std::vector<std::array<int, 3>> earClip(const std::vector<Vec2>& q, double areaEps) {
  std::vector<int> ring(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) ring[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> tris;
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < ring.size() && !clipped; ++k) {
      int a = ring[(k + ring.size() - 1) % ring.size()], b = ring[k], c = ring[(k + 1) % ring.size()];
      if (orient(q[a], q[b], q[c]) <= areaEps) continue;  // reflex or flat corner: not an ear
      bool empty = true;
      for (int p : ring) {
        if (p == a || p == b || p == c) continue;
        // Inclusive test: a corner lying on the diagonal a-c also blocks the ear.
        if (orient(q[a], q[b], q[p]) >= 0 && orient(q[b], q[c], q[p]) >= 0 && orient(q[c], q[a], q[p]) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.push_back({a, b, c});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) return {};
  }
  tris.push_back({ring[0], ring[1], ring[2]});
  return tris;
}

}  // namespace radmesh::obj
