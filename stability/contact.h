#pragma once
/// @file
/// One fingertip contact of the seed's 3D spring model, and the seed's per-contact
/// frame Σ_fi that the stiffness formulas are written in.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace grasp::stability {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A fingertip in contact with the object. Vectors are expressed in the object frame O.
///
/// The principal frame at C is (nhat_C, d1_C, d2_C) with d2_C = nhat_C × d1_C, so it is
/// right-handed. In the seed's notation (see seed/ERRATA.md) r_x = nhat_C, r_y = d1_C,
/// r_z = d2_C, κ_b = kappa1, κ_a = kappa2, k_x = k_C[0], k_y = k_C[1], k_z = k_C[2].
struct Contact {
  Eigen::Vector3d p_OC{Eigen::Vector3d::Zero()};  ///< contact point from Oo (m).
  Eigen::Vector3d nhat_C{Eigen::Vector3d::UnitX()};  ///< unit outward normal of the object.
  Eigen::Vector3d d1_C{Eigen::Vector3d::UnitY()};  ///< unit principal direction of kappa1, tangent.
  double kappa1{0.0};  ///< object curvature along d1_C (1/m); convex > 0.
  double kappa2{0.0};  ///< object curvature along d2_C = nhat_C × d1_C (1/m); convex > 0.
  /// Fingertip curvature (1/m): > 0 a sphere of radius 1/kappa_f, < 0 a concave cup of
  /// radius -1/kappa_f, 0 a flat tip. The fingertip centre is p_OC + nhat_C / kappa_f.
  double kappa_f{0.0};
  /// Spring stiffness [k_n, k_1, k_2] (N/m) along nhat_C, d1_C and d2_C; each ≥ 0: the
  /// seed's three independent springs. Ignored when K_C is set.
  Eigen::Vector3d k_C{Eigen::Vector3d::Zero()};
  /// A coupled fingertip stiffness (N/m), symmetric positive definite, in O: the restoring
  /// force on the fingertip is -K_C δ for a displacement δ of its centre. It replaces k_C; the
  /// seed's springs are the case K_C = R_f diag(k_C) R_fᵀ. A finger's joint servos give
  /// K_C = (J K_q⁻¹ Jᵀ)⁻¹ (planner/articulated_hand.h).
  std::optional<Eigen::Matrix3d> K_C;
  /// Force the finger exerts on the object at C (N), expressed in O. A finger only pushes:
  /// f_C · nhat_C ≤ 0. Frictionless contact requires f_C parallel to nhat_C.
  Eigen::Vector3d f_C{Eigen::Vector3d::Zero()};
};

/// A constant force on the object, fixed in direction in the world (the object's weight),
/// applied at a body-fixed point (its centre of mass).
struct ExternalLoad {
  Eigen::Vector3d force{Eigen::Vector3d::Zero()};  ///< F (N), in O at ε = 0.
  Eigen::Vector3d point{Eigen::Vector3d::Zero()};  ///< where F acts (m, in O).
};

/// Tolerances of ValidateContacts() (dimensionless).
inline constexpr double kUnitVectorTolerance = 1e-6;   ///< | |v| - 1 | and |nhat·d1| allowed.
/// |K_C - K_Cᵀ| ≤ this × max |K_C| (entries), and λ_min(K_C) > this × λ_max(K_C).
inline constexpr double kStiffnessMatrixTolerance = 1e-9;
inline constexpr double kCurvatureSumTolerance = 1e-9; ///< |κ + κ_f| ≤ this × (|κ| + |κ_f|) is rejected.

/// Checks that a grasp is well-formed for the spring model.
/// @param[in] contacts  n ≥ 2 contacts.
/// @throws std::invalid_argument naming the contact (0-based, as `contacts[i]`) and the field
///   when: n < 2; a number is not finite; nhat_C or d1_C is not unit length, or d1_C is not
///   tangent (within kUnitVectorTolerance; they are never silently normalised); a stiffness is
///   negative; K_C is not symmetric or not positive definite (kStiffnessMatrixTolerance,
///   "contacts[i].stiffness_matrix"); the finger pulls (f_C · nhat_C > 0); or κ + κ_f = 0 for a principal direction
///   (the fingertip then conforms exactly and the contact point is undetermined).
void ValidateContacts(const std::vector<Contact>& contacts);

/// The seed's quantities for contact i (Section 2.2, Eq. 11), written in Σ_fi: x along the
/// outward normal, y along the principal direction of κ_b, z along that of κ_a.
struct SeedContact {
  Eigen::Vector3d c;  ///< c_i: contact point from the reference point (m), in O.
  Eigen::Vector3d r_x, r_y, r_z;  ///< columns of R_fi, in O: nhat_C, d1_C, nhat_C × d1_C.
  double kappa_a{0}, kappa_b{0}, kappa_f{0};  ///< curvatures along r_z, r_y; fingertip (1/m).
  double k_x{0}, k_y{0}, k_z{0};              ///< spring stiffness along r_x, r_y, r_z (N/m).
  /// The fingertip stiffness in Σ_fi (N/m): R_fiᵀ K_C R_fi, or diag(k_x, k_y, k_z) for the
  /// seed's springs. Its diagonal is (k_x, k_y, k_z) either way.
  Eigen::Matrix3d K{Eigen::Matrix3d::Zero()};
  /// K has off-diagonal entries (a K_C that is not the seed's three springs).
  bool coupled{false};
  /// f_i = K_i δ_oi in Σ_fi (N): the spring's preload. The finger pushes the object with
  /// -R_fi f_i, so f_x ≥ 0 presses and f = -R_fi^T f_C.
  double f_x{0}, f_y{0}, f_z{0};
};

/// Converts a contact to the seed's frame, with positions taken from p_ref (m, in O).
SeedContact ToSeedContact(const Contact& contact, const Eigen::Vector3d& p_ref);

/// The tangential part of each contact force, |f_C - (f_C·n)n| (N).
double TangentialForce(const Contact& contact);

/// The normal force a finger presses with, -f_C · nhat_C (N); ≥ 0 for a valid contact.
double NormalForce(const Contact& contact);

}  // namespace grasp::stability
