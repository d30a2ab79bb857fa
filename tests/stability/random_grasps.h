#pragma once
/// @file
/// Seeded random grasps in static equilibrium, for property tests of the stability module.

#include <random>
#include <vector>

#include "stability/contact.h"

namespace grasp::stability::testing {

enum class Surface { kConvex, kConcave, kMixed };
enum class Fingertip { kSphere, kCup, kMixed };
/// How each contact's stiffness is given.
enum class Coupling {
  kSeedSprings,  ///< k_C: three springs along the contact frame (the seed's).
  kRandom,       ///< K_C: random symmetric positive definite, eigenvalues 200–2000 N/m.
  kStrong,       ///< K_C: condition number about 100, principal axes far from the frame.
  kJacobian,     ///< K_C = (J K_q⁻¹ Jᵀ)⁻¹ of a random 4-joint finger (links 2–6 cm, 0.3–3 N·m/rad).
};

struct RandomGraspOptions {
  int contacts{3};  ///< n ≥ 2; n = 2 gives an antipodal pinch.
  Surface surface{Surface::kMixed};
  Fingertip fingertip{Fingertip::kSphere};
  /// Tilt of the normals away from the forces (rad): 0 gives normal forces (frictionless);
  /// > 0 gives tangential preloads inside a cone of that half-angle.
  double max_force_tilt{0.0};
  /// Choose tangential stiffnesses that satisfy Eq. 21 with a margin (for K_C: its tangential
  /// block stiffened until k_tt - f_x diag(κ') ≻ 0 with a margin).
  bool slip_stable{true};
  Coupling coupling{Coupling::kSeedSprings};
};

/// A grasp with Σ f = 0 and Σ c × f = 0 (to rounding), contacts within about 0.1 m of the
/// origin, forces of 1–10 N, curvatures that keep the fingertip outside the object
/// (κ + κ_f > 0), normal stiffness 200–2000 N/m.
std::vector<Contact> RandomEquilibriumGrasp(std::mt19937_64& rng, const RandomGraspOptions& options);

/// The seed's symmetric three-finger example (Section 4): contacts at radius l_c in the
/// xy-plane at 0, 120 and 240 degrees, R_fi = R_z(2π(i-1)/3), normal force f_x each.
struct SymmetricExample {
  double l_c{0.1}, kappa_a{0}, kappa_b{0}, kappa_f{0};
  double k_x{1}, k_y{10}, k_z{10}, f_x{1};
};
std::vector<Contact> MakeSymmetricExample(const SymmetricExample& e);

}  // namespace grasp::stability::testing
