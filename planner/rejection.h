#pragma once
/// @file
/// Why a proposed contact set is not reported, and the planner's stages: one enum each,
/// with the names the outputs use (the plan JSON's stats, grasp-bench's columns).

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace grasp::planner {

/// Why a proposed contact set did not become a reported grasp.
enum class CandidateRejection {
  // In the rank stage, for every proposal:
  kNoEquilibrium,          ///< no force balance within the normal tilt (or the friction cones' loose tilt).
  kOutsideFrictionCones,   ///< balanced forces outside the friction cones (frictional list).
  kSpan,                   ///< two fingertip centres farther apart than the hand's span.
  kSpacing,                ///< two fingertip centres closer than the hand's spacing.
  kFingersCollide,         ///< a tip or link of one finger hits another finger.
  // In the analyse stage, re-checking the best as placed on the mesh:
  kFinalNoEquilibriumOnMesh,  ///< placed on the mesh, the forces no longer balance within the tilt.
  kFinalNearCrease,           ///< a placed contact lies near a crease (or its curvature fit failed).
  kFinalTighterConcavity,     ///< a placed contact lies in a concavity tighter than the tip.
  kFinalTipPenetrates,        ///< a placed fingertip cuts into the object.
  kFinalLinkHits,             ///< a placed finger link hits the object.
  kFinalBelowTable,           ///< a placed tip or link reaches into the table.
  kFinalOutsideFrictionCones, ///< placed, the forces leave the friction cones.
  kFinalInvalidForModel,      ///< the placed contacts are not valid input for the stiffness model.
  // Posing a real hand (HandModel::articulated; hand_posing.h), in the order checked:
  kHandUnreachable,      ///< no palm pose and joint angles within the limits put every fingertip on its contact.
  kHandSelfCollision,    ///< reached, but two links of the hand intersect.
  kHandBelowTable,       ///< reached, but a link reaches into the table.
  kHandHitsObject,       ///< reached, but a link other than a fingertip at its contact hits the object.
  kHandEffortLimit,      ///< reached, but a joint needs more than its effort limit to hold the forces.
  kHandPregraspBlocked,  ///< reached, but the pre-grasp or the approach from it collides.
  kNearDuplicate,  ///< every contact within min_separation of a better reported grasp's (best matching).
  // With an external load (GraspPlanRequest::mass or density), in the rank and analyse stages:
  kLoadNeedsFriction,  ///< frictionless list: normal forces cannot carry the load within the normal tilt.
  kLoadNeedsPull,      ///< a finger would have to pull to carry the load.
  kLoadBelowMinShare,  ///< carrying the load leaves a finger below min_force_share of the grip force.
  kLoadOutsideCones,   ///< frictional list: the forces that carry the load leave the friction cones.
  // In the rank and analyse stages, with or without a load:
  kOverMaxGripForce,  ///< a finger would press harder than the hand's max_grip_force (HandModel).
};
inline constexpr int kCandidateRejectionCount = 25;

/// "no_equilibrium_within_tilt", "outside_friction_cones", "hand_span_exceeded",
/// "fingertips_too_close", "fingers_collide", "final_no_equilibrium_on_mesh",
/// "final_contact_near_crease", "final_concavity_tighter_than_fingertip",
/// "final_fingertip_penetrates", "final_link_hits_object", "final_below_table",
/// "final_outside_friction_cones", "final_contacts_invalid_for_the_model",
/// "hand_unreachable", "hand_self_collision", "hand_below_table", "hand_hits_object",
/// "hand_effort_limit", "hand_pregrasp_blocked", "near_duplicate", "load_needs_friction",
/// "load_needs_pull", "load_below_min_force_share", "load_outside_friction_cones",
/// "over_max_grip_force".
const char* ToString(CandidateRejection reason);

/// Counts indexed by CandidateRejection.
using RejectionCounts = std::array<long, kCandidateRejectionCount>;

/// The non-zero counts as (ToString(reason), count), in the enum's order.
std::vector<std::pair<std::string, long>> NamedCounts(const RejectionCounts& counts);

/// The planner's stages, in the order they run.
enum class PlanStage {
  kPrepare,            ///< orient, validate, BVH and surface tools (only when the plan builds the object).
  kSites,              ///< sample contact sites and decide per site whether a finger fits.
  kGenerate,           ///< propose contact sets.
  kRank,               ///< balance, fit and rank the frictionless candidates in parallel.
  kAnalyse,            ///< place the best on the mesh, pick distinct ones, analyse them fully.
  kRankFrictional,     ///< as kRank for the frictional candidates (with a friction coefficient).
  kAnalyseFrictional,  ///< as kAnalyse for them.
  kRobustness,         ///< the reported grasps' robustness samples (when requested).
};
/// "prepare", "sites", "generate", "rank", "analyse", "rank_frictional", "analyse_frictional",
/// "robustness".
const char* ToString(PlanStage stage);

}  // namespace grasp::planner
