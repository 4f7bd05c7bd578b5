// simplified(): the Decimater run, its display-colour module and the boundary locks.
#include "mesh/simplify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>

#include "surface/conformity.h"
#include "surface/export_mesh_check.h"
#include "surface/segment_points.h"

namespace radmesh {

namespace {

struct DecimationTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};
using DecimationMesh = OpenMesh::TriMesh_ArrayKernelT<DecimationTraits>;
using Point = DecimationMesh::Point;

/// A removed vertex: where it was and the linear display colour it showed there. Every
/// sample is kept in the current triangle that contains it, so each collapse is checked
/// against every vertex removed so far, not only the one it removes.
struct ColourSample {
  Point point;
  Point colour;
};

/// Position -> vertices there (several surfaces meet at one position along creases), for "is
/// a live vertex at this position".
class PositionIndex {
 public:
  explicit PositionIndex(const DecimationMesh& mesh) {
    for (auto v : mesh.vertices()) entries_.push_back({key(mesh.point(v)), v.idx()});
    std::sort(entries_.begin(), entries_.end());
  }
  /// Calls f(vertex index) for every vertex at exactly p.
  template <class F>
  void forEachAt(const Vec3& p, F&& f) const {
    const Key k{p.x(), p.y(), p.z()};
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(k, std::numeric_limits<int>::min()));
    for (; it != entries_.end() && it->first == k; ++it) f(it->second);
  }

 private:
  using Key = std::array<double, 3>;
  static Key key(const Point& p) { return {p[0], p[1], p[2]}; }
  std::vector<std::pair<Key, int>> entries_;
};

/// What the colour module needs besides the mesh.
struct ColourModuleSetup {
  OpenMesh::VPropHandleT<Point> colour;  ///< per vertex: linear display colour (DisplayMapping::toLinear)
  double tolerance = 1;                  ///< linear display levels (1/255 of white)
  double offPlane = 0;                   ///< world units
  double minHeight = 0;                  ///< world units
  const detail::SegmentPoints* positions = nullptr;
  const PositionIndex* index = nullptr;
};

/// Barycentric coordinates of q in triangle (a, b, c), measured in its plane (q is assumed on
/// or near it): signed areas of the sub-triangles over the triangle's, along its normal n.
std::array<double, 3> barycentric(const Point& q, const Point& a, const Point& b, const Point& c, const Point& n, double n2) {
  return {OpenMesh::dot(OpenMesh::cross(b - q, c - q), n) / n2, OpenMesh::dot(OpenMesh::cross(c - q, a - q), n) / n2,
          OpenMesh::dot(OpenMesh::cross(a - q, b - q), n) / n2};
}

/// The decimation's ranking module: the priority of collapsing v0 into v1 is the largest change
/// of displayed colour it causes at any removed vertex's position in v0's one-ring (v0's own
/// and every earlier one held by the ring's triangles), ILLEGAL above the tolerance. It also
/// vetoes what would break the output: v1 leaving the plane of a ring triangle, a ring triangle
/// flipping or becoming thinner than minHeight, and a new edge running through a live vertex
/// position (another surface's vertex there would become a T-junction).
template <class MeshT>
class ModDisplayColourT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModDisplayColourT, MeshT, DisplayColour);

  explicit ModDisplayColourT(MeshT& mesh) : Base(mesh, false) { mesh.add_property(samples_); }
  ~ModDisplayColourT() override { Base::mesh().remove_property(samples_); }

  void configure(const ColourModuleSetup& setup) { setup_ = setup; }
  double largestAccepted() const { return largest_; }

  float collapse_priority(const CollapseInfo& ci) override {
    const double error = evaluate(ci);
    return error < 0 ? float(Base::ILLEGAL_COLLAPSE) : static_cast<float>(error);
  }

  void preprocess_collapse(const CollapseInfo& ci) override {
    largest_ = std::max(largest_, evaluate(ci));
    MeshT& m = Base::mesh();
    pending_.clear();
    pending_.push_back({ci.p0, m.property(setup_.colour, ci.v0)});
    for (auto f : m.vf_range(ci.v0)) {
      auto& held = m.property(samples_, f);
      pending_.insert(pending_.end(), held.begin(), held.end());
      held.clear();
    }
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    MeshT& m = Base::mesh();
    // Each sample to the triangle around v1 that contains it (the largest smallest barycentric
    // coordinate, so one on a shared edge goes to one of its two triangles deterministically).
    for (const ColourSample& s : pending_) {
      typename MeshT::FaceHandle best;
      double bestMargin = -std::numeric_limits<double>::infinity();
      for (auto f : m.vf_range(ci.v1)) {
        std::array<Point, 3> p;
        int k = 0;
        for (auto v : m.fv_range(f)) p[k++] = m.point(v);
        const Point n = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
        const auto w = barycentric(s.point, p[0], p[1], p[2], n, OpenMesh::dot(n, n));
        const double margin = std::min({w[0], w[1], w[2]});
        if (margin > bestMargin) bestMargin = margin, best = f;
      }
      if (best.is_valid()) m.property(samples_, best).push_back(s);
    }
    pending_.clear();
  }

 private:
  /// The collapse's colour change (>= 0), or -1 when it must not happen.
  double evaluate(const CollapseInfo& ci) {
    const MeshT& m = Base::mesh();
    ring_.clear();
    for (auto f : m.vf_range(ci.v0)) {
      if (f == ci.fl || f == ci.fr) continue;  // these two vanish
      Triangle t;
      int k = 0;
      std::array<Point, 3> old;
      for (auto v : m.fv_range(f)) {
        old[k] = m.point(v);
        t.vertex[k] = v == ci.v0 ? ci.v1 : v;
        t.point[k] = v == ci.v0 ? ci.p1 : old[k];
        ++k;
      }
      const Point oldNormal = OpenMesh::cross(old[1] - old[0], old[2] - old[0]);
      const double oldLength = oldNormal.norm();
      if (!(oldLength > 0)) return -1;
      // v1 must stay in this triangle's plane: the surface is planar, so the collapse moves
      // nothing off it.
      if (std::abs(OpenMesh::dot(oldNormal, ci.p1 - old[0])) / oldLength > setup_.offPlane) return -1;
      t.normal = OpenMesh::cross(t.point[1] - t.point[0], t.point[2] - t.point[0]);
      t.normal2 = OpenMesh::dot(t.normal, t.normal);
      if (!(OpenMesh::dot(t.normal, oldNormal) > 0)) return -1;  // flipped (or degenerate)
      const double longest =
          std::max({(t.point[1] - t.point[0]).norm(), (t.point[2] - t.point[1]).norm(), (t.point[0] - t.point[2]).norm()});
      if (!(std::sqrt(t.normal2) / longest > setup_.minHeight)) return -1;  // a sliver: height below minHeight
      ring_.push_back(t);
    }
    if (ring_.empty()) return -1;

    double largest = 0;
    auto change = [&](const ColourSample& s) {
      const Triangle* in = nullptr;
      std::array<double, 3> weights{};
      double bestMargin = -std::numeric_limits<double>::infinity();
      for (const Triangle& t : ring_) {
        const auto w = barycentric(s.point, t.point[0], t.point[1], t.point[2], t.normal, t.normal2);
        const double margin = std::min({w[0], w[1], w[2]});
        if (margin > bestMargin) bestMargin = margin, in = &t, weights = w;
      }
      // The ring's triangles tile the same polygon before and after an unflipped collapse, so
      // every sample is inside one of them; the margin only absorbs rounding.
      if (!(bestMargin > -1e-7)) return -1.0;
      // What a GPU interpolates: the corners' linear display values (glTF's COLOR_0), compared
      // with the sample's own in 1/255 of display white. Linear, not sRGB-encoded: the sRGB toe
      // (slope 12.92) would make one linear level up to 13 in deep shadow, where the vertex
      // gather's noise then blocks every collapse though the picture hardly changes (measured on
      // the Cornell box: at equal Gouraud error the sRGB measure kept 20-25 % more triangles).
      Point shown(0, 0, 0);
      for (int k = 0; k < 3; ++k) shown += weights[k] * m.property(setup_.colour, in->vertex[k]);
      double worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, 255 * std::abs(shown[c] - s.colour[c]));
      return worst;
    };
    auto account = [&](const ColourSample& s) {
      const double c = change(s);
      if (c < 0 || c > setup_.tolerance) return false;
      largest = std::max(largest, c);
      return true;
    };
    if (!account({ci.p0, m.property(setup_.colour, ci.v0)})) return -1;
    for (auto f : m.vf_range(ci.v0))
      for (const ColourSample& s : m.property(samples_, f))
        if (!account(s)) return -1;

    // New edges v1-w (w a neighbour of v0 not yet joined to v1) must not run through a live
    // vertex: another surface's vertex there (a block's corner on the floor) would become a
    // T-junction, one of this surface's an overlap.
    for (auto w : m.vv_range(ci.v0)) {
      if (w == ci.v1 || m.find_halfedge(ci.v1, w).is_valid()) continue;
      const Point& pw = m.point(w);
      for (const auto& [t, p] : setup_.positions->inside(Vec3(ci.p1[0], ci.p1[1], ci.p1[2]), Vec3(pw[0], pw[1], pw[2]))) {
        bool live = false;
        setup_.index->forEachAt(p, [&](int v) {
          const auto vh = m.vertex_handle(static_cast<unsigned>(v));
          if (vh != ci.v0 && !m.status(vh).deleted() && !m.is_isolated(vh)) live = true;
        });
        if (live) return -1;
      }
    }
    return largest;
  }

  struct Triangle {
    std::array<typename MeshT::VertexHandle, 3> vertex;
    std::array<Point, 3> point;
    Point normal;
    double normal2 = 0;
  };

  OpenMesh::FPropHandleT<std::vector<ColourSample>> samples_;
  ColourModuleSetup setup_;
  std::vector<Triangle> ring_;         // scratch of evaluate(), kept to avoid allocating
  std::vector<ColourSample> pending_;  // the samples of the collapse under way
  double largest_ = 0;
};

/// Union-find root with path halving.
std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

SimplifiedMesh simplified(const ExportMesh& in, const SimplifyOptions& options, SimplifyStats* stats) {
  detail::checkExportMesh(in, "simplified", std::numeric_limits<std::uint32_t>::max());
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
    throw std::invalid_argument("simplified: the tolerance must be a finite number > 0, got " +
                                std::to_string(options.tolerance));
  if (!in.lightmapUv.empty()) throw std::invalid_argument("simplified: a mesh with lightmap UVs cannot be simplified");
  for (std::size_t f = 0; f < in.faceCount(); ++f)
    if (in.faceStart[f + 1] - in.faceStart[f] != 3)
      throw std::invalid_argument("simplified: face " + std::to_string(f) + " is not a triangle (triangulate first)");

  SimplifiedMesh out;
  SimplifyStats counted;
  counted.trianglesBefore = in.faceCount();
  counted.verticesBefore = in.positions.size();
  if (in.positions.empty()) {
    out.mesh = in;
    if (stats) *stats = counted;
    return out;
  }
  Vec3 lo = in.positions[0], hi = in.positions[0];
  for (const Vec3& p : in.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm();

  // Surfaces: triangles joined by shared vertex indices (surfaces meeting at a crease share
  // positions, not indices).
  std::vector<std::uint32_t> parent(in.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t f = 0; f < in.faceCount(); ++f) {
    const std::uint32_t* c = in.faceVertices.data() + 3 * f;
    parent[root(parent, c[1])] = root(parent, c[0]);
    parent[root(parent, c[2])] = root(parent, c[0]);
  }
  std::vector<std::uint32_t> surfaceOfRoot(in.positions.size(), std::numeric_limits<std::uint32_t>::max());
  std::uint32_t surfaces = 0;
  out.inputTriangleSurface.resize(in.faceCount());
  for (std::size_t f = 0; f < in.faceCount(); ++f) {
    std::uint32_t& s = surfaceOfRoot[root(parent, in.faceVertices[3 * f])];
    if (s == std::numeric_limits<std::uint32_t>::max()) s = surfaces++;
    out.inputTriangleSurface[f] = s;
  }

  DecimationMesh mesh;
  std::vector<std::uint32_t> source(in.positions.size());
  std::iota(source.begin(), source.end(), 0u);
  for (const Vec3& p : in.positions) mesh.add_vertex(Point(p.x(), p.y(), p.z()));
  for (std::size_t f = 0; f < in.faceCount(); ++f) {
    std::array<DecimationMesh::VertexHandle, 3> corners;
    for (int k = 0; k < 3; ++k) corners[k] = mesh.vertex_handle(in.faceVertices[3 * f + k]);
    if (mesh.add_face(corners[0], corners[1], corners[2]).is_valid()) continue;
    // A triangle OpenMesh cannot attach without making the mesh non-manifold gets its own
    // copies of its corners: they are boundary vertices, hence locked, so it is kept as it is.
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = in.positions[in.faceVertices[3 * f + k]];
      corners[k] = mesh.add_vertex(Point(p.x(), p.y(), p.z()));
      source.push_back(in.faceVertices[3 * f + k]);
    }
    if (!mesh.add_face(corners[0], corners[1], corners[2]).is_valid())
      throw std::runtime_error("simplified: OpenMesh rejected triangle " + std::to_string(f));
  }
  mesh.update_face_normals();

  // The colour every vertex shows, and the locks: a vertex on a surface boundary stays.
  OpenMesh::VPropHandleT<Point> colour;
  mesh.add_property(colour);
  for (auto v : mesh.vertices()) {
    const auto linear = options.display.toLinear(in.vertexRadiosity[source[v.idx()]]);
    mesh.property(colour, v) = Point(linear[0], linear[1], linear[2]);
    if (mesh.is_boundary(v)) {
      mesh.status(v).set_locked(true);
      ++counted.lockedVertices;
    }
  }

  const ConformityOptions conformity;
  const detail::SegmentPoints positions(in.positions, options.onEdge, conformity.atEnd);
  const PositionIndex index(mesh);
  double largest = 0;
  {
    OpenMesh::Decimater::DecimaterT<DecimationMesh> decimater(mesh);
    ModDisplayColourT<DecimationMesh>::Handle colourModule;
    OpenMesh::Decimater::ModNormalFlippingT<DecimationMesh>::Handle flipping;
    decimater.add(colourModule);
    decimater.add(flipping);
    decimater.module(colourModule)
        .configure({colour, options.tolerance, options.offPlane * diagonal, options.onEdge * diagonal, &positions, &index});
    // Planar surfaces: a triangle turns by 0 or flips by 180°; any bound in between catches it.
    decimater.module(flipping).set_max_normal_deviation(60.0);
    if (!decimater.initialize()) throw std::logic_error("simplified: the decimater did not initialise");
    decimater.decimate();
    largest = decimater.module(colourModule).largestAccepted();
  }

  // The survivors in input order, faces in OpenMesh order: deterministic.
  std::vector<std::uint32_t> outIndex(mesh.n_vertices(), std::numeric_limits<std::uint32_t>::max());
  for (auto v : mesh.vertices()) {
    if (mesh.is_isolated(v)) continue;
    outIndex[v.idx()] = static_cast<std::uint32_t>(out.mesh.positions.size());
    out.mesh.positions.push_back(in.positions[source[v.idx()]]);
    out.mesh.vertexRadiosity.push_back(in.vertexRadiosity[source[v.idx()]]);
    out.sourceVertex.push_back(source[v.idx()]);
  }
  std::vector<std::uint32_t> surfaceOfVertex(mesh.n_vertices());
  for (std::size_t f = 0; f < in.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) surfaceOfVertex[in.faceVertices[3 * f + k]] = out.inputTriangleSurface[f];
  for (std::size_t v = in.positions.size(); v < mesh.n_vertices(); ++v) surfaceOfVertex[v] = surfaceOfVertex[source[v]];
  for (auto f : mesh.faces()) {
    Rgb mean;
    std::uint32_t surface = 0;
    for (auto v : mesh.fv_range(f)) {
      out.mesh.faceVertices.push_back(outIndex[v.idx()]);
      mean += in.vertexRadiosity[source[v.idx()]];
      surface = surfaceOfVertex[v.idx()];
    }
    out.mesh.faceStart.push_back(static_cast<std::uint32_t>(out.mesh.faceVertices.size()));
    out.mesh.faceRadiosity.push_back(mean * (1.0 / 3.0));
    out.triangleSurface.push_back(surface);
  }
  counted.trianglesAfter = out.mesh.faceCount();
  counted.verticesAfter = out.mesh.positions.size();
  counted.largestColourChange = largest;
  if (stats) *stats = counted;
  return out;
}

}  // namespace radmesh
