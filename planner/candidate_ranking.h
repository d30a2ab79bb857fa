#pragma once
/// @file
/// The rank stage: every proposed contact set placed, fitted and given its ranking value,
/// in parallel, until the budget of candidates is met. Internal to the planner.

#include <chrono>
#include <limits>
#include <optional>
#include <vector>

#include "planner/contact_sets.h"
#include "planner/deadline.h"
#include "planner/placement.h"
#include "planner/rejection.h"
#include "stability/contact.h"

namespace grasp::planner::internal {

/// Which stiffness model a list of candidates is in equilibrium for and ranked by.
enum class StiffnessModel {
  kFrictionless,  ///< normal forces; ranked by λ_min(H^s_L) (Eqs. 16–20)
  kFrictional,    ///< forces inside the friction cones; ranked by λ_min(H^r_L) (Eq. 23)
};

/// A candidate's ranking value (N/m) and whether it is stable by its model.
struct RankValue {
  double value{-std::numeric_limits<double>::infinity()};
  bool stable{false};
};

/// The ranking key of placed contacts: λ_min(H_L) on the ranked modes about ctx.p_ref (all
/// six, or the five other than a collinear grasp's spin); for H^s, -∞ when Eq. 21 fails
/// somewhere (the fingertip slides away). Never throws.
RankValue Rank(const std::vector<stability::Contact>& contacts, const PlacementContext& ctx, StiffnessModel model);

/// What EvaluateProposals() found.
struct Evaluation {
  std::vector<ContactSet> accepted;  ///< placed and fitted, in proposal order.
  std::vector<RankValue> ranks;      ///< of `accepted` (when ranked).
  RejectionCounts rejected{};        ///< the proposals that were not accepted, by reason.
  long evaluated{0};                 ///< proposals evaluated.
  /// The least peak finger force (N, Placement::peak_normal_force) of the proposals rejected
  /// as over the hand's max_grip_force: what the easiest of them would need.
  std::optional<double> least_force_over_limit;
  bool budget_reached{false};
  bool time_limit_reached{false};
};

/// Evaluates proposals in blocks, in parallel (OpenMP), until `budget` candidates are
/// accepted (taken in proposal order, so the result does not depend on the thread count)
/// or the deadline passes. With `rank`, each accepted candidate is ranked by `model`.
Evaluation EvaluateProposals(const std::vector<ContactSet>& proposals, const PlacementContext& ctx, long budget,
                             const Deadline& deadline, bool rank,
                             StiffnessModel model);

}  // namespace grasp::planner::internal
