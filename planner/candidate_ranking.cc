#include "planner/candidate_ranking.h"

#include <algorithm>

#include "stability/grasp_stiffness.h"
#include "stability/modal_analysis.h"

namespace grasp::planner::internal {

using stability::Matrix6d;

RankValue Rank(const std::vector<stability::Contact>& contacts, const PlacementContext& ctx, StiffnessModel model) {
  RankValue r;
  if (model == StiffnessModel::kFrictional) {
    const std::optional<stability::Vector6d> spin = stability::FindSpinMode(contacts, ctx.p_ref, ctx.L);
    const stability::RankingValue v =
        stability::CalcRankingValue(stability::CalcRollingStiffness(contacts, ctx.p_ref, ctx.load), ctx.L, spin);
    r.value = v.value;
    r.stable = v.positive_definite;
    return r;
  }
  const stability::ForceScaledStiffness Hs = stability::MakeFrictionlessStiffness(contacts, ctx.p_ref);
  if (!Hs.SlipConditionHolds(1.0)) return r;
  const std::optional<stability::Vector6d> spin = stability::FindSpinMode(contacts, ctx.p_ref, ctx.L);
  Matrix6d H = Hs.At(1.0);
  if (ctx.load) H += stability::CalcLoadStiffness(*ctx.load, ctx.p_ref);  // the weight's own term
  const stability::RankingValue v = stability::CalcRankingValue(H, ctx.L, spin);
  r.value = v.value;
  r.stable = v.positive_definite;
  return r;
}

Evaluation EvaluateProposals(const std::vector<ContactSet>& proposals, const PlacementContext& ctx, long budget,
                             const Deadline& deadline, bool rank,
                             StiffnessModel model) {
  struct Outcome {
    std::optional<CandidateRejection> rejection;
    RankValue rank;
    double peak_normal_force{0};
  };
  constexpr long kBlock = 4096;  // large enough that the barrier per block costs little
  const long total = static_cast<long>(proposals.size());
  Evaluation out;
  std::vector<Outcome> block;
  long taken = 0;
  for (long begin = 0, end = 0; begin < total; begin = end) {
    if (static_cast<long>(out.accepted.size()) >= budget) {
      out.budget_reached = true;
      return out;
    }
    if (deadline.Passed()) {
      out.time_limit_reached = true;
      return out;
    }
    // Once the acceptance rate is known, a block only as large as the rest of the budget
    // needs (with a margin), so little is evaluated past it. Depends on counts only.
    long size = kBlock;
    if (out.evaluated > 0) {
      const double rate = std::max(0.05, static_cast<double>(taken) / static_cast<double>(out.evaluated));
      const double need = static_cast<double>(budget - static_cast<long>(out.accepted.size()));
      size = std::clamp(static_cast<long>(1.2 * need / rate) + 64, 256L, kBlock);
    }
    end = std::min(total, begin + size);
    block.assign(end - begin, Outcome{});
#pragma omp parallel
    {
      Placement placement;  // per thread, reused
      std::vector<SurfacePatch> patches;
#pragma omp for schedule(dynamic, 32)
      for (long i = begin; i < end; ++i) {
        Outcome& e = block[i - begin];
        PatchesOf(proposals[i], ctx.sites, &patches);
        e.rejection = model == StiffnessModel::kFrictional
                          ? PlaceInCones(patches, ctx, &placement, &proposals[i])
                          : Place(patches, ctx, ctx.max_offset, &placement, nullptr, &proposals[i]);
        if (!e.rejection && rank) e.rank = Rank(placement.contacts, ctx, model);
        if (e.rejection == CandidateRejection::kOverMaxGripForce) e.peak_normal_force = placement.peak_normal_force;
      }
    }
    out.evaluated += end - begin;
    for (long i = begin; i < end; ++i) {
      const Outcome& e = block[i - begin];
      if (!e.rejection) ++taken;
      if (e.rejection) {
        ++out.rejected[static_cast<int>(*e.rejection)];
        if (e.rejection == CandidateRejection::kOverMaxGripForce)
          out.least_force_over_limit = std::min(out.least_force_over_limit.value_or(e.peak_normal_force), e.peak_normal_force);
        continue;
      }
      if (static_cast<long>(out.accepted.size()) >= budget) {
        out.budget_reached = true;
        break;
      }
      out.accepted.push_back(proposals[i]);
      out.ranks.push_back(e.rank);
    }
  }
  return out;
}

}  // namespace grasp::planner::internal
