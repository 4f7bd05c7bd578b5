// cutAtContacts(): contact edges found through a uniform grid, convex pieces split along their lines.
#include "scene/contact_cuts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "scene/reader_rules.h"

namespace radmesh {

namespace {

/// One patch edge: patch index, and the two corner positions' indices.
struct Edge {
  std::uint32_t patch;
  std::uint32_t a, b;
};

/// Edges bucketed in a uniform grid over the scene's box: each edge is listed in every cell its
/// bounding box overlaps, so a query box finds every edge that could touch it.
class EdgeGrid {
 public:
  EdgeGrid(const Scene& scene, const std::vector<Edge>& edges, const Vec3& lo, const Vec3& hi) : lo_(lo) {
    // About one edge per cell along a line through the box: cbrt(edges) cells per axis, at most 64.
    const int n = std::clamp(static_cast<int>(std::cbrt(static_cast<double>(edges.size()))), 1, 64);
    const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
    for (int k = 0; k < 3; ++k) {
      dims_[k] = extent[k] > 1e-9 * extent.maxCoeff() ? n : 1;
      cell_[k] = extent[k] / dims_[k];
    }
    cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      const Vec3& p = scene.positions[edges[e].a];
      const Vec3& q = scene.positions[edges[e].b];
      forCells(p.cwiseMin(q), p.cwiseMax(q), [&](std::vector<std::uint32_t>& cell) { cell.push_back(e); });
    }
  }

  /// Calls f(cell) for every cell the box [lo, hi] overlaps.
  template <class F>
  void forCells(const Vec3& lo, const Vec3& hi, F&& f) {
    std::array<int, 3> a{}, b{};
    for (int k = 0; k < 3; ++k) {
      a[k] = std::clamp(static_cast<int>(std::floor((lo[k] - lo_[k]) / cell_[k])), 0, dims_[k] - 1);
      b[k] = std::clamp(static_cast<int>(std::floor((hi[k] - lo_[k]) / cell_[k])), 0, dims_[k] - 1);
    }
    for (int x = a[0]; x <= b[0]; ++x)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int z = a[2]; z <= b[2]; ++z)
          f(cells_[(static_cast<std::size_t>(x) * dims_[1] + y) * dims_[2] + z]);
  }

 private:
  Vec3 lo_;
  std::array<int, 3> dims_{};
  Vec3 cell_ = Vec3::Ones();
  std::vector<std::vector<std::uint32_t>> cells_;
};

/// A convex piece of a patch: corner indices into Scene::positions, counter-clockwise.
using Piece = std::vector<std::uint32_t>;

/// The patch's plane with an in-plane frame: 2D coordinates (u, v) counter-clockwise seen from
/// the normal, as the corners are.
struct PlaneFrame {
  Vec3 origin, u, v, n;
  Vec2 at(const Vec3& p) const { return {u.dot(p - origin), v.dot(p - origin)}; }
  double height(const Vec3& p) const { return n.dot(p - origin); }
};

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Length of segment a–b (2D) inside the convex counter-clockwise polygon `poly` shrunk by
/// `inset` (so a segment along the boundary has length 0). Cyrus–Beck clipping.
double lengthInside(const std::vector<Vec2>& poly, const Vec2& a, const Vec2& b, double inset) {
  double t0 = 0, t1 = 1;
  const Vec2 d = b - a;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2 e = poly[(i + 1) % poly.size()] - p;
    const double len = e.norm();
    if (len == 0) continue;
    const Vec2 inward(-e.y() / len, e.x() / len);
    // Inside this edge's half-plane where inward · (a + t d − p) ≥ inset.
    const double f0 = inward.dot(a - p) - inset;
    const double fd = inward.dot(d);
    if (std::abs(fd) < 1e-300) {
      if (f0 < 0) return 0;
      continue;
    }
    const double t = -f0 / fd;
    if (fd > 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t1 <= t0) return 0;
  }
  return (t1 - t0) * d.norm();
}

/// Splits `piece` along the line through a–b (2D, in `frame`) into the parts on either side,
/// appending the crossing points to `positions`. Returns false (and leaves the outputs alone)
/// when the line does not pass through the piece's interior by more than `tol`.
bool splitPiece(const Piece& piece, const PlaneFrame& frame, const Vec2& a, const Vec2& b, double tol,
                std::vector<Vec3>& positions, Piece& left, Piece& right) {
  const Vec2 d = (b - a).normalized();
  std::vector<double> s(piece.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < piece.size(); ++i) {
    s[i] = cross2(d, frame.at(positions[piece[i]]) - a);  // > 0: left of a→b
    lo = std::min(lo, s[i]);
    hi = std::max(hi, s[i]);
  }
  if (hi <= tol || lo >= -tol) return false;
  auto side = [&](std::size_t i) { return s[i] > tol ? 1 : s[i] < -tol ? -1 : 0; };
  left.clear();
  right.clear();
  for (std::size_t i = 0; i < piece.size(); ++i) {
    const std::size_t j = (i + 1) % piece.size();
    const int si = side(i), sj = side(j);
    if (si >= 0) left.push_back(piece[i]);
    if (si <= 0) right.push_back(piece[i]);
    if (si * sj < 0) {
      const double t = s[i] / (s[i] - s[j]);
      const Vec3 p = positions[piece[i]] + t * (positions[piece[j]] - positions[piece[i]]);
      const auto index = static_cast<std::uint32_t>(positions.size());
      positions.push_back(p);
      left.push_back(index);
      right.push_back(index);
    }
  }
  return left.size() >= 3 && right.size() >= 3;
}

/// Area of a planar polygon (corner indices) with unit normal n.
double polygonArea(const std::vector<Vec3>& positions, const Piece& piece, const Vec3& n) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < piece.size(); ++i)
    sum += (positions[piece[i]] - positions[piece[0]]).cross(positions[piece[i + 1]] - positions[piece[0]]);
  return 0.5 * n.dot(sum);
}

/// A contact edge in a patch's plane frame.
struct Segment2 {
  Vec2 a, b;
};

/// A piece whose long side is more than this × its width is split across it: the quadtree
/// keeps a patch's shape down to its leaves, so an elongated piece means elongated faces
/// (issue 24: the written area in faces of aspect ratio above 4 at most 2 %).
constexpr double kMaxPieceAspect = 3;

/// A piece much larger than the contact edges in it is split (away from them) before they cut
/// it along their full lines, so those lines run across a piece of about this × the longest
/// edge, not across the room: a table leg's lines cut a patch of a few leg widths, not the floor
/// into strips.
constexpr double kContactPieceSize = 3;

/// A piece's extent in the frame of its longest side: that side's direction w, the normal v
/// to it, and the ranges of the corners along both.
struct PieceExtent {
  Vec2 w, v;
  double w0, w1, v0, v1;
  double length() const { return w1 - w0; }
  double width() const { return v1 - v0; }
};

PieceExtent extentOf(const std::vector<Vec2>& poly) {
  PieceExtent x;
  double longest = -1;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 e = poly[(i + 1) % poly.size()] - poly[i];
    if (e.squaredNorm() > longest) longest = e.squaredNorm(), x.w = e;
  }
  x.w.normalize();
  x.v = Vec2(-x.w.y(), x.w.x());
  x.w0 = x.v0 = std::numeric_limits<double>::infinity();
  x.w1 = x.v1 = -x.w0;
  for (const Vec2& p : poly) {
    x.w0 = std::min(x.w0, x.w.dot(p));
    x.w1 = std::max(x.w1, x.w.dot(p));
    x.v0 = std::min(x.v0, x.v.dot(p));
    x.v1 = std::max(x.v1, x.v.dot(p));
  }
  return x;
}

/// Where to split a piece across its long side (a line w = t) so that its parts keep away from
/// the contact edges in it: the middle if no edge comes near it, else the nearest admissible
/// point beside an edge. An edge of length ℓ keeps cuts off its span along w and ℓ beyond its
/// ends: the piece its lines cut at last is then about three footprints wide with a footprint's
/// margin round it (a 3 × 3 grid of squares about a square leg), not a strip. Neither part may
/// be narrower than W/3. NaN when no place is admissible.
double freeSplitAt(const PieceExtent& x, std::span<const Segment2> inside) {
  const double width = x.width();
  const double lo = x.w0 + width / 3, hi = x.w1 - width / 3;
  const double middle = 0.5 * (x.w0 + x.w1);
  auto clearance = [](const Segment2& s) { return (s.b - s.a).norm(); };
  auto admissible = [&](double t) {
    if (!(t >= lo && t <= hi)) return false;
    for (const Segment2& s : inside) {
      const double a = std::min(x.w.dot(s.a), x.w.dot(s.b)), b = std::max(x.w.dot(s.a), x.w.dot(s.b));
      const double g = clearance(s);
      if (t > a - g && t < b + g) return false;
    }
    return true;
  };
  double best = std::numeric_limits<double>::quiet_NaN();
  auto consider = [&](double t) {
    if (admissible(t) && (std::isnan(best) || std::abs(t - middle) < std::abs(best - middle) ||
                          (std::abs(t - middle) == std::abs(best - middle) && t < best)))
      best = t;
  };
  consider(middle);
  if (!std::isnan(best)) return best;
  for (const Segment2& s : inside) {
    const double a = std::min(x.w.dot(s.a), x.w.dot(s.b)), b = std::max(x.w.dot(s.a), x.w.dot(s.b));
    const double g = clearance(s);
    consider(a - g);
    consider(b + g);
  }
  return best;
}

/// Splits a patch's convex polygon into convex pieces such that no contact edge crosses a
/// piece's interior, and appends them to `out`. Each contact edge cuts along its full line, but
/// only within a piece first reduced (by splits across its long side, away from the edges) to
/// about kContactPieceSize × its longest edge; then every piece longer than kMaxPieceAspect × its
/// width (and at least `minChopWidth` wide: a 1 mm sliver beside a wall is left whole) is split
/// across its middle. Deterministic: the order of `segments` and of the splits is fixed.
void decompose(const Piece& whole, const PlaneFrame& frame, std::span<const Segment2> segments, double tol,
               double minChopWidth, std::vector<Vec3>& positions, std::vector<Piece>& out) {
  out.clear();
  struct Work {
    Piece piece;
    bool contactsCut;  // its contact edges already cut: only shape splits are left
  };
  std::vector<Work> stack{{whole, segments.empty()}};
  std::vector<Vec2> poly;
  std::vector<Segment2> inside;
  std::vector<Piece> local, next;
  Piece left, right;
  auto splitAcross = [&](const Piece& piece, const PieceExtent& x, double t, bool contactsCut) {
    const Vec2 a = t * x.w + x.v0 * x.v, b = a + x.v;
    if (!splitPiece(piece, frame, a, b, tol, positions, left, right)) return false;
    stack.push_back({left, contactsCut});
    stack.push_back({right, contactsCut});
    return true;
  };
  while (!stack.empty()) {
    Work work = std::move(stack.back());
    stack.pop_back();
    poly.clear();
    for (std::uint32_t c : work.piece) poly.push_back(frame.at(positions[c]));
    const PieceExtent x = extentOf(poly);
    inside.clear();
    double longestInside = 0;
    if (!work.contactsCut)
      for (const Segment2& s : segments) {
        const double length = lengthInside(poly, s.a, s.b, tol);
        if (length > tol) {
          inside.push_back(s);
          longestInside = std::max(longestInside, length);
        }
      }
    if (inside.empty()) {
      const bool elongated = x.length() > kMaxPieceAspect * x.width() && x.width() >= minChopWidth;
      if (!(elongated && splitAcross(work.piece, x, 0.5 * (x.w0 + x.w1), true))) out.push_back(std::move(work.piece));
      continue;
    }
    if (x.length() > kContactPieceSize * longestInside || x.length() > kMaxPieceAspect * x.width()) {
      const double t = freeSplitAt(x, inside);
      if (!std::isnan(t) && splitAcross(work.piece, x, t, false)) continue;
    }
    // Small enough (or no room to keep away from the edges): each edge splits the parts it crosses
    // along its full line, within this piece.
    local.assign(1, std::move(work.piece));
    for (const Segment2& s : inside) {
      next.clear();
      for (const Piece& piece : local) {
        poly.clear();
        for (std::uint32_t c : piece) poly.push_back(frame.at(positions[c]));
        if (lengthInside(poly, s.a, s.b, tol) > tol && splitPiece(piece, frame, s.a, s.b, tol, positions, left, right)) {
          next.push_back(left);
          next.push_back(right);
        } else {
          next.push_back(piece);
        }
      }
      local.swap(next);
    }
    for (Piece& piece : local) stack.push_back({std::move(piece), true});
  }
  // The stack's order is depth first from the last split: emit in a fixed, position-independent order.
  std::reverse(out.begin(), out.end());
}

}  // namespace

ContactCuts cutAtContacts(Scene& scene) {
  ContactCuts result;
  if (scene.patches.empty()) return result;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Patch& p : scene.patches)
    for (int k = 0; k < p.cornerCount; ++k) {
      lo = lo.cwiseMin(scene.corner(p, k));
      hi = hi.cwiseMax(scene.corner(p, k));
    }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0)) return result;
  const double tol = 1e-7 * diagonal;
  const double gapTol = kClosedGap * diagonal;

  std::vector<Edge> edges;
  for (std::uint32_t q = 0; q < scene.patches.size(); ++q) {
    const Patch& p = scene.patches[q];
    for (int k = 0; k < p.cornerCount; ++k) edges.push_back({q, p.corners[k], p.corners[(k + 1) % p.cornerCount]});
  }
  EdgeGrid grid(scene, edges, lo, hi);

  std::vector<Patch> patches;
  patches.reserve(scene.patches.size());
  std::vector<std::uint32_t> stamp(edges.size(), std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> candidates;
  std::vector<Piece> pieces;
  std::vector<Segment2> segments;
  // Narrower pieces are not split for their shape: their area is too small to matter (3.4 cm in a
  // 5 × 4 × 2.6 m room), and a sliver along a wall would become hundreds of pieces.
  const double minChopWidth = 5e-3 * diagonal;

  for (std::uint32_t pi = 0; pi < scene.patches.size(); ++pi) {
    const Patch& patch = scene.patches[pi];
    const PlaneFrame frame{scene.corner(patch, 0), (scene.corner(patch, 1) - scene.corner(patch, 0)).normalized(),
                           patch.normal.cross((scene.corner(patch, 1) - scene.corner(patch, 0)).normalized()),
                           patch.normal};
    Vec3 boxLo = scene.corner(patch, 0), boxHi = boxLo;
    for (int k = 1; k < patch.cornerCount; ++k) {
      boxLo = boxLo.cwiseMin(scene.corner(patch, k));
      boxHi = boxHi.cwiseMax(scene.corner(patch, k));
    }
    candidates.clear();
    grid.forCells(boxLo - Vec3::Constant(gapTol), boxHi + Vec3::Constant(gapTol), [&](const std::vector<std::uint32_t>& cell) {
      for (std::uint32_t e : cell) {
        if (stamp[e] == pi) continue;
        stamp[e] = pi;
        candidates.push_back(e);
      }
    });
    std::sort(candidates.begin(), candidates.end());  // file order, whatever the grid's

    segments.clear();
    for (std::uint32_t e : candidates) {
      const Edge& edge = edges[e];
      if (edge.patch == pi) continue;
      const Vec3& ea = scene.positions[edge.a];
      const Vec3& eb = scene.positions[edge.b];
      const double ha = frame.height(ea), hb = frame.height(eb);
      const Patch& other = scene.patches[edge.patch];
      if (std::abs(ha) <= tol && std::abs(hb) <= tol) {
        // Standing on the lit side: not coplanar, and no corner behind the plane.
        if (std::abs(other.normal.dot(patch.normal)) > 1 - 1e-9) continue;
        bool behind = false;
        for (int k = 0; k < other.cornerCount; ++k) behind = behind || frame.height(scene.corner(other, k)) < -tol;
        if (behind) continue;
      } else {
        // A closed gap: a face parallel to this one, facing it from just in front (a bookcase's
        // back 1 mm from its wall). Its outline, projected, bounds the part of this patch that
        // only it sees.
        if (!(other.normal.dot(patch.normal) < -(1 - 1e-9))) continue;
        if (!(ha > tol && hb > tol && ha <= gapTol && hb <= gapTol)) continue;
      }
      const Vec2 a = frame.at(ea), b = frame.at(eb);
      if ((b - a).norm() <= tol) continue;
      segments.push_back({a, b});
    }
    // A triangle nothing stands on is left as it is: a tessellated surface's shapes are its
    // author's, and splitting one would put T-vertices on its neighbours for no contact.
    if (segments.empty() && patch.cornerCount == 3) {
      patches.push_back(patch);
      continue;
    }
    decompose(Piece(patch.corners.begin(), patch.corners.begin() + patch.cornerCount), frame, segments, tol,
              minChopWidth, scene.positions, pieces);

    if (pieces.size() == 1) {
      patches.push_back(patch);
      continue;
    }
    ++result.cutPatches;
    for (const Piece& piece : pieces) {
      // Convex: fan quads (0, i, i+1, i+2) from the first corner, and a last triangle if needed.
      auto emit = [&](std::initializer_list<std::uint32_t> corners) {
        Patch out = patch;
        out.cornerCount = static_cast<std::uint8_t>(corners.size());
        std::copy(corners.begin(), corners.end(), out.corners.begin());
        Piece asPiece(corners);
        out.area = polygonArea(scene.positions, asPiece, patch.normal);
        // A sliver left by rounding: skipped by the readers' own degenerate-face rule.
        double diameter2 = 0;
        for (std::size_t k = 0; k < asPiece.size(); ++k)
          diameter2 = std::max(diameter2, (scene.positions[asPiece[k]] - scene.positions[asPiece[(k + 1) % asPiece.size()]])
                                              .squaredNorm());
        if (!(out.area > kDegenerateArea * diameter2)) return;
        result.pieces.push_back(static_cast<std::uint32_t>(patches.size()));
        patches.push_back(out);
      };
      std::size_t i = 1;
      for (; i + 2 < piece.size(); i += 2) emit({piece[0], piece[i], piece[i + 1], piece[i + 2]});
      if (i + 1 < piece.size()) emit({piece[0], piece[i], piece[i + 1]});
    }
  }
  scene.patches = std::move(patches);
  return result;
}

void removePatches(Scene& scene, std::span<const std::uint32_t> remove) {
  if (remove.empty()) return;
  std::vector<Patch> kept;
  kept.reserve(scene.patches.size() - remove.size());
  std::size_t r = 0;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    if (r < remove.size() && remove[r] == p) {
      ++r;
      continue;
    }
    kept.push_back(scene.patches[p]);
  }
  constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> renumber(scene.positions.size(), kUnused);
  for (const Patch& p : kept)
    for (int k = 0; k < p.cornerCount; ++k) renumber[p.corners[k]] = 0;
  std::vector<Vec3> positions;
  for (std::size_t i = 0; i < renumber.size(); ++i)
    if (renumber[i] != kUnused) {
      renumber[i] = static_cast<std::uint32_t>(positions.size());
      positions.push_back(scene.positions[i]);
    }
  for (Patch& p : kept)
    for (int k = 0; k < p.cornerCount; ++k) p.corners[k] = renumber[p.corners[k]];
  scene.patches = std::move(kept);
  scene.positions = std::move(positions);
}

}  // namespace radmesh
