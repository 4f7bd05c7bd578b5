// Ray caster for mesh images: fan triangles in one Embree scene (via Visibility), one closest hit per ray.
#include "render/render.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <thread>

#include "core/error.h"
#include "core/threads.h"
#include "render/camera_rays.h"
#include "surface/polygon_fan.h"
#include "visibility/visibility.h"

namespace radmesh {
namespace {

constexpr const char* kWhat = "render";

void check(const RenderMesh& m, const RenderOptions& o) {
  const ExportMesh& mesh = m.mesh;
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    throw InputError(kWhat, 0,
                     "image size " + std::to_string(o.width) + "x" + std::to_string(o.height) + " must be 1..16384 on each side");
  if (o.supersample < 1 || o.supersample > 8) throw InputError(kWhat, 0, "supersample must be 1..8");
  if (!(o.lineWidth > 0) || !std::isfinite(o.lineWidth)) throw InputError(kWhat, 0, "line width must be a finite number > 0");
  if (mesh.faceStart.empty() || mesh.faceStart.front() != 0 || mesh.faceStart.back() != mesh.faceVertices.size())
    throw InputError(kWhat, 0, "mesh face offsets are inconsistent");
  if (mesh.vertexRadiosity.size() != mesh.positions.size()) throw InputError(kWhat, 0, "mesh needs one radiosity per vertex");
  if (m.faceColour.size() != mesh.faceCount()) throw InputError(kWhat, 0, "mesh needs one colour per face");
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    if (mesh.faceStart[f + 1] < mesh.faceStart[f] + 3)
      throw InputError(kWhat, 0, "face " + std::to_string(f) + " has fewer than 3 vertices");
  }
  for (std::uint32_t v : mesh.faceVertices)
    if (v >= mesh.positions.size()) throw InputError(kWhat, 0, "face vertex index " + std::to_string(v) + " is out of range");
}

/// The fan triangulation handed to Embree (surface/polygon_fan.h: the triangles the exported
/// files hold), with the way back to each fan triangle's face.
struct FanScene {
  Scene scene;
  std::vector<PolygonFan> fans;  // per face
  std::vector<std::uint32_t> faceOfTriangle;
  std::vector<std::uint32_t> fanTriangleOfTriangle;  // k of fanTriangle(mesh, face, fan, k)
};

FanScene buildFan(const ExportMesh& mesh) {
  FanScene fan;
  Scene& s = fan.scene;
  s.name = "render mesh";
  s.materials.push_back(Material{"render", Rgb{}, Rgb{}});
  fan.fans = fansOf(mesh);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::size_t triangles = fanTriangleCount(mesh.faceStart[f + 1] - mesh.faceStart[f]);
    for (std::size_t k = 0; k < triangles; ++k) {
      const FanTriangle t = fanTriangle(mesh, f, fan.fans[f], k);
      const Vec3 cross = (t.position[1] - t.position[0]).cross(t.position[2] - t.position[0]);
      const double norm = cross.norm();
      // A zero-area fan triangle (repeated vertex) covers no pixel; Embree need not see it.
      if (!(norm > 0) || !std::isfinite(norm)) continue;
      Patch p;
      const auto first = static_cast<std::uint32_t>(s.positions.size());
      s.positions.insert(s.positions.end(), t.position.begin(), t.position.end());
      p.corners = {first, first + 1, first + 2, 0};
      p.cornerCount = 3;
      p.normal = cross / norm;
      p.area = 0.5 * norm;
      s.patches.push_back(p);
      fan.faceOfTriangle.push_back(static_cast<std::uint32_t>(f));
      fan.fanTriangleOfTriangle.push_back(static_cast<std::uint32_t>(k));
    }
  }
  return fan;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

Image render(const RenderMesh& m, const Camera& camera, const RenderOptions& o) {
  check(m, o);
  const ExportMesh& mesh = m.mesh;
  const FanScene fan = buildFan(mesh);
  const Visibility visibility(fan.scene);

  const PixelRays rays(camera, o.width, o.height);
  const double footprintPerDistance = rays.footprintPerDistance();
  const int n = o.supersample;

  // sRGB-encoded colour in [0,1]³ seen along one ray.
  auto shade = [&](const Vec3& direction) -> std::array<double, 3> {
    const SurfaceHit hit = visibility.closestHit(camera.position, direction, direction);
    if (!hit.valid() || !hit.frontFacing) return {0, 0, 0};
    const std::uint32_t f = fan.faceOfTriangle[hit.patch];
    if (o.mode == RenderMode::Wireframe) {
      const std::uint32_t begin = mesh.faceStart[f], end = mesh.faceStart[f + 1];
      double nearest = std::numeric_limits<double>::infinity();
      for (std::uint32_t i = begin; i < end; ++i) {
        nearest = std::min(nearest, segmentDistance(hit.point, mesh.positions[mesh.faceVertices[i]],
                                                    mesh.positions[mesh.faceVertices[i + 1 < end ? i + 1 : begin]]));
      }
      const auto& colour = nearest < 0.5 * o.lineWidth * footprintPerDistance * hit.distance ? o.lineColour : m.faceColour[f];
      return {colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0};
    }
    // Gouraud: the exported surface's interpolation in the fan triangle that was hit.
    const FanTriangle t = fanTriangle(mesh, f, fan.fans[f], fan.fanTriangleOfTriangle[hit.patch]);
    const Rgb radiosity = interpolate(t, hit.point, fan.scene.patches[hit.patch].normal);
    return m.display.toSrgb(radiosity);
  };

  Image image(o.width, o.height);
  std::atomic<int> nextRow{0};
  auto work = [&] {
    for (int y = nextRow++; y < o.height; y = nextRow++) {
      for (int x = 0; x < o.width; ++x) {
        std::array<double, 3> sum{0, 0, 0};
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const std::array<double, 3> colour = shade(rays.direction(x + (i + 0.5) / n, y + (j + 0.5) / n));
            for (int k = 0; k < 3; ++k) sum[k] += colour[k];
          }
        }
        const std::size_t pixel =
            (static_cast<std::size_t>(y) * static_cast<std::size_t>(o.width) + static_cast<std::size_t>(x)) * 3;
        for (int k = 0; k < 3; ++k)
          image.rgb[pixel + static_cast<std::size_t>(k)] =
              static_cast<std::uint8_t>(std::lround(std::clamp(sum[k] / (n * n), 0.0, 1.0) * 255.0));
      }
    }
  };
  const int threads = workerThreads(o.threads);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return image;
}

}  // namespace radmesh
