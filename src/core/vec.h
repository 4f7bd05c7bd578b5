// Geometric vector types (Eigen) used across radmesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace radmesh {

/// A point or direction in world units (the scene file's units).
using Vec3 = Eigen::Vector3d;
/// A parameter-space point (u, v).
using Vec2 = Eigen::Vector2d;

}  // namespace radmesh
