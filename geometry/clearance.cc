#include "geometry/clearance.h"

#include "geometry/collision_shape_impl.h"

#include <fcl/fcl.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace grasp::geometry {
namespace {

/// The pose of an FCL capsule (centred, along its local z) for an axis from a to b.
fcl::Transform3d CapsulePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (a + b);
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 0.0) {
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  }
  return X;
}

fcl::Transform3d At(const Eigen::Vector3d& p) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = p;
  return X;
}

}  // namespace

struct ClearanceChecker::Fcl {
  std::shared_ptr<ObjectBvh> bvh;  // in O: every query's pose is in O
  // The object as an OBBRSS tree, built on the first query of a link mesh (BodyBvh).
  std::once_flag body_tree_once;
  std::shared_ptr<BodyBvh> body_tree;
  fcl::Sphered point{0.0};

  Placed Object() const { return {bvh.get(), fcl::Transform3d::Identity()}; }
  /// The object's tree to collide `body` with: the RSS tree, or for a link mesh the OBBRSS one.
  Placed TargetFor(const CollisionShape& body) {
    if (body.kind() != CollisionShape::Kind::kMesh) return Object();
    std::call_once(body_tree_once, [this] {
      body_tree = BuildBvh<BodyBvh>(std::vector<fcl::Vector3d>(bvh->vertices, bvh->vertices + bvh->num_vertices),
                                    std::vector<fcl::Triangle>(bvh->tri_indices, bvh->tri_indices + bvh->num_tris));
    });
    return {body_tree.get(), fcl::Transform3d::Identity()};
  }
};

ClearanceChecker::ClearanceChecker(const TriangleMesh& mesh) : fcl_(std::make_unique<Fcl>()) {
  fcl_->bvh = BuildBvh<ObjectBvh>(mesh);
  fcl_->point.computeLocalAABB();
}

ClearanceChecker::~ClearanceChecker() = default;

double ClearanceChecker::DistanceToSurface(const Eigen::Vector3d& p) const {
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(&fcl_->point, At(p), fcl_->bvh.get(), fcl::Transform3d::Identity(), request, result);
  return result.min_distance;
}

bool ClearanceChecker::FingertipPenetrates(const Eigen::Vector3d& p_OC, const Eigen::Vector3d& nhat, double r,
                                           double delta) const {
  const double bound = r - delta;
  if (!(bound > 0.0)) return false;  // a tip no larger than the tolerance cannot penetrate beyond it
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  // FCL keeps a preset result and prunes every bounding volume at least this far away; the
  // result only drops below the bound if some triangle is closer (checked against brute
  // force in clearance_test.cc, and on the 36 YCB meshes: no disagreement in 18000 queries).
  result.min_distance = bound;
  fcl::distance(&fcl_->point, At(p_OC + r * nhat), fcl_->bvh.get(), fcl::Transform3d::Identity(), request, result);
  return result.min_distance < bound;
}

bool ClearanceChecker::LinkHits(const Eigen::Vector3d& c_O, const Eigen::Vector3d& approach, double radius,
                                double length) const {
  const Eigen::Vector3d end = c_O + length * approach;
  const fcl::Capsuled capsule(radius, length);
  return Collide({&capsule, CapsulePose(c_O, end)}, fcl_->Object());
}

bool ClearanceChecker::BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const {
  return Collide({body.impl().fcl.get(), ToFcl(X_OS)}, fcl_->TargetFor(body));
}

std::vector<Eigen::Vector3d> ClearanceChecker::BodyContacts(const CollisionShape& body, const Eigen::Isometry3d& X_OS,
                                                              int max_contacts) const {
  const Placed target = fcl_->TargetFor(body);
  fcl::CollisionRequestd request(static_cast<std::size_t>(std::max(1, max_contacts)), /*enable_contact=*/true);
  fcl::CollisionResultd result;
  fcl::collide(body.impl().fcl.get(), ToFcl(X_OS), target.geometry, target.X, request, result);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < result.numContacts(); ++i) points.push_back(result.getContact(i).pos);
  return points;
}

struct SupportPlane::Fcl {
  std::unique_ptr<fcl::Halfspaced> table;  // in O
  Placed Table() const { return {table.get(), fcl::Transform3d::Identity()}; }
};

SupportPlane::SupportPlane(const Eigen::Vector3d& nhat, double offset) : fcl_(std::make_unique<Fcl>()) {
  if (!nhat.allFinite() || !std::isfinite(offset) || std::abs(nhat.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("support plane: normal must be a finite unit vector and the offset finite");
  }
  fcl_->table = std::make_unique<fcl::Halfspaced>(nhat, offset);
  fcl_->table->computeLocalAABB();
}

SupportPlane::~SupportPlane() = default;
SupportPlane::SupportPlane(SupportPlane&&) noexcept = default;

bool SupportPlane::SphereHits(const Eigen::Vector3d& centre, double radius) const {
  const fcl::Sphered sphere(radius);
  return Collide({&sphere, At(centre)}, fcl_->Table());
}

bool SupportPlane::CapsuleHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const {
  const fcl::Capsuled capsule(radius, (b - a).norm());
  return Collide({&capsule, CapsulePose(a, b)}, fcl_->Table());
}

bool SupportPlane::BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const {
  return Collide({body.impl().fcl.get(), ToFcl(X_OS)}, fcl_->Table());
}

}  // namespace grasp::geometry
