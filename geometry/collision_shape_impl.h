#pragma once
/// @file
/// CollisionShape's FCL geometry: private to the geometry module's sources.

#include <fcl/fcl.h>

#include <memory>

#include "geometry/collision_shape.h"

namespace grasp::geometry {

struct CollisionShape::Impl {
  Kind kind{Kind::kSphere};
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  TriangleMesh triangles;
};

}  // namespace grasp::geometry
