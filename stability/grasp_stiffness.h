#pragma once
/// @file
/// The seed's grasp stiffness matrices: H^s for frictionless contact (Eqs. 16–20) and H^r
/// for pure rolling with friction (Eq. 23), as functions of a common force scale s.
///
/// Both are Hessians of the potential energy U(ε) (Eq. 12) at ε = 0, about a reference
/// point p_ref, expressed in O, with ε = [δp (m); δθ (rad)] (translation first). Units:
/// N/m (translation block), N·m/rad (rotation block), N/rad (coupling blocks).

#include <vector>

#include "stability/contact.h"

namespace grasp::stability {

/// Relative tolerance of the slip condition, Eq. 21: k - f_x κ' must exceed this fraction of
/// k + |f_x κ'| (a smaller margin is a fingertip on the verge of sliding away).
inline constexpr double kSlipTolerance = 1e-9;

/// The grasp stiffness of a fixed contact geometry when every contact force is scaled by
/// s > 0 (s = 1 is the grasp as given):
///
///   H(s) = K0 + s K1 + Σ_j φ_j(s) q_j q_jᵀ,   φ_j(s) = -(s a_j)² / (k_j - s b_j).
///
/// For H^s, K0 = Σ H_kx (Eq. 19), K1 = Σ (H_f + H_c) (Eqs. 17, 18) and the sliding terms
/// are H_kt (Eq. 20), two per contact. For H^r, K0 = Σ (H_kx + H_kt), K1 = Σ (H_f + H_c)
/// of Eq. 23, and there are no sliding terms.
struct ForceScaledStiffness {
  /// One rank-one term of Eq. 20 for one principal direction of one contact.
  struct SlidingTerm {
    Vector6d q;      ///< κ' [r; c × r] ∓ (κ_f / (κ + κ_f)) [0; r⊥]  (dimensionless; m).
    double a{0};     ///< f_x (N).
    double b{0};     ///< f_x κ' with κ' = κ κ_f / (κ + κ_f) (N/m).
    double k{0};     ///< tangential stiffness k_y or k_z (N/m).
    int contact{0};  ///< 0-based index of the contact.
    int direction{0};///< 1 for d1 (r_y, κ_b, k_y), 2 for d2 (r_z, κ_a, k_z).
    /// The slip margin of Eq. 21 at scale s: k - s b (N/m). It must be > 0.
    double Margin(double s) const { return k - s * b; }
    /// Eq. 21 holds at scale s: Margin(s) > kSlipTolerance (k + |s b|).
    bool Holds(double s) const;
  };

  Matrix6d K0{Matrix6d::Zero()};
  Matrix6d K1{Matrix6d::Zero()};
  std::vector<SlidingTerm> sliding;

  /// H(s). @pre every sliding term has Margin(s) ≠ 0.
  Matrix6d At(double s) const;
  /// dH/ds at s. @pre as for At().
  Matrix6d DerivativeAt(double s) const;
  /// The largest s for which Eq. 21 can hold: min over b_j > 0 of k_j / b_j (+∞ if none).
  double SlipLimitScale() const;
  /// Eq. 21 holds at scale s for every sliding term.
  bool SlipConditionHolds(double s) const;
};

/// Builds H^s(s) (Eqs. 16–20) about p_ref (m, in O).
/// The printed Eqs. 18 and 20 are regrouped so that nothing divides by κ or κ_f; they are
/// algebraically the same (with the vectors read as in seed/ERRATA.md), and also hold for a
/// flat object (κ = 0) or a flat fingertip (κ_f = 0).
/// @param[in] contacts  valid contacts (ValidateContacts()); only the normal part of each
///   force enters: the frictionless model is defined for normal forces only.
ForceScaledStiffness MakeFrictionlessStiffness(const std::vector<Contact>& contacts,
                                               const Eigen::Vector3d& p_ref);

/// Builds H^r(s) (Eq. 23) about p_ref (m, in O), including tangential preloads f_y, f_z.
ForceScaledStiffness MakeRollingStiffness(const std::vector<Contact>& contacts,
                                          const Eigen::Vector3d& p_ref);

/// H^s = MakeFrictionlessStiffness(contacts, p_ref).At(1).
Matrix6d CalcFrictionlessStiffness(const std::vector<Contact>& contacts,
                                   const Eigen::Vector3d& p_ref);

/// H^r = MakeRollingStiffness(contacts, p_ref).At(1).
Matrix6d CalcRollingStiffness(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref);

/// The change of reference point as a congruence: with d = p_new - p_old,
/// H_new = T(d)ᵀ H_old T(d), T(d) = [I, [d×]; 0, I]. Exact at equilibrium (G = 0).
Matrix6d ShiftReferencePoint(const Matrix6d& H_old, const Eigen::Vector3d& d);

/// [v×], the matrix of v × (·).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace grasp::stability
