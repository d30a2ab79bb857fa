#pragma once
/// @file
/// The seed's grasp stiffness matrices: H^s for frictionless contact (Eqs. 16–20) and H^r
/// for pure rolling with friction (Eq. 23), as functions of a common force scale s.
///
/// Both are Hessians of the potential energy U(ε) (Eq. 12) at ε = 0, about a reference
/// point p_ref, expressed in O, with ε = [δp (m); δθ (rad)] (translation first). Units:
/// N/m (translation block), N·m/rad (rotation block), N/rad (coupling blocks).

#include <optional>
#include <vector>

#include "stability/contact.h"

namespace grasp::stability {

/// Relative tolerance of the slip condition, Eq. 21: k - f_x κ' must exceed this fraction of
/// k + |f_x κ'| (a smaller margin is a fingertip on the verge of sliding away).
inline constexpr double kSlipTolerance = 1e-9;

/// The grasp stiffness of a fixed contact geometry as a function of a force scale s > 0
/// (s = 1 is the grasp as given). The contact forces are f_i(s) = f0_i + s f1_i: without an
/// external load f0 = 0 and s scales every force; with one, f0 is the share of the forces
/// that carries the load and s scales the internal (self-balanced) share (SplitContactForces()).
///
///   H(s) = K0 + s K1 - Σ_i A_i(s)² Q_i M_i(s)⁻¹ Q_iᵀ,   A_i(s) = a0_i + s a_i,
///   M_i(s) = k_i - diag(b0_i + s b_i)   (2×2, principal directions d1, d2 of contact i).
///
/// For H^s, K0 = Σ H_kx (Eq. 19) plus the force terms of f0 and the load's term, K1 = Σ (H_f +
/// H_c) (Eqs. 17, 18) of f1, and the sliding terms are H_kt (Eq. 20): for the seed's springs
/// k_i = diag(k_y, k_z) and the term is two rank-one terms -(A a)²/(k - A b') q qᵀ. For H^r there
/// are no sliding terms.
struct ForceScaledStiffness {
  /// Eq. 20 for one contact, both principal directions (column 0: d1 = r_y, κ_b, k_y; column 1:
  /// d2 = r_z, κ_a, k_z). With a coupled stiffness K the tangential springs couple the two
  /// directions and the normal one (docs/stability-model.md, "Coupled fingertip stiffness").
  struct SlidingTerm {
    /// κ'_j y_j ∓ (κ_f / (κ_j + κ_f)) [0; r⊥] per direction (dimensionless; m).
    Eigen::Matrix<double, 6, 2> q{Eigen::Matrix<double, 6, 2>::Zero()};
    double a0{0}, a{0};  ///< normal preload f_x(s) = a0 + s a (N).
    /// f_x(s) κ'_j = b0_j + s b_j, κ' = κ κ_f / (κ + κ_f) (N/m).
    Eigen::Vector2d b0{Eigen::Vector2d::Zero()}, b{Eigen::Vector2d::Zero()};
    /// Tangential stiffness block of K in (d1, d2) (N/m): diag(k_y, k_z) for the seed's springs.
    Eigen::Matrix2d k{Eigen::Matrix2d::Zero()};
    bool coupled{false};  ///< k has off-diagonal entries.
    int contact{0};       ///< 0-based index of the contact.
    /// The slip margin of Eq. 21 at scale s: M(s) = k - diag(b0 + s b) (N/m). It must be ≻ 0.
    Eigen::Matrix2d Margin(double s) const;
    /// The margin along direction j (0: d1, 1: d2): M(s)_jj (N/m); Eq. 21 of the seed.
    double Margin(double s, int j) const { return k(j, j) - (b0[j] + s * b[j]); }
    /// λ_min(M(s)) (N/m): the margin in the weakest tangential direction.
    double MinMargin(double s) const;
    /// Eq. 21 holds at scale s: for the seed's springs Margin(s, j) > kSlipTolerance (k_jj +
    /// |b0_j + s b_j|) for both j; coupled, λ_min(M(s)) > kSlipTolerance (λ_max(k) + max |b(s)|).
    bool Holds(double s) const;
    /// H_kt is finite at s: no margin is exactly singular where the preload is not zero.
    bool Finite(double s) const;
    /// The largest s at which M(s) ≻ 0 can hold (+∞ if no bound).
    double UpperScale() const;
  };

  Matrix6d K0{Matrix6d::Zero()};
  Matrix6d K1{Matrix6d::Zero()};
  std::vector<SlidingTerm> sliding;  ///< one per contact (H^s); empty for H^r.

  /// H(s). @pre every sliding term is Finite(s).
  Matrix6d At(double s) const;
  /// dH/ds at s. @pre as for At().
  Matrix6d DerivativeAt(double s) const;
  /// The largest s for which Eq. 21 can hold: the least UpperScale() (+∞ if none).
  double SlipLimitScale() const;
  /// Eq. 21 holds at scale s for every sliding term.
  bool SlipConditionHolds(double s) const;
};

/// The load as a wrench about p_ref: [F; (point - p_ref) × F] (N; N·m).
Vector6d LoadWrench(const ExternalLoad& load, const Eigen::Vector3d& p_ref);

/// The Hessian of the load's potential -F · (point(ε) - point(0)) about p_ref (m, in O): only
/// the rotation block, -(½ (F dᵀ + d Fᵀ) - (F·d) I) with d = point - p_ref (N·m/rad). It is
/// the load's counterpart of the fingers' force term in Eq. 17 / Eq. 23.
Matrix6d CalcLoadStiffness(const ExternalLoad& load, const Eigen::Vector3d& p_ref);

/// The contact forces split as f_i = f0_i + f1_i: f0 the least-squares smallest forces that
/// carry the load (Σ f0_i + F = 0 and Σ (p_i - p_ref) × f0_i + (point - p_ref) × F = 0), f1 the
/// rest, which balances itself (the grip). With normal_only, f0_i = -φ_i nhat_i (the
/// frictionless model's forces); otherwise f0_i is any 3-vector. Both in N, in O.
struct ForceSplit {
  std::vector<Eigen::Vector3d> load_share, internal;
};
ForceSplit SplitContactForces(const std::vector<Contact>& contacts, const ExternalLoad& load,
                              const Eigen::Vector3d& p_ref, bool normal_only);

/// Builds H^s(s) (Eqs. 16–20) about p_ref (m, in O).
/// The printed Eqs. 18 and 20 are regrouped so that nothing divides by κ or κ_f; they are
/// algebraically the same (with the vectors read as in seed/ERRATA.md), and also hold for a
/// flat object (κ = 0) or a flat fingertip (κ_f = 0).
/// @param[in] contacts  valid contacts (ValidateContacts()); only the normal part of each
///   force enters: the frictionless model is defined for normal forces only.
/// With a coupled stiffness (Contact::K_C) the normal spring is the one left when the tip
/// slides freely, k_eff = 1 / (nᵀ K⁻¹ n), and the sliding terms are 2×2 blocks.
/// @param load  optional; then s scales the internal share of the forces (ForceSplit with
///   normal_only) and K0 holds the load's term (CalcLoadStiffness()).
ForceScaledStiffness MakeFrictionlessStiffness(const std::vector<Contact>& contacts,
                                               const Eigen::Vector3d& p_ref,
                                               const std::optional<ExternalLoad>& load = std::nullopt);

/// Builds H^r(s) (Eq. 23) about p_ref (m, in O), including tangential preloads f_y, f_z; with
/// a coupled stiffness the spring term is [r; c × r]-weighted K: Σ K_jk w_j w_kᵀ.
ForceScaledStiffness MakeRollingStiffness(const std::vector<Contact>& contacts,
                                          const Eigen::Vector3d& p_ref,
                                          const std::optional<ExternalLoad>& load = std::nullopt);

/// H^s at the given forces: MakeFrictionlessStiffness(contacts, p_ref).At(1), plus the
/// load's term CalcLoadStiffness() when there is a load (no force split needed at s = 1).
Matrix6d CalcFrictionlessStiffness(const std::vector<Contact>& contacts,
                                   const Eigen::Vector3d& p_ref,
                                   const std::optional<ExternalLoad>& load = std::nullopt);

/// H^r at the given forces, as CalcFrictionlessStiffness().
Matrix6d CalcRollingStiffness(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref,
                              const std::optional<ExternalLoad>& load = std::nullopt);

/// The change of reference point as a congruence: with d = p_new - p_old,
/// H_new = T(d)ᵀ H_old T(d), T(d) = [I, [d×]; 0, I]. Exact at equilibrium (G = 0).
Matrix6d ShiftReferencePoint(const Matrix6d& H_old, const Eigen::Vector3d& d);

/// [v×], the matrix of v × (·).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace grasp::stability
