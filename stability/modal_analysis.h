#pragma once
/// @file
/// Eigen-analysis of a 6×6 grasp stiffness: eigenvalues and modes, a unit-consistent
/// ranking value, positive definiteness with a documented tolerance, and the zero spin
/// mode of grasps whose contacts all lie on one line (every two-finger grasp).

#include <optional>
#include <vector>

#include "stability/contact.h"

namespace grasp::stability {

/// Relative tolerance of positive definiteness: H ≻ 0 when the smallest eigenvalue of the
/// length-scaled stiffness exceeds kDefinitenessTolerance × its largest |eigenvalue|.
/// Stiffness matrices are sums of terms of size up to that largest eigenvalue, so
/// anything smaller is indistinguishable from rounding.
inline constexpr double kDefinitenessTolerance = 1e-9;

/// Contacts within this fraction of the characteristic length of one line are collinear.
inline constexpr double kCollinearTolerance = 1e-9;

/// The characteristic length L (m) that makes rotations comparable with translations:
/// the root-mean-square distance of the contact points from p_ref. A rotation δθ then
/// moves the contacts by about L δθ, so the scaled stiffness H_L = D H D with
/// D = diag(1, 1, 1, 1/L, 1/L, 1/L) has every entry in N/m. For the seed's symmetric
/// example L = l_c.
/// @throws std::invalid_argument if every contact coincides with p_ref (L = 0).
double CalcCharacteristicLength(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref);

/// The diagonal of D = diag(1, 1, 1, 1/L, 1/L, 1/L), which turns H into H_L = D H D (N/m).
Vector6d LengthScale(double L);

/// The spin about the line through all contacts, when they are collinear (within
/// kCollinearTolerance × L): a unit rotation about that line, as ε = [(c_0 - p_ref) × a; a]
/// with a the unit line direction. The spring model has no torsion, so H ε = 0 for both
/// models (seed/ERRATA.md). std::nullopt when the contacts are not collinear.
std::optional<Vector6d> FindSpinMode(const std::vector<Contact>& contacts,
                                     const Eigen::Vector3d& p_ref, double L);

/// Eigen-analysis of one grasp stiffness.
struct ModalAnalysis {
  Vector6d eigenvalues{Vector6d::Zero()};   ///< of H (raw SI, mixed units), ascending.
  Matrix6d eigenvectors{Matrix6d::Zero()};  ///< of H, unit columns, matching eigenvalues.
  Vector6d scaled_eigenvalues{Vector6d::Zero()};  ///< of H_L = D H D (N/m), ascending.
  /// Columns: the modes of H_L mapped back to ε = [δp (m); δθ (rad)], normalised so that
  /// |[δp; L δθ]| = 1 m.
  Matrix6d scaled_modes{Matrix6d::Zero()};
  double min_eigenvalue{0};  ///< eigenvalues[0] (raw).
  bool positive_definite{false};  ///< H ≻ 0 within kDefinitenessTolerance (all 6 modes).
  /// λ_min of H_L over the ranked modes: all six, or the five other than the spin mode
  /// when one is excluded (N/m). The planner's ranking key.
  double ranking_value{0};
  bool ranked_modes_positive_definite{false};  ///< H_L ≻ 0 on the ranked modes.
  bool spin_mode_excluded{false};  ///< a collinear grasp's spin mode is left out of the ranking.
  Vector6d weakest_mode{Vector6d::Zero()};  ///< ranked mode of ranking_value, like scaled_modes.
};

/// Analyses H (6×6, symmetric, about p_ref) with characteristic length L > 0 (m).
/// @param spin_mode  from FindSpinMode(); when given it is excluded from the ranking.
/// @throws std::invalid_argument if an eigen-decomposition does not converge (H not finite).
ModalAnalysis AnalyzeModes(const Matrix6d& H, double L, const std::optional<Vector6d>& spin_mode);

/// Only the ranking value and its definiteness verdict, without eigenvectors (the hot path).
struct RankingValue {
  double value{0};  ///< as ModalAnalysis::ranking_value (N/m).
  bool positive_definite{false};  ///< as ModalAnalysis::ranked_modes_positive_definite.
};
/// @param weakest_mode  when given, receives the ranked mode of the value, normalised as
///   ModalAnalysis::weakest_mode (the eigenvectors are then computed too).
/// Never throws (it runs inside parallel loops): if the decomposition does not converge (H
/// not finite), the value is -∞, not positive definite, and the weakest mode zero.
RankingValue CalcRankingValue(const Matrix6d& H, double L, const std::optional<Vector6d>& spin_mode,
                              Vector6d* weakest_mode = nullptr);

}  // namespace grasp::stability
