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

/// A hash of a set's site indices (unused entries are -1), for the table below.
std::uint64_t SiteHash(const std::array<int, 5>& site) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (const int s : site) h = (h ^ static_cast<std::uint32_t>(s)) * 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 31);
}

}  // namespace

/// Lines sharing a voxel meet within about it, which tilts their balance by about
/// voxel / L; 8 max_tilt L leaves that to refinement (measured on YCB meshes: 4 finds 40%
/// of the grasps, 12 no more than 8), and half a site spacing keeps neighbouring sites'
/// lines apart.
double VoxelSize(double spacing, double max_tilt, double L) { return std::max(0.5 * spacing, 8 * max_tilt * L); }

std::vector<ContactSet> Interleave(const std::vector<std::vector<ContactSet>>& lists) {
  // Round-robin over the lists, keeping each set's first occurrence: the sets kept so far
  // are found in an open-addressing table of their indices in the output. It replaced a sort
  // of all positions (20-30 ms of serial time on a 16k-triangle mesh, most of it cache misses
  // and fresh pages for the copies), and a hash set with an allocation per set before that.
  std::size_t longest = 0, total = 0;
  for (const auto& l : lists) {
    longest = std::max(longest, l.size());
    total += l.size();
  }
  std::vector<ContactSet> kept;
  kept.reserve(total);
  constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  int bits = 4;
  while ((std::size_t{1} << bits) < total + total / 2) ++bits;  // load at most 2/3
  const std::size_t mask = (std::size_t{1} << bits) - 1;
  std::vector<std::uint32_t> table(mask + 1, kEmpty);
  for (std::size_t i = 0; i < longest; ++i) {
    for (const auto& l : lists) {
      if (i >= l.size()) continue;
      const ContactSet& set = l[i];
      std::size_t slot = SiteHash(set.site) >> (64 - bits);
      while (table[slot] != kEmpty && kept[table[slot]].site != set.site) slot = (slot + 1) & mask;
      if (table[slot] != kEmpty) continue;  // an earlier list or position proposed it
      table[slot] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(set);
    }
  }
  return kept;
}

Proposals ProposeCandidates(const PlacementContext& ctx, const ProposalSettings& settings,
                            const Deadline& deadline) {
  const HandModel& hand = ctx.hand;
  const NormalLineGrid lines(ctx.sites, VoxelSize(settings.spacing, settings.max_tilt, ctx.L));
  ProposalOptions options;
  options.fingers = hand.fingers;
  options.proposal_tilt = ProposalTilt(settings.max_tilt);
  options.seed = settings.seed;
  options.deadline = deadline;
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
  // Moved in, not listed in braces: an initializer list would copy the largest list.
  std::vector<std::vector<ContactSet>> families;
  families.push_back(ProposeConcurrentSets(ctx.sites, lines, hand, options));
  // Cancelled (GraspPlanRequest::cancel): the plan ends after this stage; skip the rest.
  if (deadline.Cancelled()) return {};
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
  if (deadline.Cancelled()) return {};
  Proposals out;
  out.frictionless = Interleave(families);
  if (hand.friction && *hand.friction > 0) {
    ProposalOptions loose = options;
    loose.proposal_tilt = std::max(options.proposal_tilt, std::atan(*hand.friction));
    loose.seed = settings.seed + 17;
    std::vector<std::vector<ContactSet>> lists;
    lists.push_back(ProposeConcurrentSets(ctx.sites, lines, hand, loose));
    if (deadline.Cancelled()) return {};
    lists.push_back(out.frictionless);
    out.frictional = Interleave(lists);
  }
  return out;
}

}  // namespace grasp::planner::internal
