#include "planner/candidate_proposals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include "planner/candidate_ranking.h"

namespace grasp::planner::internal {
namespace {

/// How far from balancing a set's normals may be to be proposed: three times the tilt the
/// force balance allows, since refinement on the surface closes most of the gap (measured
/// on YCB meshes: looser adds proposals that refinement rejects, not grasps).
double ProposalTilt(double max_tilt) { return 3 * max_tilt; }

struct SiteHash {
  std::size_t operator()(const std::array<int, 5>& a) const {
    std::size_t h = 1469598103934665603ULL;  // FNV-1a
    for (int v : a) h = (h ^ static_cast<std::size_t>(v + 1)) * 1099511628211ULL;
    return h;
  }
};

}  // namespace

/// Lines sharing a voxel meet within about it, which tilts their balance by about
/// voxel / L; 8 max_tilt L leaves that to refinement (measured on YCB meshes: 4 finds 40%
/// of the grasps, 12 no more than 8), and half a site spacing keeps neighbouring sites'
/// lines apart.
double VoxelSize(double spacing, double max_tilt, double L) { return std::max(0.5 * spacing, 8 * max_tilt * L); }

std::vector<ContactSet> Interleave(const std::vector<std::vector<ContactSet>>& lists) {
  std::vector<ContactSet> mixed;
  std::unordered_set<std::array<int, 5>, SiteHash> seen;
  std::size_t longest = 0;
  for (const auto& l : lists) longest = std::max(longest, l.size());
  for (std::size_t i = 0; i < longest; ++i)
    for (const auto& l : lists)
      if (i < l.size() && seen.insert(l[i].site).second) mixed.push_back(l[i]);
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
