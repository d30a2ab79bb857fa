#pragma once
/// @file
/// Contact sets proposed from a real hand's own kinematics (issue 32), beside the
/// free-fingertip families of candidate_proposals.h: palm poses around the object, and at
/// each the sites the fingertips can press on from postures along their own closing paths,
/// in the combination whose forces balance best; the reach then puts every tip exactly on
/// its site and the whole hand is checked clear, so a set is proposed only when the hand can
/// take it, and the posture that took it is the posing's first start. Internal to the
/// planner. Frames: O the object's, B the hand's root link, L a link's.

#include <vector>

#include "planner/contact_sets.h"
#include "planner/contact_sites.h"
#include "planner/deadline.h"
#include "planner/hand_posing.h"
#include "planner/placement.h"

namespace grasp::planner::internal {

/// Approach directions besides the object's six principal ones: a Fibonacci sphere of this
/// many, each with kHandRolls rolls of the palm about it and kHandDepths depths.
inline constexpr int kHandApproachDirections = 48;
inline constexpr int kHandRolls = 4;
inline constexpr int kHandDepths = 3;
/// Why palm poses made no set, summed over them (GraspPlanStats::hand_proposals).
struct HandProposalCounts {
  long shapes{0};        ///< hand shapes (the fingers' spread at the preshape and at its limits).
  long palm_poses{0};    ///< tried (directions × rolls × shapes × depths).
  long blocked{0};       ///< the hand (open, or in its preshape) never clears the object and the table backing out.
  long no_target{0};     ///< a finger presses on no usable site from any of its posture samples.
  long not_balanced{0};  ///< no combination of the fingers' sites balances within the tilt.
  long unreachable{0};   ///< the reach cannot put every tip exactly on its site.
  long collides{0};      ///< a link, the palm or the table in the way at the reached posture.
  long sets{0};          ///< distinct sets proposed.
};

struct HandProposals {
  /// Family kPalmPose; each set's `start` indexes `starts`. Unique, in palm-pose order.
  std::vector<ContactSet> sets;
  /// The posture that reached each set, with the finger at each of its sites (ascending).
  std::vector<ReachStart> starts;
  HandProposalCounts counts;
};

/// Palm poses: the approach along each of the object's principal axes both ways (of the
/// usable sites about posing.p_ref) and kHandApproachDirections others, kHandRolls rolls
/// about each, each in up to three hand shapes: the fingers' variables that the pre-grasp
/// does not open (a spread, a scissor, a thumb's opposition) at the preshape, all at their
/// lower and all at their upper limits. Along each, the hand's preshape tips' centroid on the approach line through
/// p_ref, backed out along it until no body of the hand meets the object or the table (2 cm
/// steps, then halved five times, then 1 mm more): for the open hand (ArticulatedHand::open,
/// how the pre-grasp comes in), for the preshape, and half as far as the preshape's (the
/// reach pulls a palm that is too deep back out): kHandDepths palm poses. At each, every
/// finger's posture samples (the preshape, the open hand, half way between, and a third, two
/// thirds and all of the way from the preshape to the limits of the variables `open` names)
/// each give the site its tip presses on: the usable site facing the pressing direction
/// within 60° (a pad's normal; a sphere's, toward the tips' centroid within 0.9 of its contact
/// cone) whose tip centre (a pad's: the contact) lies nearest the line from the tip along it,
/// a quarter of the distance along the line counted, at most 5 cm, and where the sphere's
/// collision surface touches it (Finger::OnSurface). Of the fingers' sites, the combination
/// (distinct sites) whose forces balance with the least tilt (BalanceForces() with the weight,
/// within atan μ, or 3 max_tilt without friction); one that tilts up to 3 times that moves
/// its most tilted tip to the site within 12 mm (facing within 30° of its own) that balances
/// best, up to 5 times, while that lowers the tilt; the reach onto it from the pose with each
/// finger at its sample (SolveReach()); a sphere whose contact ends off its collision surface
/// slides to the nearest site it touches (twice at most, while the forces balance);
/// and HandCollides() with touching. OpenMP-parallel over palm poses; the result does not
/// depend on the thread count. Stops proposing once cancelled.
HandProposals ProposeFromHand(const PlacementContext& ctx, const PosingContext& posing, const Deadline& deadline);

}  // namespace grasp::planner::internal
