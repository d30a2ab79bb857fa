#pragma once
/// @file
/// Placing a contact set: from its sites' surface patches to the stability module's
/// contacts in exact equilibrium, with the fingertips and links that the hand puts there,
/// and the checks that they fit. Each function returns std::nullopt when the set is placed,
/// else the reason it is not. Internal to the planner (PlanGrasps() calls it).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geometry/clearance.h"
#include "geometry/curvature.h"
#include "geometry/surface_query.h"
#include "planner/contact_sets.h"
#include "planner/contact_sites.h"
#include "planner/hand_model.h"
#include "planner/rejection.h"
#include "planner/surface_refinement.h"
#include "stability/contact.h"

namespace grasp::planner::internal {

/// What placing a set needs, fixed for one plan.
struct PlacementContext {
  const std::vector<ContactSite>& sites;
  const HandModel& hand;
  Eigen::Vector3d p_ref;  ///< reference point (m, in O).
  double L;               ///< characteristic length (m).
  double max_tilt;        ///< rad: how far a frictionless normal may turn onto its force.
  double max_offset;      ///< m: how far refinement may slide a contact from its site.
  std::optional<double> mu;  ///< friction coefficient, for frictional candidates.
  double min_force_share;    ///< see GraspPlanRequest.
  /// The object's weight (GraspPlanRequest::mass), which the forces must carry; none by default.
  std::optional<stability::ExternalLoad> load{};
  /// Its wrench about p_ref, [F; (point - p_ref) × F] (N; N·m), when there is a load.
  std::optional<stability::Vector6d> LoadWrench() const;
};

/// A balanced contact set turned into the stability module's contacts, with the hand on it.
struct Placement {
  std::vector<stability::Contact> contacts;
  std::vector<Eigen::Vector3d> centres;    ///< fingertip centres (m, in O).
  std::vector<Eigen::Vector3d> link_axes;  ///< unit, from each centre out along its link.
  std::vector<double> tilt;                ///< rad, as BalancedForces::tilt.
  /// The largest normal force of the balanced forces (N), set once they balance, also when
  /// the set is then rejected as over the hand's max_grip_force.
  double peak_normal_force{0};
};

/// The surface patches of a set's sites, into `patches` (resized; reused so that the hot
/// loop does not allocate).
void PatchesOf(const ContactSet& set, const std::vector<ContactSite>& sites, std::vector<SurfacePatch>* patches);

/// The hand's span, spacing and finger-finger clearance for a placement (CheckFingers()).
std::optional<CandidateRejection> FitFingers(const Placement& placement, const HandModel& hand);

/// Frictionless placement: slides the contacts on their patches until the normals nearly
/// balance (RefineOnSurface(), up to max_offset m), balances the forces exactly
/// (BalanceForces()), turns each normal onto its force, and fits the fingers. With
/// `query`, the contacts are first projected onto the mesh (a patch is the fitted surface,
/// within the mesh's noise of it).
/// With `set` (the sites of the patches), each link takes its site's link axis
/// (ContactSite::link_axis) where that is not the normal; without, every link runs along
/// its contact's normal.
std::optional<CandidateRejection> Place(const std::vector<SurfacePatch>& patches, const PlacementContext& ctx,
                                        double max_offset, Placement* out,
                                        const geometry::SurfaceQuery* query = nullptr, const ContactSet* set = nullptr);

/// Frictional placement: the contacts stay on their sites with the surface's own normals,
/// and the balanced forces must lie inside the friction cones (|f_t| ≤ μ f_n).
std::optional<CandidateRejection> PlaceInCones(const std::vector<SurfacePatch>& patches, const PlacementContext& ctx,
                                               Placement* out, const ContactSet* set = nullptr);

/// A ranked frictionless set made exact for reporting: placed on its sites' patches (which
/// are extrapolated up to max_offset), the surface described afresh where the contacts
/// ended up (curvature and crease at those new points), placed again on those patches
/// within a quarter of the offset, projected onto the mesh and balanced.
std::optional<CandidateRejection> Polish(const ContactSet& set, const PlacementContext& ctx,
                                         const geometry::SurfaceQuery& query,
                                         const geometry::CurvatureEstimator& curvature, Placement* out);

/// Re-checks a final placement as placed: each tip against the object (penetration
/// tolerance delta, m), each link against the object, tips and links against the table.
std::optional<CandidateRejection> FinalClearance(const Placement& placement,
                                                 const geometry::ClearanceChecker& clearance, const HandModel& hand,
                                                 double delta);

}  // namespace grasp::planner::internal
