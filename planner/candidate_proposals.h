#pragma once
/// @file
/// The generate stage: the contact sets to rank, from every family that can be in
/// equilibrium for the hand's number of fingers, mixed so that a budget smaller than all
/// takes from each. Internal to the planner.

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "planner/contact_sets.h"
#include "planner/deadline.h"
#include "planner/placement.h"

namespace grasp::planner::internal {

struct ProposalSettings {
  double spacing{0};        ///< contact-site spacing (m): the search radius of MergeParallelPairs().
  double max_tilt{0};       ///< rad, as PlacementContext::max_tilt.
  long max_candidates{0};   ///< the rank stage's budget.
  std::uint64_t seed{1};
};

struct Proposals {
  std::vector<ContactSet> frictionless;  ///< for the frictionless list.
  /// With a friction coefficient: sets whose forces may balance inside the friction cones
  /// on the sites as they are (proposed more loosely), then the frictionless ones.
  std::vector<ContactSet> frictional;
};

/// Interleaves proposal lists, so that a budget smaller than all takes from each, and keeps
/// the first of any contact set that two lists propose.
std::vector<ContactSet> Interleave(const std::vector<std::vector<ContactSet>>& lists);

/// The voxel edge of the normal-line grid (m), see the definition.
double VoxelSize(double spacing, double max_tilt, double L);

/// Proposes the sets: concurrent normal lines of ctx.hand.fingers sites, and sums of
/// balanced sub-sets (2 against 1 for three fingers, pairs of pairs for four, a pair and a
/// triple for five; the sub-sets are balanced with EvaluateProposals()).
Proposals ProposeCandidates(const PlacementContext& ctx, const ProposalSettings& settings,
                            const Deadline& deadline);

}  // namespace grasp::planner::internal
