// SegmentPoints: a uniform grid of distinct positions; a segment visits the cells around
// points one cell apart along it.
#include "surface/segment_points.h"

#include <algorithm>
#include <cmath>

namespace radmesh::detail {
namespace {

constexpr std::int64_t kMaxCell = (std::int64_t{1} << 21) - 1;

std::uint64_t key(const std::array<std::int64_t, 3>& c) {
  return static_cast<std::uint64_t>(c[0]) | static_cast<std::uint64_t>(c[1]) << 21 | static_cast<std::uint64_t>(c[2]) << 42;
}

bool lexLess(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

}  // namespace

SegmentPoints::SegmentPoints(std::span<const Vec3> positions, double onEdge, double atEnd) {
  // Distinct positions (bit-exact): coincident vertices of different surfaces are one point.
  std::vector<Vec3> distinct(positions.begin(), positions.end());
  std::sort(distinct.begin(), distinct.end(), lexLess);
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.empty()) return;
  Vec3 lo = distinct[0], hi = distinct[0];
  for (const Vec3& p : distinct) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return;
  lo_ = lo;
  onEdge_ = onEdge * diagonal;
  atEnd_ = atEnd * diagonal;
  // About one point per cell for points spread over surfaces; at least 2^-20 of the diagonal
  // so cell coordinates fit 21 bits, and wider than onEdge so 3×3×3 cells cover its reach.
  cell_ = std::max({diagonal / std::sqrt(static_cast<double>(distinct.size())), diagonal * 0x1.0p-20, 2 * onEdge_});
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(distinct.size());
  for (std::size_t i = 0; i < distinct.size(); ++i) keyed[i] = {key(cellOf(distinct[i])), static_cast<std::uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(distinct.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    points_.push_back(distinct[keyed[i].second]);
    auto& range = cells_[keyed[i].first];
    if (range.second == 0) range.first = static_cast<std::uint32_t>(i);
    range.second = static_cast<std::uint32_t>(i + 1);
  }
}

std::array<std::int64_t, 3> SegmentPoints::cellOf(const Vec3& p) const {
  std::array<std::int64_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<std::int64_t>(std::floor((p[k] - lo_[k]) / cell_)), std::int64_t{0}, kMaxCell);
  return c;
}

std::vector<std::pair<double, Vec3>> SegmentPoints::inside(const Vec3& a, const Vec3& b) const {
  std::vector<std::pair<double, Vec3>> found;
  if (points_.empty()) return found;
  const Vec3 d = b - a;
  const double length = d.norm();
  if (!(length > 2 * atEnd_)) return found;
  std::vector<std::pair<double, std::uint32_t>> hits;
  // Sample points one cell apart along the segment: every point within onEdge (< one cell)
  // of it lies in the 3×3×3 cells around one of them.
  const double steps = std::ceil(length / cell_);
  for (double s = 0; s <= steps; ++s) {
    const std::array<std::int64_t, 3> c = cellOf(a + d * (s / steps));
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::array<std::int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
          if (std::min({n[0], n[1], n[2]}) < 0 || std::max({n[0], n[1], n[2]}) > kMaxCell) continue;
          const auto it = cells_.find(key(n));
          if (it == cells_.end()) continue;
          for (std::uint32_t i = it->second.first; i < it->second.second; ++i) {
            const Vec3 ap = points_[i] - a;
            const double t = ap.dot(d) / (length * length);
            if (t * length <= atEnd_ || (1 - t) * length <= atEnd_) continue;  // an end, or beyond it
            if ((ap - t * d).squaredNorm() > onEdge_ * onEdge_) continue;
            hits.emplace_back(t, i);
          }
        }
  }
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  double last = 0;  // parameter of the last point kept; points nearer than atEnd merge
  for (const auto& [t, i] : hits) {
    if ((t - last) * length <= atEnd_) continue;
    last = t;
    found.emplace_back(t, points_[i]);
  }
  return found;
}

std::vector<Vec3> SegmentPoints::inBox(const Vec3& lo, const Vec3& hi) const {
  std::vector<Vec3> found;
  if (points_.empty()) return found;
  const Vec3 grow = Vec3::Constant(onEdge_);
  const Vec3 boxLo = lo - grow, boxHi = hi + grow;
  const std::array<std::int64_t, 3> c0 = cellOf(boxLo), c1 = cellOf(boxHi);
  for (std::int64_t x = c0[0]; x <= c1[0]; ++x)
    for (std::int64_t y = c0[1]; y <= c1[1]; ++y)
      for (std::int64_t z = c0[2]; z <= c1[2]; ++z) {
        const auto it = cells_.find(key({x, y, z}));
        if (it == cells_.end()) continue;
        for (std::uint32_t i = it->second.first; i < it->second.second; ++i) {
          const Vec3& p = points_[i];
          if ((p.array() >= boxLo.array()).all() && (p.array() <= boxHi.array()).all()) found.push_back(p);
        }
      }
  return found;
}

}  // namespace radmesh::detail
