#pragma once
/// @file
/// Test oracle: the potential energy U(ε) of Eq. 12, evaluated numerically from the exact
/// local surface and fingertip geometry (Eqs. 4–10), and its Hessians by finite differences.
/// Shares no code with the closed forms in stability/: it builds the contact frames itself.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stability/contact.h"

namespace grasp::stability::testing {

/// U(ε) with the frictionless condition Eq. 15 solved by Newton for each contact. The object
/// moves as q ↦ p_ref + δp + R(δθ)(q - p_ref), R the exponential map; ε = [δp; δθ].
/// @pre every stiffness > 0 (Eq. 12 is written with δ_o = K⁻¹ f). Each spring's energy is
/// ½ (δ_o + δ)ᵀ K (δ_o + δ) with K = diag(k_C) in Σ_f or the contact's K_C; a load adds
/// -F · (point(ε) - point(0)).
double FrictionlessEnergy(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref,
                          const Vector6d& eps, const std::optional<ExternalLoad>& load = std::nullopt);

/// U along the straight line ε = t e with pure rolling (Eq. 22) and a non-rotating fingertip
/// (A4): the contact coordinates are integrated with RK4 from t = 0.
double RollingEnergy(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref,
                     const Vector6d& e, double t, const std::optional<ExternalLoad>& load = std::nullopt);

/// U(ε) for rigid tangential springs (the 1D spring model of Rimon–Burdick, Howard–Kumar and
/// Nguyen): each fingertip centre stays on its initial normal line, the normal spring k_x acts.
double NormalSpringEnergy(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref,
                          const Vector6d& eps);

/// Hessian of FrictionlessEnergy (or NormalSpringEnergy) at ε = 0 by central differences with
/// Richardson extrapolation; rotations stepped by h/L, translations by h.
Matrix6d NumericalFrictionlessHessian(const std::vector<Contact>& contacts,
                                      const Eigen::Vector3d& p_ref, double L,
                                      const std::optional<ExternalLoad>& load = std::nullopt);
Matrix6d NumericalNormalSpringHessian(const std::vector<Contact>& contacts,
                                      const Eigen::Vector3d& p_ref, double L);

/// The quadratic form d²U/dt² of RollingEnergy along 21 lines, polarised into a Hessian.
Matrix6d NumericalRollingHessian(const std::vector<Contact>& contacts,
                                 const Eigen::Vector3d& p_ref, double L,
                                 const std::optional<ExternalLoad>& load = std::nullopt);

/// max |A - B| over the length-scaled matrices D A D, D B D, relative to max |D B D|.
double ScaledRelativeDifference(const Matrix6d& A, const Matrix6d& B, double L);

}  // namespace grasp::stability::testing
