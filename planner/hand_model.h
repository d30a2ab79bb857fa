#pragma once
/// @file
/// The hand the planner places on an object: n spherical fingertips, each carried by a
/// finger link along its approach direction, with the seed's contact springs and a grip
/// force; and its limits (span, spacing, an optional table).

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>

namespace grasp::planner {

class ArticulatedHand;

/// An optional table the hand must stay above: the half-space nhat · x ≤ offset is solid
/// (nhat unit, pointing up, in O; offset m).
struct TablePlane {
  Eigen::Vector3d nhat{Eigen::Vector3d::UnitZ()};
  double offset{0.0};
};

/// The defaults that follow a changed fingertip: a link of 0.7 tip radii (thinner than the
/// tip it carries) and a spacing of 2.2 tip radii (two tips 0.2 r apart).
inline constexpr double kLinkRadiusInTipRadii = 0.7;
inline constexpr double kMinSpacingInTipRadii = 2.2;
/// The crease test looks this many fingertip radii around a contact. A convex crease falls
/// away from the tip, so only creases near the contact matter; the whole radius would
/// also flag smooth bodies thinner than the tip (a 9 mm marker under a 10 mm tip, whose
/// normals turn ±65° within 10 mm) as creased.
inline constexpr double kCreaseReachInTipRadii = 0.5;
/// The default largest finger force of ideal fingertips, in grip forces: 4 (20 N for the
/// default 5 N grip). Without a load the fingers' mean is the grip force and each presses
/// at least min_force_share of it, so no 3- or 4-finger grasp comes near it (at most 2.8
/// and 3.7 grip forces); a weight carried by pushing does.
inline constexpr double kMaxGripForceInGripForces = 4.0;

/// A hand of `fingers` identical fingers. Defaults suit a common three-finger hand. The
/// hand owns its geometry rules (FingertipCentre(), crease_reach(), and the defaults of
/// the link radius and the spacing, which follow the tip radius), so a library user and a
/// command-line user get the same hand from the same fields. A value: copies are independent
/// (the ArticulatedHand they point to is shared and immutable); one HandModel may be read by
/// many threads at once, as PlanGrasps() does.
struct HandModel {
  int fingers{3};  ///< 2 to 5.
  /// Fingertip sphere radius (m), > 0: the collision body, tangent to the object at the
  /// contact, centred at FingertipCentre().
  double tip_radius{0.010};
  /// Fingertip curvature κ_f for the spring model (1/m): default 1 / tip_radius (a
  /// sphere). A negative value models a cup of radius -1/κ_f; collisions are still
  /// checked with the tip_radius sphere.
  std::optional<double> tip_curvature;
  /// Contact spring stiffness [k_n, k_1, k_2] (N/m), each > 0 (k_1, k_2 along the object's
  /// principal directions).
  Eigen::Vector3d stiffness{1000.0, 1000.0, 1000.0};
  /// The grip force (N), > 0: the mean normal force of the fingers; the equilibrium force
  /// distribution is scaled to it.
  double grip_force{5.0};
  /// The largest normal force (N) one fingertip can press with, ≥ grip_force: a contact set
  /// whose balanced forces need more at any finger (a weight carried by pushing, say) is
  /// rejected ("over_max_grip_force"), and a plan whose weight no grasp carries within it ends
  /// with no_stable_grasp. Default kMaxGripForceInGripForces × grip_force for ideal
  /// fingertips. A URDF hand (`articulated`) is bounded by its joints' effort limits instead
  /// (τ = Jᵀ f, "hand_effort_limit"); for it this bound applies only where it is set.
  std::optional<double> max_grip_force;
  /// Finger link: a capsule of this radius (m) from the fingertip centre along the link
  /// axis (the contact's outward normal) for link_length (m). Below tip_radius (the link
  /// is thinner than the tip it carries); default kLinkRadiusInTipRadii × tip_radius.
  std::optional<double> link_radius;
  double link_length{0.10};
  /// Largest distance between two fingertip centres (m).
  double max_span{0.25};
  /// Smallest distance between two fingertip centres (m), ≥ 2 tip_radius; default
  /// kMinSpacingInTipRadii × tip_radius.
  std::optional<double> min_spacing;
  /// Coulomb friction coefficient μ ≥ 0, when the contacts have friction: the planner then
  /// also returns frictional grasps (forces inside the friction cones, ranked by H^r) and
  /// the Ferrari–Canny ε of every grasp.
  std::optional<double> friction;
  std::optional<TablePlane> table;
  /// A real hand (articulated_hand.h, from a URDF hand file): each grasp is then reached by
  /// posing it (palm pose and joint angles, whole-hand collision, pre-grasp, joint torques;
  /// hand_posing.h). The fields above describe its fingertips to the contact search
  /// (fingers, tip radius and curvature, the span it reaches); UrdfHandModel() sets them.
  std::shared_ptr<const ArticulatedHand> articulated;

  /// κ_f: tip_curvature, or 1 / tip_radius.
  double fingertip_curvature() const { return tip_curvature ? *tip_curvature : 1.0 / tip_radius; }
  /// The link radius in force (m).
  /// (The products are formed as r / 10 × 7 and r × 22 / 10, which round to 0.007 and 0.022
  /// for the default 0.01, as the fields read in a hand file.)
  double finger_link_radius() const { return link_radius ? *link_radius : tip_radius / 10 * (kLinkRadiusInTipRadii * 10); }
  /// The largest finger force in force (N): max_grip_force, its default for ideal fingertips,
  /// or +∞ for a URDF hand without one.
  double finger_force_limit() const {
    if (max_grip_force) return *max_grip_force;
    return articulated ? std::numeric_limits<double>::infinity() : kMaxGripForceInGripForces * grip_force;
  }
  /// The spacing in force (m).
  double min_tip_spacing() const { return min_spacing ? *min_spacing : tip_radius * (kMinSpacingInTipRadii * 10) / 10; }
  /// How far around a contact a crease rules it out (m): kCreaseReachInTipRadii × tip_radius.
  double crease_reach() const { return kCreaseReachInTipRadii * tip_radius; }
  /// The centre of the fingertip's collision sphere touching the object at p_OC (m, in O)
  /// with unit outward normal nhat_C: p_OC + tip_radius nhat_C. (The spring model's
  /// curvature centre p_OC + nhat_C / κ_f differs from it for a cup, κ_f < 0.)
  Eigen::Vector3d FingertipCentre(const Eigen::Vector3d& p_OC, const Eigen::Vector3d& nhat_C) const {
    return p_OC + tip_radius * nhat_C;
  }
};

/// Checks every field, the fingertip radius first, so that a radius in the wrong unit is
/// named rather than a field derived from it.
/// @throws std::invalid_argument naming the field and its value (e.g. "hand.fingers = 7:
///   must be 2 to 5").
void ValidateHand(const HandModel& hand);

}  // namespace grasp::planner
