#include "planner/rejection.h"

namespace grasp::planner {

const char* ToString(CandidateRejection reason) {
  switch (reason) {
    case CandidateRejection::kNoEquilibrium: return "no_equilibrium_within_tilt";
    case CandidateRejection::kOutsideFrictionCones: return "outside_friction_cones";
    case CandidateRejection::kSpan: return "hand_span_exceeded";
    case CandidateRejection::kSpacing: return "fingertips_too_close";
    case CandidateRejection::kFingersCollide: return "fingers_collide";
    case CandidateRejection::kFinalNoEquilibriumOnMesh: return "final_no_equilibrium_on_mesh";
    case CandidateRejection::kFinalNearCrease: return "final_contact_near_crease";
    case CandidateRejection::kFinalTighterConcavity: return "final_concavity_tighter_than_fingertip";
    case CandidateRejection::kFinalTipPenetrates: return "final_fingertip_penetrates";
    case CandidateRejection::kFinalLinkHits: return "final_link_hits_object";
    case CandidateRejection::kFinalBelowTable: return "final_below_table";
    case CandidateRejection::kFinalOutsideFrictionCones: return "final_outside_friction_cones";
    case CandidateRejection::kFinalInvalidForModel: return "final_contacts_invalid_for_the_model";
    case CandidateRejection::kHandUnreachable: return "hand_unreachable";
    case CandidateRejection::kHandSelfCollision: return "hand_self_collision";
    case CandidateRejection::kHandBelowTable: return "hand_below_table";
    case CandidateRejection::kHandHitsObject: return "hand_hits_object";
    case CandidateRejection::kHandEffortLimit: return "hand_effort_limit";
    case CandidateRejection::kHandPregraspBlocked: return "hand_pregrasp_blocked";
    case CandidateRejection::kNearDuplicate: return "near_duplicate";
    case CandidateRejection::kLoadNeedsFriction: return "load_needs_friction";
    case CandidateRejection::kLoadNeedsPull: return "load_needs_pull";
    case CandidateRejection::kLoadBelowMinShare: return "load_below_min_force_share";
    case CandidateRejection::kLoadOutsideCones: return "load_outside_friction_cones";
    case CandidateRejection::kOverMaxGripForce: return "over_max_grip_force";
  }
  return "unknown";
}

std::vector<std::pair<std::string, long>> NamedCounts(const RejectionCounts& counts) {
  std::vector<std::pair<std::string, long>> named;
  for (int k = 0; k < kCandidateRejectionCount; ++k)
    if (counts[k] != 0) named.emplace_back(ToString(static_cast<CandidateRejection>(k)), counts[k]);
  return named;
}

const char* ToString(PlanStage stage) {
  switch (stage) {
    case PlanStage::kPrepare: return "prepare";
    case PlanStage::kSites: return "sites";
    case PlanStage::kGenerate: return "generate";
    case PlanStage::kRank: return "rank";
    case PlanStage::kAnalyse: return "analyse";
    case PlanStage::kRankFrictional: return "rank_frictional";
    case PlanStage::kAnalyseFrictional: return "analyse_frictional";
    case PlanStage::kRobustness: return "robustness";
  }
  return "unknown";
}

}  // namespace grasp::planner
