// conformed(): a uniform grid of the distinct vertex positions; each face edge collects the
// positions on it and gets them as interpolated T-vertices.
#include "surface/conformity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "surface/export_mesh_check.h"

namespace radmesh {
namespace {

/// The distinct positions of a mesh bucketed in a uniform grid of cubic cells.
class PointGrid {
 public:
  PointGrid(std::vector<Vec3> points, const Vec3& lo, double cell) : points_(std::move(points)), lo_(lo), cell_(cell) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) keyed[i] = {key(cellOf(points_[i])), static_cast<std::uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      auto& range = cells_[keyed[i].first];
      if (range.second == 0) range.first = static_cast<std::uint32_t>(i);
      range.second = static_cast<std::uint32_t>(i + 1);
    }
  }

  const Vec3& point(std::uint32_t i) const { return points_[i]; }
  double cell() const { return cell_; }

  /// Calls visit(i) for every point in the 3×3×3 cells around p's cell (so for every point
  /// within one cell of p), possibly more.
  template <class Visit>
  void around(const Vec3& p, Visit&& visit) const {
    const std::array<std::int64_t, 3> c = cellOf(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::array<std::int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
          if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] > kMaxCell || n[1] > kMaxCell || n[2] > kMaxCell) continue;
          const auto it = cells_.find(key(n));
          if (it == cells_.end()) continue;
          for (std::uint32_t k = it->second.first; k < it->second.second; ++k) visit(order_[k]);
        }
  }

 private:
  static constexpr std::int64_t kMaxCell = (std::int64_t{1} << 21) - 1;
  std::array<std::int64_t, 3> cellOf(const Vec3& p) const {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / cell_)), std::int64_t{0}, kMaxCell);
    return c;
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    return static_cast<std::uint64_t>(c[0]) | static_cast<std::uint64_t>(c[1]) << 21 | static_cast<std::uint64_t>(c[2]) << 42;
  }

  std::vector<Vec3> points_;
  std::vector<std::uint32_t> order_;  ///< point indices sorted by cell
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  ///< cell -> range of order_
  Vec3 lo_;
  double cell_;
};

bool lexLess(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

}  // namespace

ExportMesh conformed(const ExportMesh& mesh, const ConformityOptions& options, ConformityStats* stats) {
  detail::checkExportMesh(mesh, "conformed", std::numeric_limits<std::uint32_t>::max());
  const bool hasUv = !mesh.lightmapUv.empty();
  if (hasUv && mesh.lightmapUv.size() != mesh.positions.size())
    throw std::runtime_error("conformed: " + std::to_string(mesh.lightmapUv.size()) + " lightmap UVs for " +
                             std::to_string(mesh.positions.size()) + " vertices");
  ConformityStats counted;
  if (stats) *stats = counted;
  if (mesh.positions.empty()) return mesh;

  // Distinct positions (bit-exact): coincident vertices of different surfaces are one point.
  std::vector<Vec3> distinct = mesh.positions;
  std::sort(distinct.begin(), distinct.end(), lexLess);
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  Vec3 lo = distinct[0], hi = distinct[0];
  for (const Vec3& p : distinct) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return mesh;
  const double onEdge = options.onEdge * diagonal, atEnd = options.atEnd * diagonal;
  // About one point per cell for points spread over surfaces; at least 2^-20 of the diagonal so
  // cell coordinates fit 21 bits.
  const double cell = std::max(diagonal / std::sqrt(static_cast<double>(distinct.size())), diagonal * 0x1.0p-20);
  const PointGrid grid(std::move(distinct), lo, cell);

  ExportMesh out;
  out.positions = mesh.positions;
  out.vertexRadiosity = mesh.vertexRadiosity;
  out.lightmapUv = mesh.lightmapUv;
  out.faceRadiosity = mesh.faceRadiosity;
  out.faceStart.reserve(mesh.faceStart.size());
  out.faceVertices.reserve(mesh.faceVertices.size());

  // Inserted vertices of each undirected edge (lo index, hi index), ordered from lo to hi, so
  // the faces sharing an edge share its new vertices.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> inserted;
  std::vector<std::pair<double, std::uint32_t>> found;  // (parameter from lo, grid point)
  auto pointsOn = [&](std::uint32_t a, std::uint32_t b) -> const std::vector<std::uint32_t>& {
    const std::uint64_t key = static_cast<std::uint64_t>(a) << 32 | b;
    const auto [it, isNew] = inserted.try_emplace(key);
    if (!isNew) return it->second;
    const Vec3 pa = mesh.positions[a], d = mesh.positions[b] - pa;
    const double length = d.norm();
    if (!(length > 2 * atEnd)) return it->second;
    // Sample points one cell apart along the edge; every point within onEdge (< one cell) of
    // the segment is in the 3×3×3 cells around one of them.
    found.clear();
    const double steps = std::ceil(length / grid.cell());
    for (double s = 0; s <= steps; ++s) {
      grid.around(pa + d * (s / steps), [&](std::uint32_t i) {
        const Vec3 ap = grid.point(i) - pa;
        const double t = ap.dot(d) / (length * length);
        if (t * length <= atEnd || (1 - t) * length <= atEnd) return;  // an end, or beyond it
        if ((ap - t * d).squaredNorm() > onEdge * onEdge) return;
        found.emplace_back(t, i);
      });
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    double last = 0;  // parameter of the last point kept; points nearer than atEnd merge
    for (const auto& [t, i] : found) {
      if ((t - last) * length <= atEnd) continue;
      last = t;
      const auto v = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(grid.point(i));
      out.vertexRadiosity.push_back(mesh.vertexRadiosity[a] * (1 - t) + mesh.vertexRadiosity[b] * t);
      if (hasUv) out.lightmapUv.push_back(mesh.lightmapUv[a] * (1 - t) + mesh.lightmapUv[b] * t);
      it->second.push_back(v);
    }
    if (!it->second.empty()) ++counted.splitEdges;
    counted.insertedVertices += it->second.size();
    return it->second;
  };

  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[f];
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = corner[k], b = corner[(k + 1) % n];
      out.faceVertices.push_back(a);
      if (a == b) continue;
      const std::vector<std::uint32_t>& on = pointsOn(std::min(a, b), std::max(a, b));
      if (a < b)
        out.faceVertices.insert(out.faceVertices.end(), on.begin(), on.end());
      else
        out.faceVertices.insert(out.faceVertices.end(), on.rbegin(), on.rend());
    }
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
  }
  if (out.positions.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("conformed: too many vertices for 32-bit indices");
  if (stats) *stats = counted;
  return out;
}

}  // namespace radmesh
