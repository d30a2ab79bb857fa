#pragma once
/// @file
/// The whole stability analysis of one grasp: equilibrium residual, the frictionless
/// stiffness H^s with the slip condition, the rolling stiffness H^r, their difference H^d,
/// eigen-analysis, verdict, and the stable grip-force range with its optimum.

#include <optional>
#include <string>
#include <vector>

#include "stability/contact.h"
#include "stability/grip_force.h"
#include "stability/modal_analysis.h"

namespace grasp::stability {

/// A contact force is normal when its tangential part is at most this fraction of its size.
inline constexpr double kNormalForceTolerance = 1e-6;
/// Equilibrium: |Σ f| ≤ this × Σ|f_i| and |Σ m| ≤ this × L Σ|f_i| (assumption A2).
inline constexpr double kEquilibriumTolerance = 1e-6;

struct GraspAnalysisOptions {
  /// Characteristic length L (m) for the ranking value; default CalcCharacteristicLength().
  std::optional<double> characteristic_length;
  /// A constant load on the object (its weight at its centre of mass). The equilibrium then
  /// includes it, both Hessians gain its term (CalcLoadStiffness()), the grip-force scan scales
  /// the internal share of the forces only (SplitContactForces()), and the load capacity is
  /// reported.
  std::optional<ExternalLoad> load;
  /// Friction coefficient for the load capacity of the frictional forces (their cones);
  /// without it only pushing is required.
  std::optional<double> friction;
  bool analyze_grip_force{true};
  ForceScaleSearch force_search;
  /// The largest normal force one contact can press with (N; a hand's max_grip_force): the
  /// grip-force scan stops at the scale where the first contact reaches it
  /// (ForceScaleAnalysis::hand_limit_scale), so the ranges and the optimum are forces the
  /// hand can apply. None: the search's own top (10⁶ × the given forces).
  std::optional<double> max_normal_force;
  /// A bound on the force scale itself from the caller (e.g. a real hand's joint efforts:
  /// every |τ_j(s)| = s |τ_j| ≤ effort_j without a load); the scan stops at the smaller of it
  /// and max_normal_force's scale.
  std::optional<double> max_force_scale;
};

enum class Verdict {
  kStableWithOrWithoutFriction,  ///< H^s ≻ 0 and Eq. 21 holds at every contact.
  kStableWithFriction,           ///< only H^r ≻ 0.
  kUnstable,
};

/// "stable with or without friction", "stable with friction" or "unstable".
const char* ToString(Verdict verdict);

/// Eq. 21 at one contact: the margins k_y - f_x κ'_b (d1) and k_z - f_x κ'_a (d2), N/m. With a
/// coupled stiffness these are the diagonal of the 2×2 margin k_tt - f_x diag(κ'), and
/// margin_min its smallest eigenvalue, which decides.
struct SlipCheck {
  double margin_d1{0};
  double margin_d2{0};
  double margin_min{0};
  bool holds{true};
};

/// One stiffness model.
struct ModelAnalysis {
  /// The frictionless model is defined only for normal contact forces.
  bool defined{false};
  std::string undefined_reason;
  /// The Hessian is finite: false when a slip margin of Eq. 21 is exactly zero (H_kt is
  /// then infinite) or the inputs overflow double precision.
  bool hessian_finite{false};
  Matrix6d hessian{Matrix6d::Zero()};  ///< raw SI about p_ref, translation first.
  ModalAnalysis modes;  ///< valid when defined && hessian_finite.
  /// H ≻ 0 (all six modes) and, for H^s, Eq. 21 at every contact. Never true for collinear
  /// contacts, whose spin about their line has zero stiffness.
  bool stable{false};
  /// As `stable` but on the ranked modes: for collinear contacts, all but the spin.
  bool stable_excluding_spin{false};
  /// modes.ranking_value, or -∞ when a contact violates Eq. 21 (the seed: λ(H^s) = -∞).
  double ranking_value{0};
  ForceScaleAnalysis grip;  ///< force-scale analysis (when requested).
  /// The grip force (mean normal force, N) at force scale s is grip_at_zero + s grip_per_scale:
  /// s × the grip force without a load; with one, the load share's mean normal force plus s ×
  /// the internal share's.
  double grip_at_zero{0}, grip_per_scale{0};
  double GripForceAt(double s) const { return grip_at_zero + s * grip_per_scale; }
};

struct GraspAnalysis {
  Eigen::Vector3d p_ref{Eigen::Vector3d::Zero()};  ///< reference point (m, in O).
  double characteristic_length{0};  ///< L (m).
  /// Σ f_C (N), plus the load's force when there is one.
  Eigen::Vector3d net_force{Eigen::Vector3d::Zero()};
  /// Σ (p_OC - p_ref) × f_C (N·m), plus (point - p_ref) × F of the load.
  Eigen::Vector3d net_moment{Eigen::Vector3d::Zero()};
  bool in_equilibrium{false};  ///< within kEquilibriumTolerance.
  double grip_force{0};  ///< mean normal force (N); scale s multiplies it.
  std::optional<Vector6d> spin_mode;  ///< collinear contacts: the zero spin mode.

  ModelAnalysis frictionless;  ///< H^s, Eqs. 16–20.
  ModelAnalysis frictional;    ///< H^r, Eq. 23.
  std::vector<SlipCheck> slip;  ///< per contact; empty when H^s is undefined.
  std::vector<int> slip_unstable_contacts;  ///< 0-based, contacts violating Eq. 21.
  /// H^d = H^r - H^s (Eq. 24) and its eigenvalues; set when both are defined and finite.
  std::optional<Matrix6d> difference;
  Verdict verdict{Verdict::kUnstable};  ///< from `stable` of both models.
  /// For collinear contacts (spin_mode set): the verdict on the modes other than the spin.
  std::optional<Verdict> verdict_excluding_spin;
  std::optional<ExternalLoad> load;  ///< as given in the options.
  /// With a load: how much of it the forces of each model carry (CalcLoadCapacity()); the
  /// frictionless one only when H^s is defined.
  std::optional<LoadCapacity> load_capacity_frictionless, load_capacity_frictional;
  /// Conditions the caller should pass on to a user (not errors): far from equilibrium,
  /// interpenetrating curvatures, and the like.
  std::vector<std::string> warnings;
};

/// Analyses a grasp about p_ref (m, in O).
/// @throws std::invalid_argument as ValidateContacts(), or for a non-positive L.
GraspAnalysis AnalyzeGrasp(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref,
                           const GraspAnalysisOptions& options = {});

}  // namespace grasp::stability
