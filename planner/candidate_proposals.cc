#include "planner/candidate_proposals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "planner/candidate_ranking.h"

namespace grasp::planner::internal {
namespace {

/// How far from balancing a set's normals may be to be proposed: three times the tilt the
/// force balance allows, since refinement on the surface closes most of the gap (measured
/// on YCB meshes: looser adds proposals that refinement rejects, not grasps).
double ProposalTilt(double max_tilt) { return 3 * max_tilt; }

}  // namespace

/// Lines sharing a voxel meet within about it, which tilts their balance by about
/// voxel / L; 8 max_tilt L leaves that to refinement (measured on YCB meshes: 4 finds 40%
/// of the grasps, 12 no more than 8), and half a site spacing keeps neighbouring sites'
/// lines apart.
double VoxelSize(double spacing, double max_tilt, double L) { return std::max(0.5 * spacing, 8 * max_tilt * L); }

std::vector<ContactSet> Interleave(const std::vector<std::vector<ContactSet>>& lists) {
  // Round-robin over the lists, then keep each set's first occurrence: found by sorting the
  // positions by (set, position), so the first of equal sets is the earliest, without a
  // hash set's allocation per set (it was 4 % of a plan's CPU, serial).
  std::vector<ContactSet> mixed;
  std::size_t longest = 0, total = 0;
  for (const auto& l : lists) {
    longest = std::max(longest, l.size());
    total += l.size();
  }
  mixed.reserve(total);
  for (std::size_t i = 0; i < longest; ++i)
    for (const auto& l : lists)
      if (i < l.size()) mixed.push_back(l[i]);
  std::vector<std::uint32_t> order(mixed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return mixed[a].site < mixed[b].site || (mixed[a].site == mixed[b].site && a < b);
  });
  std::vector<char> first(mixed.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    first[order[k]] = k == 0 || mixed[order[k - 1]].site != mixed[order[k]].site;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < mixed.size(); ++i)
    if (first[i]) mixed[kept++] = mixed[i];
  mixed.resize(kept);
  return mixed;
}

Proposals ProposeCandidates(const PlacementContext& ctx, const ProposalSettings& settings,
                            const std::optional<std::chrono::steady_clock::time_point>& deadline) {
  const HandModel& hand = ctx.hand;
  const NormalLineGrid lines(ctx.sites, VoxelSize(settings.spacing, settings.max_tilt, ctx.L));
  ProposalOptions options;
  options.fingers = hand.fingers;
  options.proposal_tilt = ProposalTilt(settings.max_tilt);
  options.seed = settings.seed;
  options.max_proposals = std::max<long>(4L * settings.max_candidates, 20000);
  // Balanced sub-sets that sums are built from (not ranked themselves).
  auto balanced_subsets = [&](int size) {
    ProposalOptions sub = options;
    sub.fingers = size;
    sub.max_proposals = std::max<long>(settings.max_candidates, 20000);
    return EvaluateProposals(ProposeConcurrentSets(ctx.sites, lines, hand, sub), ctx, sub.max_proposals, deadline,
                             false, StiffnessModel::kFrictionless)
        .accepted;
  };
  std::vector<std::vector<ContactSet>> families{ProposeConcurrentSets(ctx.sites, lines, hand, options)};
  if (hand.fingers >= 3) {
    const std::vector<ContactSet> pairs = balanced_subsets(2);
    if (hand.fingers == 3) families.push_back(MergeParallelPairs(ctx.sites, pairs, hand, settings.spacing, options));
    if (hand.fingers == 4) {
      families.push_back(CombineSets(ctx.sites, pairs, pairs, hand, options));
      // For a real hand only (fingers against a thumb): ideal fingertips rank pairs of pairs
      // above these, and their plans stay as they were.
      if (hand.articulated) families.push_back(ThreeAgainstOne(ctx.sites, pairs, hand, settings.spacing, options));
    }
    if (hand.fingers == 5) families.push_back(CombineSets(ctx.sites, pairs, balanced_subsets(3), hand, options));
  }
  Proposals out;
  out.frictionless = Interleave(families);
  if (hand.friction && *hand.friction > 0) {
    ProposalOptions loose = options;
    loose.proposal_tilt = std::max(options.proposal_tilt, std::atan(*hand.friction));
    loose.seed = settings.seed + 17;
    out.frictional = Interleave({ProposeConcurrentSets(ctx.sites, lines, hand, loose), out.frictionless});
  }
  return out;
}

}  // namespace grasp::planner::internal
