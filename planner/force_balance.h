#pragma once
/// @file
/// Balancing forces at a set of contact points: the forces in exact static equilibrium
/// (the seed's assumption A2) nearest to pressing along the surface normals.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace grasp::planner {

/// Forces on the object at n contacts, in exact equilibrium: Σ f_C = 0 and
/// Σ (p_OC - p_ref) × f_C = 0 to rounding.
struct BalancedForces {
  std::vector<Eigen::Vector3d> f_C;  ///< force on the object at contact i (N, in O).
  /// Angle between -f_C and the given normal at contact i (rad): the force's tilt from
  /// pure pressing, i.e. the normal a frictionless contact would need, or the friction a
  /// frictional one uses (tan of it is |f_t| / f_n).
  std::vector<double> tilt;
  double max_tilt{0};  ///< rad.
};

/// Why BalanceForces() found no forces.
enum class BalanceFailure {
  kNone,
  kNoPositiveDistribution,  ///< step 1: no pressing magnitudes nearly balance (a φ_i ≤ 0), or n out of range.
  kPulls,                   ///< after step 2 a finger would pull (its normal force ≤ 0).
  kBelowShare,              ///< after step 2 a normal force is below min_share × grip_force.
  kNotFinite,
};

/// The most contacts BalanceForces() takes (the hand's fingers).
inline constexpr int kMaxBalancedContacts = 5;

/// Finds the equilibrium forces nearest to normal pressing, in two steps:
///  1. Normal force magnitudes φ ≥ 0 with mean grip_force that nearly balance, from the
///     regularised least squares  min |G φ|² + ρ |φ - g 1|²  (G: the unit wrenches
///     [n_i; (p_i - p_ref) × n_i / L] as columns, g the grip force). ρ = 1% of the mean
///     diagonal of GᵀG, so among force distributions that (nearly) balance, the one
///     closest to equal forces is taken. This is how the distribution is chosen when it is
///     not unique (n ≥ 4): it spreads the load evenly, keeping every finger far from
///     losing contact.
///  2. The forces f_i = -φ_i n_i are projected onto the equilibrium subspace (the null
///     space of the 6×3n grasp map): the smallest change of the forces, nearly all
///     tangential, that makes the equilibrium exact. Then the forces are rescaled so the
///     mean of their parts along the given normals is grip_force.
/// With `load` = [F; (point - p_ref) × F] (N; N·m), a constant load on the object (its weight),
/// the forces balance it instead of zero: step 1 is min |G φ - w|² + ρ |φ - g 1|² (w the load
/// wrench with its moment / L, the pressing forces' wrench to match it), step 2 projects onto
/// {Σ f_i + F = 0, Σ c_i × f_i + d × F = 0}, and nothing is rescaled (that would unbalance it).
/// @param p_OC, nhat_C  2 ≤ n ≤ kMaxBalancedContacts contact points (m) and unit outward
///   normals, in O.
/// @param L  characteristic length (m) > 0 that weighs moments against forces in step 1.
/// @param min_share  each normal force -f_i · n_i must reach this fraction of grip_force.
/// @returns std::nullopt when no positive distribution nearly balances (a φ_i ≤ 0, a
///   normal force below min_share, a non-finite number, or n out of range).
/// @param why  optional: the reason when std::nullopt is returned.
std::optional<BalancedForces> BalanceForces(const std::vector<Eigen::Vector3d>& p_OC,
                                            const std::vector<Eigen::Vector3d>& nhat_C,
                                            const Eigen::Vector3d& p_ref, double L, double grip_force,
                                            double min_share,
                                            const std::optional<Eigen::Matrix<double, 6, 1>>& load = std::nullopt,
                                            BalanceFailure* why = nullptr);

}  // namespace grasp::planner
