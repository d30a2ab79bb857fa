#pragma once
/// @file
/// An independent re-check of a posed hand against the object, for the tests and for
/// tests/tools/hand_recheck_main.cc: the test's own URDF walk (tinyxml2, not urdfdom; its
/// own rpy and joint motion), every link's collision surface sampled densely, and the exact
/// signed distance of each sample to the object mesh (the test's own point-triangle distance
/// and ray-parity inside test; no FCL). Frames: O the object's, B the hand's root link, L a
/// link's, S a collision body's.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "planner/articulated_hand.h"

namespace grasp::planner::test {

/// The test's own URDF walk: joints by child link, poses composed from the root.
class UrdfWalk {
 public:
  struct Joint {
    std::string name, type, parent, child, mimic;
    Eigen::Isometry3d origin{Eigen::Isometry3d::Identity()};
    Eigen::Vector3d axis{1, 0, 0};
    double lower{0}, upper{0}, effort{0}, multiplier{1}, offset{0};
  };
  /// Reads the URDF at `path`. @throws std::runtime_error when it does not parse.
  explicit UrdfWalk(const std::string& path);
  const std::vector<Joint>& joints() const { return joints_; }
  /// The link's pose in the root frame B for named joint values (absent: 0).
  Eigen::Isometry3d Pose(const std::string& link, const std::map<std::string, double>& q) const;
  /// The joint's axis and origin (in B) at q.
  void Axis(const std::string& joint, const std::map<std::string, double>& q, Eigen::Vector3d* a,
            Eigen::Vector3d* o) const;

 private:
  std::vector<Joint> joints_;
  std::map<std::string, std::size_t> by_child_;
};

/// Exact signed distance to a closed triangle mesh (m, in O): a uniform grid of the
/// triangles' boxes for the distance, columns of triangles along z for the inside test (the
/// parity of a +z ray's crossings).
class SignedDistance {
 public:
  explicit SignedDistance(const geometry::TriangleMesh& mesh);
  /// Is p inside the mesh?
  bool Inside(const Eigen::Vector3d& p) const;
  /// The unsigned distance from p to the surface, exact when below `cap` (m); `cap` otherwise.
  double Distance(const Eigen::Vector3d& p, double cap) const;
  /// How deep p lies inside the object (m, capped at `cap`); 0 when outside.
  double Depth(const Eigen::Vector3d& p, double cap = 0.02) const { return Inside(p) ? Distance(p, cap) : 0.0; }
  const Eigen::AlignedBox3d& box() const { return box_; }

 private:
  std::vector<int> Cell(const Eigen::Vector3d& p) const;
  const geometry::TriangleMesh& mesh_;
  Eigen::AlignedBox3d box_;
  double h_{0.003};  ///< grid cell (m).
  Eigen::Vector3i n_{0, 0, 0};
  std::vector<std::vector<int>> cells_;    ///< 3D cells → faces.
  std::vector<std::vector<int>> columns_;  ///< xy columns → faces.
};

/// Points on every collision body of every link, in that link's frame L (m), about
/// `spacing` apart (a triangle's corners, edges and inside; a sphere primitive's points on
/// the sphere itself, not on its tessellation).
struct SampledHand {
  std::vector<std::vector<Eigen::Vector3d>> p_L;  ///< by link index.
  SampledHand(const ArticulatedHand& hand, double spacing);
};

/// A hand grasp as a plan reports it.
struct PlannedHandGrasp {
  Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};  ///< hand_pose: the palm in O.
  std::map<std::string, double> q;                          ///< joint_positions.
  std::vector<Eigen::Vector3d> p_OC;                        ///< contact positions (m, in O).
  std::vector<std::string> finger_links;                    ///< the tip link at each contact.
};

/// What the re-check finds.
struct HandClearance {
  /// Each link's deepest sample inside the object (m; 0 when none is inside), where it lies
  /// (in O), and its distance to the nearest contact of the finger whose rigid body the
  /// link belongs to (or to the nearest contact when it carries none).
  struct LinkDepth {
    std::string link;
    bool carries_contact{false};
    double depth{0};
    Eigen::Vector3d where{Eigen::Vector3d::Zero()};
    double from_contact{0};
  };
  std::vector<LinkDepth> links;
  /// Each contact's distance to its finger's collision surface (m): the posed bodies of the
  /// tip link and the links fixed to it.
  std::vector<double> contact_off_surface;
  double deepest() const;
};

/// Re-checks one posed grasp: FK by `walk` at the reported joints, every sample's depth, and
/// each contact's distance to its finger's surface. @throws std::runtime_error for a finger
/// link the hand has not.
HandClearance RecheckHandGrasp(const ArticulatedHand& hand, const UrdfWalk& walk, const SampledHand& samples,
                               const SignedDistance& object, const PlannedHandGrasp& grasp);

}  // namespace grasp::planner::test
