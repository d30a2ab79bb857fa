#pragma once
/// @file
/// CollisionShape's FCL geometry: private to the geometry module's sources.

// FCL's templates instantiated in float (the large-mesh trees) trip GCC 12's
// -Wmaybe-uninitialized inside FCL's own convexHalfspaceIntersect (a vertex it sets before
// use): silenced for FCL's headers only (clang has no such warning).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <fcl/fcl.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <memory>
#include <utility>
#include <vector>

#include "geometry/collision_shape.h"

namespace grasp::geometry {

/// FCL's bounding-volume tree of an object, in scalar S: RSS (rectangle swept spheres) nodes,
/// which answer the sphere distance queries the clearance checks make (OBB and AABB do not in
/// FCL 0.7) with smaller nodes than OBBRSS: the 1M-triangle plan's peak fell 966 -> 728 MiB
/// with identical plans (BENCHMARKS.md, issue 17). A node is 136 bytes in double, 72 in float
/// (ClearanceChecker uses float for large meshes).
template <typename S>
using ObjectBvh = fcl::BVHModel<fcl::RSS<S>>;
/// A link mesh's tree, and the object's for colliding with link meshes: OBBRSS. FCL 0.7 has
/// no oriented mesh-mesh traversal for RSS; its generic one copies both trees per query and
/// crashed refitting them (a Barrett plan on the mustard bottle).
using BodyBvh = fcl::BVHModel<fcl::OBBRSSd>;

/// The tree of these vertices (m) and triangles. FCL copies them into its own arrays; they
/// are freed before it builds the tree, the peak of preparing a large mesh.
template <typename Bvh>
std::shared_ptr<Bvh> BuildBvh(std::vector<fcl::Vector3<typename Bvh::S>> vertices,
                              std::vector<fcl::Triangle> triangles) {
  auto bvh = std::make_shared<Bvh>();
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, triangles);
  std::vector<fcl::Vector3<typename Bvh::S>>().swap(vertices);
  std::vector<fcl::Triangle>().swap(triangles);
  bvh->endModel();
  bvh->computeLocalAABB();  // here, once: FCL writes it into the shared tree otherwise (below)
  return bvh;
}

/// The tree of `mesh` (m, in its frame).
template <typename Bvh>
std::shared_ptr<Bvh> BuildBvh(const TriangleMesh& mesh) {
  using S = typename Bvh::S;
  std::vector<fcl::Vector3<S>> vertices(static_cast<std::size_t>(mesh.num_vertices()));
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) vertices[v] = mesh.V.row(v).transpose().template cast<S>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(mesh.num_faces()));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) triangles.emplace_back(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
  return BuildBvh<Bvh>(std::move(vertices), std::move(triangles));
}

/// An FCL geometry at a pose, for one query. The queries pass shared geometries to FCL's
/// (geometry, transform) overloads instead of wrapping them in fcl::CollisionObject: that
/// constructor recomputes the geometry's local AABB, a write into the shared geometry, so two
/// threads making objects of one shape race (ThreadSanitizer, scripts/test-tsan.sh).
template <typename S>
struct PlacedIn {
  const fcl::CollisionGeometry<S>* geometry;
  fcl::Transform3<S> X;
};
using Placed = PlacedIn<double>;

/// Yes or no: one contact is enough.
template <typename S>
bool Collide(const PlacedIn<S>& a, const PlacedIn<S>& b) {
  fcl::CollisionRequest<S> request;
  fcl::CollisionResult<S> result;
  fcl::collide(a.geometry, a.X, b.geometry, b.X, request, result);
  return result.isCollision();
}

inline fcl::Transform3d ToFcl(const Eigen::Isometry3d& X) { return fcl::Transform3d(X.matrix()); }

struct CollisionShape::Impl {
  Kind kind{Kind::kSphere};
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  /// A primitive's float twin, for an object tree in float (ClearanceChecker); null for a mesh.
  std::shared_ptr<fcl::CollisionGeometryf> fcl_float;
  TriangleMesh triangles;
  /// A sphere in S that holds the whole body: its centre (m) and radius (m).
  Eigen::Vector3d bound_centre{Eigen::Vector3d::Zero()};
  double bound_radius{0};
};

}  // namespace grasp::geometry
