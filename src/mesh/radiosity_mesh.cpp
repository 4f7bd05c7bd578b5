// RadiosityMesh: builds the OpenMesh mesh from the scene and splits leaf faces in place.
#include "mesh/radiosity_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "surface/conformity.h"
#include "surface/polygon_fan.h"

namespace radmesh {

namespace {

Vec3 toVec3(const SurfaceMesh::Point& p) { return {p[0], p[1], p[2]}; }
SurfaceMesh::Point toPoint(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Midpoint computed the same way from both sides of an edge: IEEE addition is commutative,
// so (a + b) * 0.5 == (b + a) * 0.5 bit for bit, and neighbours agree on T-vertex positions.
SurfaceMesh::Point midpoint(const SurfaceMesh::Point& a, const SurfaceMesh::Point& b) { return (a + b) * 0.5; }

}  // namespace

RadiosityMesh::RadiosityMesh(const Scene& scene) : scene_(&scene) {
  mesh_.add_property(faceElement_, "radmesh:element");
  mesh_.add_property(faceRadiosity_, "radmesh:radiosity");

  std::vector<VertexHandle> shared(scene.positions.size());
  for (std::size_t i = 0; i < scene.positions.size(); ++i) shared[i] = mesh_.add_vertex(toPoint(scene.positions[i]));

  const std::size_t patchCount = scene.patches.size();
  patch_.reserve(patchCount * 2);
  for (std::uint32_t p = 0; p < patchCount; ++p) {
    const Patch& patch = scene.patches[p];
    std::array<VertexHandle, 4> corners;
    std::vector<VertexHandle> loop;
    for (int k = 0; k < patch.cornerCount; ++k) loop.push_back(corners[k] = shared[patch.corners[k]]);
    FaceHandle f = mesh_.add_face(loop);
    if (!f.is_valid()) {
      // OpenMesh refuses faces that would make the mesh non-manifold (e.g. two patches using
      // one edge in the same direction). Such a patch is its own surface: give it own corners.
      for (int k = 0; k < patch.cornerCount; ++k)
        loop[k] = corners[k] = mesh_.add_vertex(toPoint(scene.positions[patch.corners[k]]));
      f = mesh_.add_face(loop);
      if (!f.is_valid()) throw std::runtime_error("OpenMesh rejected patch " + std::to_string(p));
    }
    const ElementId e = addElement(p, kNoElement, 0, corners, patch.cornerCount);
    face_[e] = f.idx();
    mesh_.property(faceElement_, f) = e;
    mesh_.property(faceRadiosity_, f) = Rgb{};
  }
  leafCount_ = patchCount;
}

ElementId RadiosityMesh::addElement(std::uint32_t patch, ElementId parent, int depth, const std::array<VertexHandle, 4>& corners,
                                    int cornerCount) {
  const ElementId id = static_cast<ElementId>(patch_.size());
  patch_.push_back(patch);
  parent_.push_back(parent);
  firstChild_.push_back(kNoElement);
  face_.push_back(-1);
  corners_.push_back({corners[0].idx(), corners[1].idx(), corners[2].idx(), cornerCount == 4 ? corners[3].idx() : -1});
  depth_.push_back(static_cast<std::uint8_t>(depth));
  area_.push_back(elementArea(corners, cornerCount, scene_->patches[patch].normal));
  centroid_.push_back(computeCentroid(id).cast<float>());
  firstTriangleFraction_.push_back(computeFirstTriangleFraction(id));
  return id;
}

double RadiosityMesh::elementArea(const std::array<VertexHandle, 4>& corners, int cornerCount, const Vec3& normal) const {
  // Planar polygon area: half the normal component of the sum of corner cross products.
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < cornerCount; ++k) sum += point(corners[k]).cross(point(corners[(k + 1) % cornerCount]));
  return 0.5 * std::abs(sum.dot(normal));
}

Vec3 RadiosityMesh::corner(ElementId e, int k) const { return point(VertexHandle(corners_[e][k])); }

Vec3 RadiosityMesh::computeCentroid(ElementId e) const {
  const int n = cornerCount(e);
  if (n == 3) return (corner(e, 0) + corner(e, 1) + corner(e, 2)) / 3.0;
  // Area centroid of a planar quad: area-weighted centroids of its two triangles.
  const Vec3 a = corner(e, 0), b = corner(e, 1), c = corner(e, 2), d = corner(e, 3);
  const Vec3& nrm = normal(e);
  const double a1 = 0.5 * std::abs((b - a).cross(c - a).dot(nrm));
  const double a2 = 0.5 * std::abs((c - a).cross(d - a).dot(nrm));
  if (a1 + a2 <= 0) return (a + b + c + d) / 4.0;
  return ((a + b + c) * (a1 / 3.0) + (a + c + d) * (a2 / 3.0)) / (a1 + a2);
}

const Material& RadiosityMesh::material(ElementId e) const { return scene_->materials[scene_->patches[patch_[e]].material]; }

ElementId RadiosityMesh::childContaining(ElementId e, const Vec3& p) const {
  const ElementId first = firstChild_[e];
  const ChildLocator& locator = locators_[(first - patchCount()) / 4];
  const double s0 = locator.plane[0].dot(p) - locator.offset[0];
  const double s1 = locator.plane[1].dot(p) - locator.offset[1];
  if (cornerCount(e) == 3) {
    // s0, s1 are the barycentric weights of corners 0 and 1: a corner child holds the points
    // whose weight of its corner is at least 1/2; the rest belong to the centre child (3).
    if (s0 >= 0.5) return first + 0;
    if (s1 >= 0.5) return first + 1;
    if (1.0 - s0 - s1 >= 0.5) return first + 2;
    return first + 3;
  }
  // Quad: s0 > 0 on corner 0's side of the line m0–m2 (u < 1/2), s1 > 0 on corner 0's side
  // of m3–m1 (v < 1/2); children are 0:c0, 1:c1, 2:c2, 3:c3.
  if (s0 > 0) return first + (s1 > 0 ? 0 : 3);
  return first + (s1 > 0 ? 1 : 2);
}

RadiosityMesh::ChildLocator RadiosityMesh::makeLocator(ElementId e) const {
  // Each test is linear in p: n·((b − a) × (p − a)) = p·(n × (b − a)) − a·(n × (b − a)),
  // so it is stored as a plane (w, d) and evaluated with one dot product per descent step.
  ChildLocator locator;
  const Vec3& n = normal(e);
  if (cornerCount(e) == 3) {
    const Vec3 a = corner(e, 0), b = corner(e, 1), c = corner(e, 2);
    const double total = (b - a).cross(c - a).dot(n);
    // w0(p) = n·((b − p) × (c − p)) / total = [n·(b × c) + p·((b − c) × n)] / total, etc.
    locator.plane[0] = (b - c).cross(n) / total;
    locator.offset[0] = -n.dot(b.cross(c)) / total;
    locator.plane[1] = (c - a).cross(n) / total;
    locator.offset[1] = -n.dot(c.cross(a)) / total;
    return locator;
  }
  const Vec3 c0 = corner(e, 0), c1 = corner(e, 1), c2 = corner(e, 2), c3 = corner(e, 3);
  const Vec3 m0 = (c0 + c1) * 0.5, m1 = (c1 + c2) * 0.5, m2 = (c2 + c3) * 0.5, m3 = (c3 + c0) * 0.5;
  const Vec3 lines[2][2] = {{m0, m2}, {m3, m1}};
  for (int k = 0; k < 2; ++k) {
    Vec3 w = n.cross(lines[k][1] - lines[k][0]);
    double d = w.dot(lines[k][0]);
    if (w.dot(c0) - d < 0) {  // orient so that corner 0's side is positive
      w = -w;
      d = -d;
    }
    locator.plane[k] = w;
    locator.offset[k] = d;
  }
  return locator;
}

ElementId RadiosityMesh::leafContaining(ElementId e, const Vec3& p) const {
  while (!isLeaf(e)) e = childContaining(e, p);
  return e;
}

Vec3 RadiosityMesh::samplePoint(ElementId e, double u1, double u2) const {
  Vec3 a = corner(e, 0), b = corner(e, 1), c = corner(e, 2);
  if (cornerCount(e) == 4) {
    // Pick one of the two triangles (a,b,c), (a,c,d) in proportion to its area (the cached
    // fraction of the first), reusing u1.
    const double split = firstTriangleFraction_[e];
    if (u1 < split) {
      u1 = u1 / split;
    } else {
      u1 = (u1 - split) / (1.0 - split);
      b = c;
      c = corner(e, 3);
    }
    u1 = std::min(u1, 1.0 - 0x1.0p-53);
  }
  // Uniform point in a triangle (square-root parametrisation).
  const double s = std::sqrt(u1);
  return a * (1.0 - s) + b * (s * (1.0 - u2)) + c * (s * u2);
}

double RadiosityMesh::smallestChildArea(ElementId e) const {
  if (cornerCount(e) != 4) return area_[e] * 0.25;
  // Child k of split() is the quad (c_k, m_k, g, m_{k-1}), with m the edge midpoints and g the
  // corners' mean. A planar quad's area is |(p2 - p0) x (p3 - p1) . n| / 2, and here
  // p2 - p0 = g - c_k and p3 - p1 = m_{k-1} - m_k = (c_{k-1} - c_{k+1}) / 2.
  const std::array<Vec3, 4> c{corner(e, 0), corner(e, 1), corner(e, 2), corner(e, 3)};
  const Vec3 g = (c[0] + c[1] + c[2] + c[3]) * 0.25;
  const Vec3& n = normal(e);
  double smallest = area_[e];
  for (int k = 0; k < 4; ++k)
    smallest = std::min(smallest, std::abs((g - c[k]).cross(c[(k + 3) % 4] - c[(k + 1) % 4]).dot(n)) * 0.25);
  return smallest;
}

double RadiosityMesh::computeFirstTriangleFraction(ElementId e) const {
  if (cornerCount(e) != 4) return 1.0;
  const Vec3 a = corner(e, 0), b = corner(e, 1), c = corner(e, 2), d = corner(e, 3);
  const Vec3& n = normal(e);
  const double a1 = std::abs((b - a).cross(c - a).dot(n));
  const double a2 = std::abs((c - a).cross(d - a).dot(n));
  return a1 + a2 > 0 ? a1 / (a1 + a2) : 0.5;
}

SurfaceMesh::HalfedgeHandle RadiosityMesh::halfedgeInto(FaceHandle f, VertexHandle v) const {
  for (auto h : mesh_.fh_range(f))
    if (h.to() == v) return h;
  throw std::logic_error("vertex not on face boundary");
}

SurfaceMesh::HalfedgeHandle RadiosityMesh::halfedgeOutOf(FaceHandle f, VertexHandle v) const {
  for (auto h : mesh_.fh_range(f))
    if (h.from() == v) return h;
  throw std::logic_error("vertex not on face boundary");
}

SurfaceMesh::VertexHandle RadiosityMesh::midpointOnBoundary(FaceHandle f, VertexHandle a, VertexHandle b) {
  const SurfaceMesh::Point mid = midpoint(mesh_.point(a), mesh_.point(b));
  // Walk the boundary from a to b: a neighbour that split first left its midpoint here.
  HalfedgeHandle h = halfedgeOutOf(f, a);
  for (VertexHandle v = mesh_.to_vertex_handle(h); v != b; v = mesh_.to_vertex_handle(h)) {
    if (mesh_.point(v) == mid) return v;
    h = mesh_.next_halfedge_handle(h);
  }
  // No vertex at the midpoint: a-b must still be one edge (its neighbour is not finer).
  if (mesh_.from_vertex_handle(h) != a) throw std::logic_error("edge has T-vertices but no midpoint");
  const HalfedgeHandle direct = h;
  const VertexHandle m = mesh_.add_vertex(mid);
  mesh_.split_edge(mesh_.edge_handle(direct), m);
  return m;
}

void RadiosityMesh::cutFace(FaceHandle f, VertexHandle a, VertexHandle b) {
  // insert_edge(prev, next) joins to(prev) with from(next) across their common face.
  mesh_.insert_edge(halfedgeInto(f, a), halfedgeOutOf(f, b));
}

ElementId RadiosityMesh::split(ElementId e) {
  if (!isLeaf(e)) throw std::logic_error("split of an interior element");
  const FaceHandle f(face_[e]);
  const int n = cornerCount(e);
  std::array<VertexHandle, 4> c;
  for (int k = 0; k < n; ++k) c[k] = VertexHandle(corners_[e][k]);
  std::array<VertexHandle, 4> m;
  for (int k = 0; k < n; ++k) m[k] = midpointOnBoundary(f, c[k], c[(k + 1) % n]);

  const std::uint32_t p = patch_[e];
  const int d = depth_[e] + 1;
  std::array<FaceHandle, 4> faces;
  ElementId first = kNoElement;
  auto faceOf = [&](VertexHandle from, VertexHandle to) { return mesh_.face_handle(mesh_.find_halfedge(from, to)); };
  if (n == 4) {
    // Cut m0->m2 (the halfedge m0->m2 then bounds the c3/c0 half), split that edge at the
    // centre, then cut centre->m3 in the c3/c0 half and centre->m1 in the c1/c2 half.
    // cutFace(f, a, b) leaves the new halfedge a->b in the part that runs on from b.
    cutFace(f, m[0], m[2]);
    // The centre (c0+c1+c2+c3)/4 of a planar quad is the midpoint of m0-m2.
    const VertexHandle centre = mesh_.add_vertex(midpoint(mesh_.point(m[0]), mesh_.point(m[2])));
    mesh_.split_edge(mesh_.edge_handle(mesh_.find_halfedge(m[0], m[2])), centre);
    const FaceHandle half30 = faceOf(m[0], centre);
    const FaceHandle half12 = faceOf(centre, m[0]);
    cutFace(half30, centre, m[3]);
    cutFace(half12, centre, m[1]);
    faces = {faceOf(centre, m[3]), faceOf(m[1], centre), faceOf(centre, m[1]), faceOf(m[3], centre)};
    first = addElement(p, e, d, {c[0], m[0], centre, m[3]}, 4);
    addElement(p, e, d, {m[0], c[1], m[1], centre}, 4);
    addElement(p, e, d, {centre, m[1], c[2], m[2]}, 4);
    addElement(p, e, d, {m[3], centre, m[2], c[3]}, 4);
  } else {
    // Cut off the corners c0, c1, c2 in turn; what remains of f is the centre triangle.
    cutFace(f, m[0], m[2]);                   // m0->m2 bounds the c0 corner
    cutFace(faceOf(m[2], m[0]), m[1], m[0]);  // m1->m0 bounds the c1 corner
    cutFace(faceOf(m[0], m[1]), m[2], m[1]);  // m2->m1 bounds the c2 corner
    faces = {faceOf(m[0], m[2]), faceOf(m[1], m[0]), faceOf(m[2], m[1]), faceOf(m[1], m[2])};
    first = addElement(p, e, d, {c[0], m[0], m[2], VertexHandle()}, 3);
    addElement(p, e, d, {m[0], c[1], m[1], VertexHandle()}, 3);
    addElement(p, e, d, {m[2], m[1], c[2], VertexHandle()}, 3);
    addElement(p, e, d, {m[0], m[1], m[2], VertexHandle()}, 3);
  }
  const Rgb inherited = mesh_.property(faceRadiosity_, f);
  for (int k = 0; k < 4; ++k) {
    face_[first + k] = faces[k].idx();
    mesh_.property(faceElement_, faces[k]) = first + k;
    mesh_.property(faceRadiosity_, faces[k]) = inherited;
  }
  firstChild_[e] = first;
  locators_.push_back(makeLocator(e));  // children groups are created in order: group (first − P)/4
  face_[e] = -1;
  leafCount_ += 3;
  return first;
}

std::vector<ElementId> RadiosityMesh::leaves() const {
  std::vector<ElementId> result;
  result.reserve(leafCount_);
  for (ElementId e = 0; e < elementCount(); ++e)
    if (isLeaf(e)) result.push_back(e);
  return result;
}

void RadiosityMesh::storeRadiosity(std::span<const Rgb> radiosityByElement) {
  for (auto f : mesh_.faces()) mesh_.property(faceRadiosity_, f) = radiosityByElement[mesh_.property(faceElement_, f)];
}

ExportMesh RadiosityMesh::toExportMesh(std::span<const Rgb> vertexRadiosity) const {
  if (!vertexRadiosity.empty() && vertexRadiosity.size() != mesh_.n_vertices())
    throw std::invalid_argument("toExportMesh: " + std::to_string(vertexRadiosity.size()) + " vertex radiosities for " +
                                std::to_string(mesh_.n_vertices()) + " vertices");
  ExportMesh out;
  out.positions.reserve(mesh_.n_vertices());
  std::vector<Rgb> weighted(mesh_.n_vertices());
  std::vector<double> weight(mesh_.n_vertices(), 0.0);
  for (auto v : mesh_.vertices()) out.positions.push_back(toVec3(mesh_.point(v)));
  out.faceStart.reserve(mesh_.n_faces() + 1);
  out.faceRadiosity.reserve(mesh_.n_faces());
  for (auto f : mesh_.faces()) {
    const Rgb& b = mesh_.property(faceRadiosity_, f);
    const double a = area_[mesh_.property(faceElement_, f)];
    for (auto v : mesh_.fv_range(f)) {
      out.faceVertices.push_back(static_cast<std::uint32_t>(v.idx()));
      weighted[v.idx()] += b * a;
      weight[v.idx()] += a;
    }
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
    out.faceRadiosity.push_back(b);
  }
  if (!vertexRadiosity.empty()) {
    out.vertexRadiosity.assign(vertexRadiosity.begin(), vertexRadiosity.end());
  } else {
    out.vertexRadiosity.resize(mesh_.n_vertices());
    for (std::size_t v = 0; v < weight.size(); ++v)
      out.vertexRadiosity[v] = weight[v] > 0 ? weighted[v] * (1.0 / weight[v]) : Rgb{};
  }
  // Surfaces share no vertices, so a crease or material boundary is split at different points
  // on its two sides; give each side the other's points (colours interpolated on its own side).
  return conformed(out);
}

void RadiosityMesh::storeDisplayedMeans(ExportMesh& polygons) {
  if (polygons.faceCount() != mesh_.n_faces())
    throw std::invalid_argument("storeDisplayedMeans: " + std::to_string(polygons.faceCount()) + " faces for " +
                                std::to_string(mesh_.n_faces()));
  std::size_t i = 0;
  for (auto f : mesh_.faces()) {
    const Rgb mean = fanMean(polygons, i, fanOf(polygons, i));
    mesh_.property(faceRadiosity_, f) = mean;
    polygons.faceRadiosity[i++] = mean;
  }
}

double RadiosityMesh::bytesPerLeaf() const {
  const double hierarchy = static_cast<double>(elementCount()) *
                               (sizeof(std::uint32_t) + 2 * sizeof(ElementId) + sizeof(int) + sizeof(std::array<int, 4>) +
                                sizeof(std::uint8_t) + sizeof(double) + sizeof(Eigen::Vector3f) + sizeof(double)) +
                           static_cast<double>(locators_.size() * sizeof(ChildLocator));
  // OpenMesh ArrayKernel: a vertex holds its point and one halfedge handle, a halfedge its
  // next/prev/vertex/face handles, an edge two halfedges, a face one halfedge, plus status.
  const double openmesh = static_cast<double>(mesh_.n_vertices()) * (sizeof(SurfaceMesh::Point) + 4 + 4) +
                          static_cast<double>(mesh_.n_halfedges()) * (4 * 4 + 4) + static_cast<double>(mesh_.n_edges()) * 4 +
                          static_cast<double>(mesh_.n_faces()) * (4 + 4 + sizeof(ElementId) + sizeof(Rgb));
  return (hierarchy + openmesh) / static_cast<double>(std::max<std::size_t>(leafCount_, 1));
}

}  // namespace radmesh
