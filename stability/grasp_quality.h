#pragma once
/// @file
/// The Ferrari–Canny ε (Q1) of a frictional grasp: the radius of the largest ball about the
/// origin of wrench space inside the convex hull of the contact wrenches that unit normal
/// forces inside the friction cones can apply (C. Ferrari, J. Canny, "Planning optimal
/// grasps", ICRA 1992). ε > 0 means force closure: any wrench is resisted, at a cost of
/// at most 1/ε in the sum of normal forces per unit wrench.

#include <vector>

#include "stability/contact.h"

namespace grasp::stability {

/// Sides of the pyramid inscribed in each friction cone. With 4 sides the hull of the
/// 4 n primitive wrenches has at most C(4n, 6) candidate facets (38 760 for 5 contacts),
/// enumerated exactly; an inscribed pyramid makes ε a lower bound of the round cone's.
inline constexpr int kFrictionPyramidSides = 4;

struct FerrariCanny {
  double epsilon{0};        ///< ε (N of wrench per N of normal force; dimensionless with L).
  bool force_closure{false};///< ε > 0.
};

/// ε of the contacts (positions and normals; forces are ignored) with friction coefficient
/// mu about p_ref, torques divided by L (m) so that forces and torques compare. Each
/// contact's cone is the pyramid of kFrictionPyramidSides edges n + mu t_k (t_k unit
/// tangents starting at d1_C), normalised to unit normal force.
/// @throws std::invalid_argument for mu < 0, L ≤ 0, or more than 5 contacts.
FerrariCanny CalcFerrariCanny(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref, double mu, double L);

}  // namespace grasp::stability
