// Form factors: point kernel, Lambert's point-to-polygon formula with tangent-plane clipping,
// Hanrahan's disc estimate and the two rectangle closed forms of FACTS.md.
#include "formfactor/formfactor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace radmesh {

double pointKernel(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny) {
  const Vec3 d = y - x;
  const double r2 = d.squaredNorm();
  if (!(r2 > 0)) return 0;  // coincident points: the kernel has no direction
  // cosθx·|d| and cosθy·|d|; dividing by r⁴ = (r²)² avoids a square root.
  const double cosX = nx.dot(d);
  const double cosY = -ny.dot(d);
  if (cosX <= 0 || cosY <= 0) return 0;
  return cosX * cosY / (std::numbers::pi * r2 * r2);
}

namespace {

// Accumulates Lambert's edge sum Σ γ_i n·(R_i × R_{i+1})/|R_i × R_{i+1}| over the edges of a
// polygon that is streamed one vertex at a time (vertices relative to x), so the clipped
// polygon never has to be stored: no allocation, any vertex count.
class LambertSum {
 public:
  explicit LambertSum(const Vec3& normal) : n_(normal) {}

  void addVertex(const Vec3& r) {
    if (count_ == 0) {
      first_ = r;
    } else {
      addEdge(previous_, r);
    }
    previous_ = r;
    ++count_;
  }

  /// Closes the polygon and returns the signed sum (negative for a polygon whose lit side,
  /// counter-clockwise by the right-hand rule, faces x).
  double close() {
    // Clipping one polygon by one plane leaves none or at least three vertices; fewer is a
    // degenerate input whose lone edge must not count.
    if (count_ < 3) return 0;
    addEdge(previous_, first_);
    return sum_;
  }

 private:
  void addEdge(const Vec3& a, const Vec3& b) {
    const Vec3 c = a.cross(b);
    const double cNorm = c.norm();
    // An edge collinear with x subtends no angle (γ = 0) or passes through x (γ = π, x on the
    // polygon's boundary, where the edge's plane is undefined): either way it adds nothing.
    if (!(cNorm > 0)) return;
    const double gamma = std::atan2(cNorm, a.dot(b));
    sum_ += gamma * n_.dot(c) / cNorm;
  }

  Vec3 n_;
  Vec3 first_ = Vec3::Zero();
  Vec3 previous_ = Vec3::Zero();
  int count_ = 0;
  double sum_ = 0;
};

}  // namespace

double pointToPolygonFormFactor(const Vec3& x, const Vec3& n, std::span<const Vec3> polygon) {
  const std::size_t count = polygon.size();
  if (count < 3) return 0;

  // The clipping plane sits a hair above x's tangent plane, relative to the polygon's size as
  // seen from x, so vertices that round to the tangent plane do not create slivers whose
  // edges pass through x.
  double extent = 0;
  for (const Vec3& p : polygon) extent = std::max(extent, (p - x).norm());
  if (!(extent > 0)) return 0;
  const double tiny = 1e-12 * extent;

  // Sutherland–Hodgman against the half-space n·(p − x) > tiny, streamed into Lambert's sum.
  LambertSum lambert(n);
  Vec3 a = polygon[count - 1] - x;
  double da = n.dot(a) - tiny;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 b = polygon[k] - x;
    const double db = n.dot(b) - tiny;
    const bool aInside = da > 0;
    const bool bInside = db > 0;
    if (aInside != bInside) {
      // The edge crosses the plane: emit the crossing point (da and db have opposite signs,
      // so the denominator is nonzero and t lies in [0, 1]).
      const double t = da / (da - db);
      lambert.addVertex(a + t * (b - a));
    }
    if (bInside) lambert.addVertex(b);
    a = b;
    da = db;
  }
  // Lambert's sum is negative when the lit side faces x (see LambertSum::close); a polygon
  // seen from behind gives a positive sum and, being one-sided like pointKernel, contributes 0.
  const double formFactor = -lambert.close() / (2 * std::numbers::pi);
  return std::clamp(formFactor, 0.0, 1.0);
}

double discFormFactorEstimate(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, double sourceArea) {
  const Vec3 d = y - x;
  const double r2 = d.squaredNorm();
  if (!(r2 > 0) || !(sourceArea > 0)) return 0;
  // cosθx·cosθy = (nx·d)(−ny·d)/r²: no square root on this hot path (the power oracle calls it
  // at every level of every ray's descent).
  const double projX = nx.dot(d);
  const double projY = -ny.dot(d);
  if (projX <= 0 || projY <= 0) return 0;
  const double estimate = sourceArea * projX * projY / ((std::numbers::pi * r2 + sourceArea) * r2);
  return std::clamp(estimate, 0.0, 1.0);
}

double parallelRectanglesFormFactor(double a, double b, double c) {
  if (!(a > 0) || !(b > 0) || !(c > 0)) return 0;
  const double X = a / c;
  const double Y = b / c;
  const double X2 = X * X;
  const double Y2 = Y * Y;
  const double sX = std::sqrt(1 + X2);
  const double sY = std::sqrt(1 + Y2);
  const double bracket = 0.5 * std::log((1 + X2) * (1 + Y2) / (1 + X2 + Y2)) + X * sY * std::atan(X / sY) +
                         Y * sX * std::atan(Y / sX) - X * std::atan(X) - Y * std::atan(Y);
  return 2 / (std::numbers::pi * X * Y) * bracket;
}

double perpendicularRectanglesFormFactor(double w, double h, double l) {
  if (!(w > 0) || !(h > 0) || !(l > 0)) return 0;
  const double W = w / l;
  const double H = h / l;
  const double W2 = W * W;
  const double H2 = H * H;
  const double sum2 = W2 + H2;
  const double sWH = std::sqrt(sum2);
  // The logarithm of the product with its W²- and H²-th powers, taken term by term so large
  // aspect ratios cannot overflow the powers.
  const double logTerm = std::log((1 + W2) * (1 + H2) / (1 + sum2)) + W2 * std::log(W2 * (1 + sum2) / ((1 + W2) * sum2)) +
                         H2 * std::log(H2 * (1 + sum2) / ((1 + H2) * sum2));
  const double bracket = W * std::atan(1 / W) + H * std::atan(1 / H) - sWH * std::atan(1 / sWH) + 0.25 * logTerm;
  return bracket / (std::numbers::pi * W);
}

}  // namespace radmesh
