#pragma once
/// @file
/// The robustness stage: how a reported grasp's ranking holds up when its contacts are not
/// where the plan put them (issue 15; Dex-Net's robust metrics: J. Mahler et al., "Dex-Net
/// 1.0", ICRA 2016, and "Dex-Net 2.0", RSS 2017, sample the object pose and friction and
/// report the expected quality). Internal to the planner.
///
/// One sample of grasp g (n contacts, list model M):
///  1. each contact point moves by t = σ_p (g₁ d1_C + g₂ d2_C), g ~ N(0, 1), and the surface
///     is described afresh at the mesh point nearest p_OC + t (DescribeSurfaceAt(): normal,
///     principal curvatures and directions); with normal_sigma_deg and curvature_sigma the
///     fit is perturbed further; μ' = max(0, μ + σ_μ g);
///  2. the forces are balanced again as M places a candidate: frictionless, the contacts
///     slide on their new patches to an equilibrium within the planner's reach and normal
///     tilt (Place()), the way a frictionless grasp settles; frictional, the contacts stay
///     and the balanced forces must lie inside the μ' cones (PlaceInCones());
///  3. the sample is ranked as M ranks (Rank(): λ_min of H^s_L or H^r_L on the ranked modes)
///     and, with friction, its Ferrari–Canny ε is computed at the moved points and fitted
///     normals with μ'.
/// A contact that lands near a crease or where the fingertip no longer fits (κ + κ_f ≤ 0)
/// puts its sample out of equilibrium (the model does not hold there). The hand's fit
/// (span, spacing) is not re-checked: this is a measure of the stability model, not of
/// reach.

#include <cstdint>

#include "planner/candidate_ranking.h"
#include "planner/grasp_planner.h"
#include "planner/object_model.h"
#include "planner/placement.h"

namespace grasp::planner::internal {

/// @throws std::invalid_argument naming the field ("request.robustness.samples = -1: ...").
void ValidateRobustness(const RobustnessSettings& settings);

/// The robustness of `grasp` (of the list ranked by `model`, its contacts placed by
/// `ctx`) over settings.samples samples drawn from `seed` (the plan's seed, the list and
/// the grasp's index mixed in by the caller). Deterministic; never throws for valid input.
/// @pre settings.samples > 0, object.plannable().
GraspRobustness EvaluateRobustness(const PlannedGrasp& grasp, const PlacementContext& ctx, StiffnessModel model,
                                   const ObjectModel& object, const RobustnessSettings& settings,
                                   std::uint64_t seed);

}  // namespace grasp::planner::internal
