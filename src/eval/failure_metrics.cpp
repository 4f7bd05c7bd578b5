// Mesh-only failure measures: see failure_metrics.h.
#include "eval/failure_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "formfactor/formfactor.h"

namespace radmesh {

namespace {

bool emits(const RadiosityMesh& mesh, ElementId e) { return mesh.material(e).isEmitter(); }

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

}  // namespace

MeshSummary summarize(const RadiosityMesh& mesh) {
  MeshSummary s;
  double smallest = std::numeric_limits<double>::infinity();
  for (ElementId e : mesh.leaves()) {
    if (emits(mesh, e)) continue;
    ++s.leaves;
    s.maxDepth = std::max(s.maxDepth, mesh.depth(e));
    smallest = std::min(smallest, mesh.area(e));
  }
  s.minLeafArea = s.leaves ? smallest : 0.0;
  return s;
}

EdgeRefinement edgeRefinement(const RadiosityMesh& mesh, const Vec3& a, const Vec3& b, double minAreaAbsolute, int maxDepth) {
  EdgeRefinement r;
  for (ElementId e : mesh.leaves()) {
    if (emits(mesh, e)) continue;
    const double area = mesh.area(e);
    if (distanceToSegment(mesh.centroid(e), a, b) > std::sqrt(area)) continue;
    ++r.band;
    // The solver's own split test (solver/hierarchical_mc.cpp): a child must keep minArea.
    if (area * 0.25 < minAreaAbsolute || mesh.depth(e) >= maxDepth) ++r.atFloor;
  }
  return r;
}

double DensityRatio::ratio() const {
  if (insideLeaves == 0 || insideArea <= 0) return 0.0;
  if (outsideArea <= 0 || outsideLeaves == 0) return std::numeric_limits<double>::infinity();
  return (double(insideLeaves) / insideArea) / (double(outsideLeaves) / outsideArea);
}

DensityRatio leafDensityRatio(const RadiosityMesh& mesh, const Box& surface, const Box& region) {
  DensityRatio d;
  for (ElementId e : mesh.leaves()) {
    if (emits(mesh, e)) continue;
    const Vec3 c = mesh.centroid(e);
    if (!surface.contains(c)) continue;
    if (region.contains(c)) {
      ++d.insideLeaves;
      d.insideArea += mesh.area(e);
    } else {
      ++d.outsideLeaves;
      d.outsideArea += mesh.area(e);
    }
  }
  return d;
}

UnneededSplits unneededSplits(const RadiosityMesh& mesh, double tolerance) {
  // The emitters' top elements as polygons, with their emitted luminance.
  struct Emitter {
    std::vector<Vec3> corners;
    double emission;
  };
  std::vector<Emitter> emitters;
  for (std::uint32_t p = 0; p < mesh.patchCount(); ++p) {
    const ElementId top = mesh.topElement(p);
    if (!emits(mesh, top)) continue;
    Emitter em{{}, mesh.material(top).emission.luminance()};
    for (int k = 0; k < mesh.cornerCount(top); ++k) em.corners.push_back(mesh.corner(top, k));
    emitters.push_back(std::move(em));
  }
  auto direct = [&](ElementId e) {
    double sum = 0;
    for (const auto& em : emitters) sum += em.emission * pointToPolygonFormFactor(mesh.centroid(e), mesh.normal(e), em.corners);
    return mesh.material(e).reflectance.luminance() * sum;
  };
  UnneededSplits u;
  for (ElementId e = 0; e < mesh.elementCount(); ++e) {
    if (mesh.isLeaf(e) || emits(mesh, e)) continue;
    const ElementId first = mesh.firstChild(e);
    bool terminal = true;
    for (ElementId c = first; c < first + 4; ++c) terminal = terminal && mesh.isLeaf(c);
    if (!terminal) continue;
    ++u.terminalSplits;
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (ElementId c = first; c < first + 4; ++c) {
      const double b = direct(c);
      lo = std::min(lo, b);
      hi = std::max(hi, b);
    }
    if (hi <= 0 || (hi - lo) < tolerance * hi) ++u.unneeded;
  }
  return u;
}

double asymmetricLeafFraction(const RadiosityMesh& mesh, double mirrorX, double tolerance) {
  // Leaves hashed by their centroid's cell of size `tolerance`; a mirror is looked up in the
  // 27 cells around its own (a match may straddle a cell boundary).
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return std::hash<std::int64_t>()(k.x * 73856093 ^ k.y * 19349663 ^ k.z * 83492791);
    }
  };
  auto cell = [&](const Vec3& p) {
    return Key{std::llround(std::floor(p.x() / tolerance)), std::llround(std::floor(p.y() / tolerance)),
               std::llround(std::floor(p.z() / tolerance))};
  };
  const std::vector<ElementId> leaves = mesh.leaves();
  if (leaves.empty()) return 0.0;
  std::unordered_multimap<Key, ElementId, KeyHash> grid;
  grid.reserve(leaves.size());
  for (ElementId e : leaves) grid.emplace(cell(mesh.centroid(e)), e);
  std::size_t unmatched = 0;
  for (ElementId e : leaves) {
    Vec3 m = mesh.centroid(e);
    m.x() = 2 * mirrorX - m.x();
    const Key k = cell(m);
    bool found = false;
    for (std::int64_t dx = -1; dx <= 1 && !found; ++dx)
      for (std::int64_t dy = -1; dy <= 1 && !found; ++dy)
        for (std::int64_t dz = -1; dz <= 1 && !found; ++dz) {
          auto [it, end] = grid.equal_range(Key{k.x + dx, k.y + dy, k.z + dz});
          for (; it != end && !found; ++it) {
            const ElementId o = it->second;
            found = (mesh.centroid(o) - m).norm() <= tolerance && std::abs(mesh.area(o) - mesh.area(e)) <= 1e-3 * mesh.area(e);
          }
        }
    if (!found) ++unmatched;
  }
  return double(unmatched) / double(leaves.size());
}

}  // namespace radmesh
