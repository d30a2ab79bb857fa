#pragma once
/// @file
/// The hand the planner places on an object: n spherical fingertips, each carried by a
/// finger link along its approach direction, with the seed's contact springs and a grip
/// force; and its limits (span, spacing, an optional table).

#include <Eigen/Core>
#include <optional>

namespace grasp::planner {

/// An optional table the hand must stay above: the half-space nhat · x ≤ offset is solid
/// (nhat unit, pointing up, in O; offset m).
struct TablePlane {
  Eigen::Vector3d nhat{Eigen::Vector3d::UnitZ()};
  double offset{0.0};
};

/// A hand of `fingers` identical fingers. Defaults suit a common three-finger hand.
struct HandModel {
  int fingers{3};  ///< 2 to 5.
  /// Fingertip sphere radius (m), > 0: the collision body, tangent to the object at the
  /// contact, centred at p_OC + tip_radius nhat_C.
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
  /// Finger link: a capsule of this radius (m) from the fingertip centre along the
  /// approach direction (the contact's outward normal) for link_length (m). The radius
  /// must be below tip_radius (the link is thinner than the tip it carries).
  double link_radius{0.007};
  double link_length{0.10};
  /// Largest distance between two fingertip centres (m).
  double max_span{0.25};
  /// Smallest distance between two fingertip centres (m), ≥ 2 tip_radius.
  double min_spacing{0.022};
  /// Coulomb friction coefficient μ ≥ 0, when the contacts have friction: the planner then
  /// also returns frictional grasps (forces inside the friction cones, ranked by H^r) and
  /// the Ferrari–Canny ε of every grasp.
  std::optional<double> friction;
  std::optional<TablePlane> table;

  /// κ_f: tip_curvature, or 1 / tip_radius.
  double fingertip_curvature() const { return tip_curvature ? *tip_curvature : 1.0 / tip_radius; }
};

/// Checks every field.
/// @throws std::invalid_argument naming the field and its value (e.g. "hand.fingers = 7:
///   must be 2 to 5").
void ValidateHand(const HandModel& hand);

}  // namespace grasp::planner
