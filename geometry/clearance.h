#pragma once
/// @file
/// Whether a finger fits at a contact: FCL models of the object (BVHModel), the fingertip
/// (sphere), the finger link (capsule) and an optional table (half-space).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "geometry/collision_shape.h"
#include "geometry/triangle_mesh.h"

namespace grasp::geometry {

/// Clearance queries against one object; built once per mesh, const queries are
/// thread-safe.
class ClearanceChecker {
 public:
  /// Builds FCL's BVHModel<RSS> of the mesh (m, in O; the mesh is copied), and on the first
  /// query of a link mesh an OBBRSS one (FCL collides two meshes in one volume type only).
  /// A mesh of 100k triangles or more gets four trees in float, built in parallel: its
  /// distances are then exact to float's rounding (about 1e-8 m at 0.1 m), not double's.
  explicit ClearanceChecker(const TriangleMesh& mesh);
  ~ClearanceChecker();
  ClearanceChecker(const ClearanceChecker&) = delete;
  ClearanceChecker& operator=(const ClearanceChecker&) = delete;

  /// Distance from p (m, in O) to the object's surface (m), unsigned.
  double DistanceToSurface(const Eigen::Vector3d& p) const;

  /// Does the fingertip sphere of radius r (m) resting on the object at p_OC with outward
  /// normal nhat penetrate the object by more than delta (m) anywhere other than at its own
  /// tangent point? The sphere is centred at c = p_OC + r nhat; the answer is
  /// DistanceToSurface(c) < r - delta: its tangent point is at distance r and passes, and
  /// because c lies on the outward normal the object can only hold c if the normal ray
  /// re-enters it within distance t < r of p_OC, which leaves c within r - t of the surface.
  /// One FCL distance query of a point, started with r - delta as the best distance so far,
  /// so the BVH traversal prunes everything farther: a yes/no answer at half the cost of the
  /// exact distance, and a fraction of a sphere-mesh collision near tangency (which
  /// faceting also makes wrong).
  bool FingertipPenetrates(const Eigen::Vector3d& p_OC, const Eigen::Vector3d& nhat, double r, double delta) const;

  /// Does a finger link, a capsule of the given radius (m) whose axis runs from c_O (the
  /// fingertip centre) a length (m) along the unit direction approach (away from the
  /// object), hit the object? A link thinner than r - delta cannot touch the surface near
  /// its own fingertip once FingertipPenetrates() is false.
  bool LinkHits(const Eigen::Vector3d& c_O, const Eigen::Vector3d& approach, double radius, double length) const;

  /// Does a posed body (X_OS its frame's pose in O) touch or cut the object?
  bool BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const;

 private:
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;
};

/// An optional table: the half-space nhat · x ≤ offset (nhat unit, pointing up, m) is solid.
/// Immutable after construction; const queries are thread-safe.
class SupportPlane {
 public:
  /// @throws std::invalid_argument if nhat is not unit length or a number is not finite.
  SupportPlane(const Eigen::Vector3d& nhat, double offset);
  ~SupportPlane();
  SupportPlane(SupportPlane&&) noexcept;

  /// Does a sphere (centre, radius m) reach into the table?
  bool SphereHits(const Eigen::Vector3d& centre, double radius) const;
  /// Does a capsule (axis from a to b, radius m) reach into the table?
  bool CapsuleHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const;
  /// Does a posed body (X_OS its frame's pose in O) reach into the table?
  bool BodyHits(const CollisionShape& body, const Eigen::Isometry3d& X_OS) const;

 private:
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;
};

}  // namespace grasp::geometry
