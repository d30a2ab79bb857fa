#pragma once
/// @file
/// Posing a real hand on a placed grasp: which finger takes which contact, the palm pose and
/// joint angles that put every fingertip on its contact (the reach), the whole-hand
/// collision check, the pre-grasp and its approach, and the joint torques that hold the
/// planned forces. Frames: O the object's, B the hand's root link, P its palm link.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "geometry/clearance.h"
#include "planner/articulated_hand.h"
#include "planner/rejection.h"
#include "stability/contact.h"

namespace grasp::planner {

/// A posed hand: how a robot executes one grasp.
struct HandPosture {
  Eigen::Isometry3d X_OB{Eigen::Isometry3d::Identity()};  ///< root link in O.
  Eigen::Isometry3d X_OP{Eigen::Isometry3d::Identity()};  ///< palm link in O (the plan's hand_pose).
  Eigen::VectorXd x;  ///< the independent variables (ArticulatedHand::variables).
  Eigen::VectorXd q;  ///< every joint's position (rad or m; 0 for fixed joints), by joint index.
  std::vector<int> finger;  ///< the finger (index into ArticulatedHand::fingers) at each contact.
  /// Each contact's fingertip centre by forward kinematics (m, in O): the sphere's centre, or
  /// the pad's face centre.
  std::vector<Eigen::Vector3d> fingertip_centres;
  /// τ = Jᵀ f: each joint's torque (N·m, or N for a prismatic joint) holding the planned
  /// contact forces, by joint index (0 for fixed joints and joints no finger needs).
  Eigen::VectorXd joint_torques;
  /// Each contact's fingertip stiffness K_C (N/m, in O) from the joint servos at this posture
  /// (ArticulatedHand::FingertipStiffness() at the sphere's centre or at the contact on a pad);
  /// empty when the hand file gives no joint_stiffness.
  std::vector<Eigen::Matrix3d> fingertip_stiffness;
  /// The pre-grasp: the palm backed off along its approach by ArticulatedHand::retreat, the
  /// fingers opened toward ArticulatedHand::open.
  Eigen::Isometry3d pregrasp_X_OB{Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d pregrasp_X_OP{Eigen::Isometry3d::Identity()};
  Eigen::VectorXd pregrasp_x;
  Eigen::VectorXd pregrasp_q;
};

/// A posed link's collision bodies as triangles in O (m): what a viewer shows of the hand.
struct PosedLinkMesh {
  std::string link;
  geometry::TriangleMesh mesh;
};
/// Every link body of `hand` at (X_OB, x), one entry per body, named by its link. With
/// `pregrasp`, at the pre-grasp posture instead.
std::vector<PosedLinkMesh> PosedHandMeshes(const ArticulatedHand& hand, const HandPosture& posture, bool pregrasp = false);

namespace internal {

/// What posing needs, fixed for one plan.
struct PosingContext {
  const ArticulatedHand& hand;
  const geometry::ClearanceChecker& object;
  const geometry::SupportPlane* table{nullptr};  ///< optional.
  Eigen::Vector3d p_ref{Eigen::Vector3d::Zero()};  ///< the object's reference point (m, in O).
};

/// A start of the reach: the root link's pose, the variables, and the finger at each contact.
struct ReachStart {
  Eigen::Isometry3d X_OB{Eigen::Isometry3d::Identity()};
  Eigen::VectorXd x;
  std::vector<int> finger;
};

/// Tolerances of the reach (m): a fingertip centre (or a pad's plane) within kReachTolerance
/// of its target; a pad's normal within kPadAngleTolerance (rad) of the contact's.
inline constexpr double kReachTolerance = 1e-5;
inline constexpr double kPadAngleTolerance = 1e-3;
/// A pad whose normal cannot be made exactly opposite its contact's (two pads of a parallel
/// jaw on normals that are not quite parallel) is accepted up to this tilt (rad, 2.5°: the
/// planner's own normal tilt, GraspPlanRequest::max_normal_tilt_deg).
inline constexpr double kPadMaxTilt = 2.5 * M_PI / 180;

/// The reach's residual r at (X_OB, x) for fingers `finger` (one per contact), and its
/// Jacobian J over (ω, v, x): the palm perturbed as X_OB ← (Rot(ω) about X_OB's origin, then
/// translated by v) X_OB, the variables by x. Per sphere 3 rows (tip centre − target, m); per
/// pad 5: its plane's distance to the contact (m), its normal's components along two
/// tangents of the contact (times a 0.02 m weight), and how far the contact lies beyond 80 %
/// of the pad's half extents; per sphere with a contact cone (Finger::cone_cos) one more, how
/// far the contact's direction lies outside it (cos α + a · n̂ when positive, times 0.02 m).
/// What the solver drives to zero; exposed for the tests.
void ReachResidual(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                   const std::vector<int>& finger, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& x,
                   Eigen::VectorXd* r, Eigen::MatrixXd* J);

/// Poses the hand on `contacts` (a placed grasp, m, in O): for each of several starts (palm
/// directions from the contacts' plane and the object's reference point, rolls about it,
/// the preshape, fingers assigned to contacts by least distance), a projected
/// Levenberg–Marquardt solve over the palm pose (6) and the independent joint variables for
/// each fingertip on its contact (a sphere's centre at p + r n̂; a pad's face through p with
/// its normal -n̂ and p on the pad, a sphere's contact steered into its contact cone), within
/// the joint limits; each contact on its finger's collision surface (Finger::OnSurface); then
/// the checks, in this order: the links apart from each other (self_collision_pairs), above
/// the table, apart from the object except the bodies of each contact's tip link, which may
/// reach no deeper than kOnSurfaceTolerance along the contact's normal, the joint efforts,
/// the pre-grasp and the approach path. The first start that passes them all is the
/// posture. Returns std::nullopt and fills `out`, or the furthest check any start reached.
/// With `first`, that start is tried before the others (a posture that reached these
/// contacts already: a hand-first proposal's, hand_proposals.h).
std::optional<CandidateRejection> PoseHand(const std::vector<stability::Contact>& contacts,
                                           const PosingContext& ctx, HandPosture* out,
                                           const ReachStart* first = nullptr);

/// The reach alone (PoseHand()'s solve from one start): (X_OB, x) moved onto the contacts,
/// true when every fingertip is on its contact within the tolerances and on its finger's
/// collision surface.
bool SolveReach(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                const std::vector<int>& finger, Eigen::Isometry3d* X_OB, Eigen::VectorXd* x);

/// PoseHand()'s collision checks of one posture (with `check_self` links apart, then every link
/// above the table, then clear of the object; with `touching`, each contact's tip link may
/// reach kOnSurfaceTolerance into it): the first that fails, or std::nullopt.
std::optional<CandidateRejection> HandCollides(const PosingContext& ctx, const std::vector<stability::Contact>& contacts,
                                               const std::vector<int>& finger, const Eigen::Isometry3d& X_OB,
                                               const Eigen::VectorXd& x, bool touching, bool check_self = true);

}  // namespace internal
}  // namespace grasp::planner
