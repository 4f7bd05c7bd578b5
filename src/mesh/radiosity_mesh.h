// RadiosityMesh: the scene's surfaces as an OpenMesh PolyMesh plus a regular 1-to-4 quadtree of
// elements over every input patch; splitting a leaf splits its OpenMesh face in place.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "core/rgb.h"
#include "core/vec.h"
#include "scene/scene.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// OpenMesh traits: double-precision points, so edge midpoints computed from either side are
/// bit-identical and T-vertices are shared exactly.
struct SurfaceMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
/// The half-edge mesh of all surfaces; one face per leaf element.
using SurfaceMesh = OpenMesh::PolyMesh_ArrayKernelT<SurfaceMeshTraits>;

/// Index of an element in the hierarchy. Elements 0..P-1 are the top elements of the P input
/// patches; the four children of an element have consecutive ids.
using ElementId = std::uint32_t;
inline constexpr ElementId kNoElement = std::numeric_limits<ElementId>::max();

/// Geometry and hierarchy of all elements, and the OpenMesh mesh of the leaves.
/// Not thread-safe for split(); every const member may be called from many threads at once.
class RadiosityMesh {
 public:
  /// Builds one face per patch. Patches sharing a corner index share the OpenMesh vertex; a
  /// patch that OpenMesh cannot attach (non-manifold) gets its own copies of its corners.
  explicit RadiosityMesh(const Scene& scene);

  const Scene& scene() const { return *scene_; }
  const SurfaceMesh& surface() const { return mesh_; }

  std::size_t elementCount() const { return patch_.size(); }
  std::size_t leafCount() const { return leafCount_; }
  std::size_t patchCount() const { return scene_->patches.size(); }

  ElementId topElement(std::uint32_t patch) const { return patch; }
  bool isLeaf(ElementId e) const { return firstChild_[e] == kNoElement; }
  /// First of the four consecutive children, kNoElement for a leaf.
  ElementId firstChild(ElementId e) const { return firstChild_[e]; }
  ElementId parent(ElementId e) const { return parent_[e]; }
  std::uint32_t patch(ElementId e) const { return patch_[e]; }
  int depth(ElementId e) const { return depth_[e]; }
  /// Area in world units².
  double area(ElementId e) const { return area_[e]; }
  int cornerCount(ElementId e) const { return scene_->patches[patch_[e]].cornerCount; }
  /// Corner k (counter-clockwise) of element e.
  Vec3 corner(ElementId e, int k) const;
  /// OpenMesh vertex index of corner k of element e.
  int cornerVertex(ElementId e, int k) const { return corners_[e][k]; }
  /// Area centroid, cached at creation (single precision: it only feeds oracle estimates).
  Vec3 centroid(ElementId e) const { return centroid_[e].cast<double>(); }
  /// Unit normal (the patch's).
  const Vec3& normal(ElementId e) const { return scene_->patches[patch_[e]].normal; }
  /// Reflectance and emission of the element's material.
  const Material& material(ElementId e) const;
  /// OpenMesh face of a leaf (invalid for an interior element).
  SurfaceMesh::FaceHandle face(ElementId e) const { return SurfaceMesh::FaceHandle(face_[e]); }
  /// Element a face belongs to.
  ElementId elementOfFace(SurfaceMesh::FaceHandle f) const { return mesh_.property(faceElement_, f); }

  /// The child of split element e that contains point p (p on e's plane, inside e; points
  /// outside are assigned to the nearest child). O(1).
  ElementId childContaining(ElementId e, const Vec3& p) const;
  /// Descends from e to the leaf containing p. O(depth).
  ElementId leafContaining(ElementId e, const Vec3& p) const;

  /// Point uniformly distributed by area on e, from two uniform numbers in [0, 1).
  Vec3 samplePoint(ElementId e, double u1, double u2) const;
  /// A quad's area share of its first triangle (c0, c1, c2), the split samplePoint uses; 1 for
  /// a triangle.
  double firstTriangleFraction(ElementId e) const { return firstTriangleFraction_[e]; }

  /// Area of the smallest of the four children split(e) would make, in world units²: area/4
  /// for a triangle (its children are congruent); for a quad, whose children differ (a
  /// trapezoid's smallest is down to half of area/4), computed from the corners.
  double smallestChildArea(ElementId e) const;
  /// Whether every child split(e) would make has at least `minArea` (world units²): area/4,
  /// the children's mean, is tested first, as it bounds the smallest from above for free.
  bool childrenAtLeast(ElementId e, double minArea) const {
    return area_[e] * 0.25 >= minArea && smallestChildArea(e) >= minArea;
  }

  /// Splits leaf e into four children (quads: at edge midpoints and centre; triangles: at edge
  /// midpoints) by splitting its OpenMesh face in place; reuses midpoint vertices a neighbour
  /// already made, so the mesh stays conforming. Returns the first child. Precondition: isLeaf(e).
  ElementId split(ElementId e);

  /// All leaves in id order (deterministic).
  std::vector<ElementId> leaves() const;

  /// Per-face radiosity property (linear), set from a per-element array (leaves are read).
  void storeRadiosity(std::span<const Rgb> radiosityByElement);
  /// Replaces the radiosity stored on face f (linear).
  void setFaceRadiosity(SurfaceMesh::FaceHandle f, const Rgb& radiosity) { mesh_.property(faceRadiosity_, f) = radiosity; }
  /// The leaf radiosity stored on face f.
  const Rgb& faceRadiosity(SurfaceMesh::FaceHandle f) const { return mesh_.property(faceRadiosity_, f); }

  /// Polygon mesh of the leaves with their stored radiosity, faces in OpenMesh face order and
  /// the OpenMesh vertices first, in index order. Vertex radiosity is `vertexRadiosity[v]` when
  /// given (one per OpenMesh vertex, e.g. from gatherVertexRadiosity()), else the area-weighted
  /// average of the leaf faces around the vertex (all on one surface). Conforming across surfaces
  /// (surface/conformity.h): every vertex position of another surface that lies on a face's
  /// edge is also a vertex of that face (appended after the OpenMesh vertices, radiosity
  /// interpolated along the edge on the face's own side), so no triangulation has a T-junction.
  ExportMesh toExportMesh(std::span<const Rgb> vertexRadiosity = {}) const;

  /// Stores on every face the mean of its displayed (Gouraud) radiosity, fanMean() of the same
  /// face of `polygons`, and puts the same value in polygons.faceRadiosity. Precondition:
  /// `polygons` is toExportMesh() of this mesh as it is (std::invalid_argument on a face-count
  /// mismatch). Cost O(face corners).
  void storeDisplayedMeans(ExportMesh& polygons);

  /// Approximate bytes held per leaf element (hierarchy arrays + OpenMesh), for the report.
  double bytesPerLeaf() const;

 private:
  using VertexHandle = SurfaceMesh::VertexHandle;
  using FaceHandle = SurfaceMesh::FaceHandle;
  using HalfedgeHandle = SurfaceMesh::HalfedgeHandle;

  ElementId addElement(std::uint32_t patch, ElementId parent, int depth, const std::array<VertexHandle, 4>& corners,
                       int cornerCount);
  /// Vertex at the midpoint of a→b on face f's boundary, creating it by an edge split if absent.
  VertexHandle midpointOnBoundary(FaceHandle f, VertexHandle a, VertexHandle b);
  HalfedgeHandle halfedgeInto(FaceHandle f, VertexHandle v) const;
  HalfedgeHandle halfedgeOutOf(FaceHandle f, VertexHandle v) const;
  /// Inserts the edge a–b across face f; both must be on f's boundary.
  void cutFace(FaceHandle f, VertexHandle a, VertexHandle b);
  Vec3 computeCentroid(ElementId e) const;
  double computeFirstTriangleFraction(ElementId e) const;
  /// Two planes that tell which child of a split element holds a point (see childContaining).
  struct ChildLocator {
    Vec3 plane[2];
    double offset[2];
  };
  ChildLocator makeLocator(ElementId e) const;
  double elementArea(const std::array<VertexHandle, 4>& corners, int cornerCount, const Vec3& normal) const;
  Vec3 point(VertexHandle v) const {
    const auto& p = mesh_.point(v);
    return {p[0], p[1], p[2]};
  }

  const Scene* scene_;
  SurfaceMesh mesh_;
  OpenMesh::FPropHandleT<ElementId> faceElement_;
  OpenMesh::FPropHandleT<Rgb> faceRadiosity_;

  // Element hierarchy, structure of arrays indexed by ElementId.
  std::vector<std::uint32_t> patch_;
  std::vector<ElementId> parent_;
  std::vector<ElementId> firstChild_;
  std::vector<int> face_;                    ///< OpenMesh face index of a leaf, -1 when split
  std::vector<std::array<int, 4>> corners_;  ///< OpenMesh vertex indices
  std::vector<std::uint8_t> depth_;
  std::vector<double> area_;
  std::vector<Eigen::Vector3f> centroid_;
  std::vector<double> firstTriangleFraction_;  ///< quads: area share of triangle (c0, c1, c2)
  std::vector<ChildLocator> locators_;         ///< per group of four children, in creation order
  std::size_t leafCount_ = 0;
};

}  // namespace radmesh
