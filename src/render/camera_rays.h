// The pinhole camera's ray through any point of the image, shared by every image radmesh draws.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec.h"
#include "scene/scene.h"

namespace radmesh {

/// A camera's frame for a width × height image: the unit direction through image point (x, y),
/// x from the left and y from the top in pixels (pixel (i, j) spans [i, i + 1] × [j, j + 1]),
/// the vertical field of view spanning the height.
class PixelRays {
 public:
  PixelRays(const Camera& camera, int width, int height)
      : forward_(camera.direction.normalized()),
        right_(forward_.cross(camera.up).normalized()),
        up_(right_.cross(forward_)),
        tanHalf_(std::tan(camera.verticalFovDegrees * std::numbers::pi / 360.0)),
        aspect_(static_cast<double>(width) / height),
        width_(width),
        height_(height) {}

  Vec3 direction(double x, double y) const {
    const double u = (2.0 * x / width_ - 1.0) * tanHalf_ * aspect_;
    const double v = (1.0 - 2.0 * y / height_) * tanHalf_;
    return (forward_ + u * right_ + v * up_).normalized();
  }
  /// World size of one pixel per unit of distance along the ray (at the image centre).
  double footprintPerDistance() const { return 2.0 * tanHalf_ / height_; }

 private:
  Vec3 forward_, right_, up_;
  double tanHalf_, aspect_;
  int width_, height_;
};

}  // namespace radmesh
