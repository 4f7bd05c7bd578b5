// SegmentPoints: which of a mesh's vertex positions lie inside a segment (a uniform grid of the
// distinct positions), for conformed() and triangulated().
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace radmesh::detail {

/// The distinct positions of a mesh in a uniform grid of cubic cells (about diagonal / √points
/// wide), answering "which positions lie inside this segment". Tolerances are fractions of the
/// positions' bounding-box diagonal: a position is inside a–b when it is within onEdge of the
/// segment and farther than atEnd from both ends. Build O(n log n); immutable afterwards.
class SegmentPoints {
 public:
  SegmentPoints(std::span<const Vec3> positions, double onEdge, double atEnd);

  /// The positions inside a–b as (parameter t in (0, 1) from a, position), sorted by t, with
  /// points nearer than atEnd to the previous one dropped. Empty when the positions have no
  /// extent. Cost O(|b − a| / cell + 1) cells of about one point each.
  std::vector<std::pair<double, Vec3>> inside(const Vec3& a, const Vec3& b) const;

  /// The positions in the box [lo, hi] grown by onEdge, in a deterministic order. Cost: the
  /// cells the box covers.
  std::vector<Vec3> inBox(const Vec3& lo, const Vec3& hi) const;

  /// onEdge and atEnd in world units.
  double onEdge() const { return onEdge_; }
  double atEnd() const { return atEnd_; }

 private:
  std::array<std::int64_t, 3> cellOf(const Vec3& p) const;

  std::vector<Vec3> points_;                                                          ///< distinct positions, sorted by cell
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  ///< cell -> range
  Vec3 lo_ = Vec3::Zero();
  double cell_ = 0, onEdge_ = 0, atEnd_ = 0;
};

}  // namespace radmesh::detail
