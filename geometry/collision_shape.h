#pragma once
/// @file
/// A rigid collision body of a robot link (a sphere, box, cylinder or triangle mesh, in its
/// own frame S, m) and the queries on posed bodies that a hand's collision check needs:
/// body against body (self-collision), against an object (ClearanceChecker::BodyHits())
/// and against a table (SupportPlane::BodyHits()). FCL stays inside the geometry module.

#include <Eigen/Geometry>
#include <memory>

#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

class CollisionShape {
 public:
  enum class Kind { kSphere, kBox, kCylinder, kMesh };
  /// Centred on S's origin. @throws std::invalid_argument for a size that is not finite and > 0.
  static CollisionShape Sphere(double radius);
  /// Edge lengths along S's x, y, z (m).
  static CollisionShape Box(const Eigen::Vector3d& size);
  /// Axis along S's z, centred (URDF's convention).
  static CollisionShape Cylinder(double radius, double length);
  /// The mesh's vertices in S (m); FCL BVH (RSS). @throws std::invalid_argument for an
  /// empty mesh.
  static CollisionShape Mesh(const TriangleMesh& mesh);

  Kind kind() const;
  /// The shape as triangles in S (a primitive tessellated), for export and for tests.
  const TriangleMesh& triangles() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit CollisionShape(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;  // immutable, shared by copies: thread-safe to query
};

/// Do two posed bodies intersect? X_a, X_b: their frames' poses in a common frame.
bool BodiesCollide(const CollisionShape& a, const Eigen::Isometry3d& X_a, const CollisionShape& b,
                   const Eigen::Isometry3d& X_b);

}  // namespace grasp::geometry
