#pragma once
/// @file
/// Local refinement of a contact set on the surface: slide the contacts along the object,
/// following each one's fitted quadric, until their normals balance (the seed's
/// assumption A2, frictionless equilibrium).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace grasp::planner {

/// A contact's surface patch: the fitted quadric at a contact site. In the site's frame
/// (d1, d2, nhat) the surface is h(u) = -½ (κ1 u1² + κ2 u2²) along nhat (convex > 0).
struct SurfacePatch {
  Eigen::Vector3d p_OC;    ///< the site (m, in O).
  Eigen::Vector3d nhat_C;  ///< unit outward normal there.
  Eigen::Vector3d d1_C;    ///< unit principal direction of kappa1, ⊥ nhat_C.
  double kappa1{0}, kappa2{0};  ///< 1/m.

  /// The patch point at tangent offset u = (u1, u2) (m): p + u1 d1 + u2 d2 + h(u) nhat.
  Eigen::Vector3d PointAt(const Eigen::Vector2d& u) const;
  /// The patch normal there: nhat + κ1 u1 d1 + κ2 u2 d2, normalised (to first order in u).
  Eigen::Vector3d NormalAt(const Eigen::Vector2d& u) const;
  Eigen::Vector3d d2() const { return nhat_C.cross(d1_C); }
};

struct RefinedContacts {
  std::vector<Eigen::Vector2d> offset;  ///< tangent offset of each contact from its site (m).
  std::vector<Eigen::Vector3d> p_OC, nhat_C;  ///< on the patches (m; unit), in O.
  double residual{0};  ///< |Σ φ_i w_i| / Σ φ_i, with moments over L: the equilibrium left.
};

/// Gauss–Newton on the offsets u_i and normal forces φ_i: the linearised equilibrium
/// Σ φ_i [n_i(u_i); (p_i(u_i) - p_ref) × n_i(u_i) / L] = 0 with mean φ equal to 1, solved
/// for the smallest step (offsets in units of max_offset), up to `iterations` times or until the residual is below 1e-9.
/// @param max_offset  m > 0: no contact moves farther than this from its site.
/// @returns std::nullopt when a contact would move farther, a force turns non-positive,
///   or the residual stays above `accept_residual`; also for fewer than 2 or more than 5
///   contacts.
std::optional<RefinedContacts> RefineOnSurface(const std::vector<SurfacePatch>& patches,
                                               const Eigen::Vector3d& p_ref, double L, double max_offset, double accept_residual, int iterations = 4);

}  // namespace grasp::planner
