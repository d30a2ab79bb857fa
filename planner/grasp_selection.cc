#include "planner/grasp_selection.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "stability/grasp_quality.h"

namespace grasp::planner::internal {

double ContactSeparation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<int> match(a.size());
  std::iota(match.begin(), match.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // at most 5! = 120 matchings
    double worst = 0;
    for (std::size_t i = 0; i < a.size() && worst < best; ++i) worst = std::max(worst, (a[i] - b[match[i]]).norm());
    best = std::min(best, worst);
  } while (std::next_permutation(match.begin(), match.end()));
  return best;
}

namespace {

std::vector<Eigen::Vector3d> ContactPoints(const std::vector<stability::Contact>& contacts) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(contacts.size());
  for (const stability::Contact& c : contacts) p.push_back(c.p_OC);
  return p;
}

bool SeparatedFromAll(const std::vector<Eigen::Vector3d>& points, const std::vector<std::vector<Eigen::Vector3d>>& chosen,
                      double min_separation) {
  for (const auto& other : chosen)
    if (ContactSeparation(points, other) < min_separation) return false;
  return true;
}

/// One ranked candidate placed exactly.
struct Placed {
  std::optional<CandidateRejection> rejection;
  Placement placement;
  RankValue rank;
};

Placed PlaceExactly(const ContactSet& set, const PlacementContext& ctx, const ObjectModel& object,
                    const SelectionSettings& settings) {
  Placed p;
  if (settings.model == StiffnessModel::kFrictional) {
    // The sites lie on the mesh with their own normals: nothing to polish.
    std::vector<SurfacePatch> patches;
    PatchesOf(set, ctx.sites, &patches);
    if (PlaceInCones(patches, ctx, &p.placement)) p.rejection = CandidateRejection::kFinalOutsideFrictionCones;
  } else {
    p.rejection = Polish(set, ctx, object.query(), object.curvature(), &p.placement);
  }
  if (!p.rejection)
    p.rejection = FinalClearance(p.placement, object.clearance(), ctx.hand, settings.penetration_tolerance);
  if (p.rejection) return p;
  try {  // nothing may leave the parallel loop; contacts the model refuses are a rejection
    stability::ValidateContacts(p.placement.contacts);
  } catch (const std::invalid_argument&) {
    p.rejection = CandidateRejection::kFinalInvalidForModel;
    return p;
  }
  p.rank = Rank(p.placement.contacts, ctx, settings.model);
  return p;
}

}  // namespace

Selection SelectGrasps(const Evaluation& ranked, const PlacementContext& ctx, const ObjectModel& object,
                       const SelectionSettings& settings) {
  std::vector<long> order(ranked.accepted.size());
  std::iota(order.begin(), order.end(), 0L);
  // Best first; ties by the contact sites' indices, so the order is total and fixed.
  std::sort(order.begin(), order.end(), [&](long a, long b) {
    if (ranked.ranks[a].value != ranked.ranks[b].value) return ranked.ranks[a].value > ranked.ranks[b].value;
    return ranked.accepted[a] < ranked.accepted[b];
  });
  Selection out;
  std::vector<std::vector<Eigen::Vector3d>> chosen;
  // Pools are filled in rank order with candidates whose sites are at least min_separation
  // from every pooled candidate's (best matching): the sites are within two site spacings
  // of where the contacts end, so a set whose sites duplicate a better one's would nearly
  // always be a near-duplicate once placed, and placing it would only fill the pool. The
  // pools still depend on the rank order alone, not on top_k.
  std::vector<std::vector<Eigen::Vector3d>> pooled_sites;
  std::size_t cursor = 0;
  auto site_points = [&](const ContactSet& set) {
    std::vector<Eigen::Vector3d> p(set.size);
    for (int i = 0; i < set.size; ++i) p[i] = ctx.sites[set.site[i]].p_OC;
    return p;
  };
  const std::size_t top_k = static_cast<std::size_t>(settings.top_k);
  for (int pool_index = 0; cursor < order.size() && out.grasps.size() < top_k; ++pool_index) {
    std::vector<long> members;
    while (cursor < order.size() && members.size() < static_cast<std::size_t>(kSelectionPool)) {
      const long index = order[cursor++];
      std::vector<Eigen::Vector3d> points = site_points(ranked.accepted[index]);
      if (!SeparatedFromAll(points, pooled_sites, settings.min_separation)) {
        ++out.rejected[static_cast<int>(CandidateRejection::kNearDuplicate)];
        continue;
      }
      pooled_sites.push_back(std::move(points));
      members.push_back(index);
    }
    std::vector<Placed> pool(members.size());
    const long n_members = static_cast<long>(members.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < n_members; ++k) pool[k] = PlaceExactly(ranked.accepted[members[k]], ctx, object, settings);
    // Placing moves each contact by its projection onto the mesh plus at most a quarter of
    // the sliding reach, so the placed values differ from the ranked ones: re-sort the pool.
    std::vector<std::size_t> placed;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      if (pool[i].rejection) ++out.rejected[static_cast<int>(*pool[i].rejection)];
      else placed.push_back(i);
    }
    std::stable_sort(placed.begin(), placed.end(), [&](std::size_t a, std::size_t b) {
      if (pool[a].rank.value != pool[b].rank.value) return pool[a].rank.value > pool[b].rank.value;
      return ranked.accepted[members[a]] < ranked.accepted[members[b]];
    });
    for (std::size_t i : placed) {
      if (out.grasps.size() >= top_k) break;
      std::vector<Eigen::Vector3d> points = ContactPoints(pool[i].placement.contacts);
      if (!SeparatedFromAll(points, chosen, settings.min_separation)) {
        ++out.rejected[static_cast<int>(CandidateRejection::kNearDuplicate)];
        continue;
      }
      chosen.push_back(std::move(points));
      const ContactSet& set = ranked.accepted[members[i]];
      const Placement& placement = pool[i].placement;
      PlannedGrasp& g = out.grasps.emplace_back();
      g.contacts = placement.contacts;
      g.sites.assign(set.site.begin(), set.site.begin() + set.size);
      g.fingertip_centers = placement.centres;
      for (const Eigen::Vector3d& axis : placement.link_axes) g.approach.push_back(-axis);
      for (double tilt : placement.tilt) g.tilt_deg.push_back(tilt * 180.0 / M_PI);
      g.family = set.family;
      g.selection_pool = pool_index;
      g.ranking_value = pool[i].rank.value;
    }
  }
  // The full analysis of the chosen ones only (the force-range scan is the costly part).
  // The contacts were validated above, so nothing should throw here; should anything, it
  // must not leave the parallel loop: the first is rethrown after it.
  const long n = static_cast<long>(out.grasps.size());
  std::vector<std::exception_ptr> failure(out.grasps.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    try {
      PlannedGrasp& g = out.grasps[i];
      g.analysis = stability::AnalyzeGrasp(g.contacts, ctx.p_ref, settings.analysis);
      g.ranking_value = settings.model == StiffnessModel::kFrictional ? g.analysis.frictional.ranking_value
                                                                      : g.analysis.frictionless.ranking_value;
      if (ctx.hand.friction)
        g.ferrari_canny = stability::CalcFerrariCanny(g.contacts, ctx.p_ref, *ctx.hand.friction, ctx.L).epsilon;
    } catch (...) {
      failure[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
  return out;
}

namespace {

/// The verdict a list's criterion reads: for collinear contacts, apart from their spin.
stability::Verdict RankedVerdict(const stability::GraspAnalysis& a) {
  return a.spin_mode && a.verdict_excluding_spin ? *a.verdict_excluding_spin : a.verdict;
}

}  // namespace

std::vector<GraspReference> RecommendedOrder(const std::vector<PlannedGrasp>& grasps,
                                             const std::vector<PlannedGrasp>& frictional_grasps, bool friction,
                                             double min_separation) {
  std::vector<GraspReference> order;
  for (std::size_t i = 0; i < grasps.size(); ++i)
    if (RankedVerdict(grasps[i].analysis) == stability::Verdict::kStableWithOrWithoutFriction)
      order.push_back({GraspList::kFrictionless, static_cast<int>(i)});
  if (!friction) return order;
  struct Candidate {
    GraspReference ref;
    double value;
  };
  std::vector<Candidate> with_friction;
  auto add = [&](const std::vector<PlannedGrasp>& list, GraspList which) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const stability::GraspAnalysis& a = list[i].analysis;
      if (RankedVerdict(a) == stability::Verdict::kStableWithFriction)
        with_friction.push_back({{which, static_cast<int>(i)}, a.frictional.ranking_value});
    }
  };
  add(grasps, GraspList::kFrictionless);
  add(frictional_grasps, GraspList::kFrictional);
  std::stable_sort(with_friction.begin(), with_friction.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value > b.value; });
  auto points_of = [&](const GraspReference& r) {
    return ContactPoints((r.list == GraspList::kFrictionless ? grasps : frictional_grasps)[r.index].contacts);
  };
  std::vector<std::vector<Eigen::Vector3d>> chosen;
  for (const GraspReference& r : order) chosen.push_back(points_of(r));
  for (const Candidate& c : with_friction) {
    std::vector<Eigen::Vector3d> points = points_of(c.ref);
    if (!SeparatedFromAll(points, chosen, min_separation)) continue;
    chosen.push_back(std::move(points));
    order.push_back(c.ref);
  }
  return order;
}

}  // namespace grasp::planner::internal
