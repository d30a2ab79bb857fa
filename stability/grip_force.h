#pragma once
/// @file
/// The stable grip-force range and the optimal grip force (the seed's Section 4.2,
/// generalised): keep the contact geometry and the direction of the force distribution,
/// scale every contact force by s > 0, and find where the grasp stiffness is positive
/// definite and where its ranking value λ_min(H_L(s)) is largest.

#include <optional>
#include <vector>

#include "stability/grasp_stiffness.h"

namespace grasp::stability {

/// An open interval (lower, upper) of force scales s.
struct ScaleInterval {
  double lower{0};  ///< 0 when the grasp is stable for arbitrarily small forces.
  double upper{0};  ///< search limit when !upper_bounded.
  bool upper_bounded{true};  ///< false: still stable at the top of the search range.
};

/// Where to look for stable scales: a geometric grid from min_scale to max_scale,
/// stopped short of the slip limit of Eq. 21; boundaries are then bisected to about 1e-13.
struct ForceScaleSearch {
  double min_scale{1e-6};
  double max_scale{1e6};
  int points_per_decade{20};
};

/// Where the maximum of λ_min(H_L(s)) lies.
enum class OptimumLocation {
  kInterior,         ///< a true maximum inside the stable range.
  kVanishingForce,   ///< at the bottom of the search: stiffest as the force tends to zero.
  kSearchLimit,      ///< at the top of the search: still rising.
  kHandLimit,        ///< at the hand's largest force (the search's top there): still rising.
};

/// The result for one model (frictionless H^s or rolling H^r).
struct ForceScaleAnalysis {
  std::vector<ScaleInterval> stable;  ///< where H(s) ≻ 0 (and Eq. 21 holds), ascending.
  /// The s maximising the ranking value λ_min(H_L(s)) over the stable scales; empty if none.
  std::optional<double> optimal_scale;
  double optimal_ranking_value{0};  ///< λ_min(H_L(s*)) (N/m).
  OptimumLocation optimum_location{OptimumLocation::kInterior};
  /// The largest scale the hand can press with (GraspAnalysisOptions::max_normal_force), when
  /// it bounded the search: the stable ranges and the optimum lie at or below it, and a range
  /// that reaches it ends there (upper_bounded).
  std::optional<double> hand_limit_scale;
};

/// Scans the force scale of a stiffness model (see ForceScaledStiffness) with the
/// characteristic length L (m) and optional spin mode (see AnalyzeModes()).
ForceScaleAnalysis AnalyzeForceScale(const ForceScaledStiffness& H, double L,
                                     const std::optional<Vector6d>& spin_mode,
                                     const ForceScaleSearch& search = {});

/// How much of an external load a grasp's forces carry with their grip. The forces are split
/// as f_i = f0_i + f1_i (SplitContactForces(): f0 carries the load, f1 is the grip); a load t
/// times as large with the same grip needs f_i(t) = f1_i + t f0_i.
struct LoadCapacity {
  /// The largest t for which every f_i(t) still pushes (-f·n ≥ 0) and, with μ, lies inside its
  /// friction cone (|f_t| ≤ μ f_n): the grasp holds t × the load with its present grip
  /// (+∞ when the load share alone is feasible). 0 when not even the given forces are.
  double max_load_factor{0};
  /// The smallest t of that range (> 0 when the grip alone is not feasible, e.g. a finger
  /// that only carries weight).
  double min_load_factor{0};
  /// The mean normal force (N) of the smallest grip that holds the load as it is: the grip
  /// scaled by 1 / max_load_factor (the feasible set is a cone in (grip, load)).
  double grip_force_needed{0};
};

/// Computes LoadCapacity. @param normal_only  split into normal forces (the frictionless
/// model's), else into any forces. @param mu  friction coefficient, or none (pushing only).
LoadCapacity CalcLoadCapacity(const std::vector<Contact>& contacts, const ExternalLoad& load,
                              const Eigen::Vector3d& p_ref, const std::optional<double>& mu,
                              bool normal_only);

}  // namespace grasp::stability
