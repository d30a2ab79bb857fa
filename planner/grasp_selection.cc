#include "planner/grasp_selection.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "planner/articulated_hand.h"
#include "planner/hand_posing.h"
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

bool IsPosingRejection(CandidateRejection r) {
  return static_cast<int>(r) >= static_cast<int>(CandidateRejection::kHandUnreachable) &&
         static_cast<int>(r) <= static_cast<int>(CandidateRejection::kHandPregraspBlocked);
}

/// One ranked candidate placed exactly.
struct Placed {
  std::optional<CandidateRejection> rejection;
  Placement placement;
  RankValue rank;
  std::optional<HandPosture> posture;  ///< with a real hand
};

Placed PlaceExactly(const ContactSet& set, const PlacementContext& ctx, const ObjectModel& object,
                    const SelectionSettings& settings, const geometry::SupportPlane* table) {
  Placed p;
  if (settings.model == StiffnessModel::kFrictional) {
    // The sites lie on the mesh with their own normals: nothing to polish.
    std::vector<SurfacePatch> patches;
    PatchesOf(set, ctx.sites, &patches);
    if (PlaceInCones(patches, ctx, &p.placement, &set)) p.rejection = CandidateRejection::kFinalOutsideFrictionCones;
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
  if (ctx.hand.articulated) {
    const PosingContext posing{*ctx.hand.articulated, object.clearance(), table, ctx.p_ref};
    HandPosture posture;
    const ReachStart* first = set.start >= 0 && settings.hand_starts
                                  ? &(*settings.hand_starts)[static_cast<std::size_t>(set.start)]
                                  : nullptr;
    p.rejection = PoseHand(p.placement.contacts, posing, &posture, first);
    if (p.rejection) return p;
    // The fingertips where forward kinematics puts them (a pad's face centre, not the
    // proxy sphere's centre).
    p.placement.centres = posture.fingertip_centres;
    // The hand's own compliance at this posture replaces the nominal springs (issue 13).
    for (std::size_t i = 0; i < posture.fingertip_stiffness.size(); ++i)
      p.placement.contacts[i].K_C = posture.fingertip_stiffness[i];
    p.posture = std::move(posture);
  }
  p.rank = Rank(p.placement.contacts, ctx, settings.model);
  return p;
}

}  // namespace

namespace {

/// The analysis options of one grasp: for a posed URDF hand without a weight, the force scale
/// bounded by its joints' effort limits (the torques τ = Jᵀ f scale with the forces, so
/// |s τ_j| ≤ effort_j); with a weight the torques of the load's share stay, and only the
/// hand's max_grip_force bounds the scan (not yet the efforts).
stability::GraspAnalysisOptions AnalysisOptionsFor(const PlannedGrasp& g, const PlacementContext& ctx,
                                                   stability::GraspAnalysisOptions options) {
  if (!g.hand_posture || !ctx.hand.articulated || options.load) return options;
  const ArticulatedHand& hand = *ctx.hand.articulated;
  double scale = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const double tau = std::abs(g.hand_posture->joint_torques[static_cast<Eigen::Index>(j)]);
    if (hand.joints[j].effort > 0 && tau > 0) scale = std::min(scale, hand.joints[j].effort / tau);
  }
  if (std::isfinite(scale)) options.max_force_scale = scale;
  return options;
}

}  // namespace

Selection SelectGrasps(const Evaluation& ranked, const PlacementContext& ctx, const ObjectModel& object,
                       const SelectionSettings& settings) {
  std::vector<long> order(ranked.accepted.size());
  std::iota(order.begin(), order.end(), 0L);
  // Best first; ties by the contact sites' indices, so the order is total and fixed. Only
  // the first kMaxPlaced are ever placed without a real hand: those are found and sorted
  // (sorting all 19 771 of the mustard bottle took 1.2-1.6 ms of the analyse stage), the
  // same as the head of a full sort since the order is total.
  auto better = [&](long a, long b) {
    if (ranked.ranks[a].value != ranked.ranks[b].value) return ranked.ranks[a].value > ranked.ranks[b].value;
    return ranked.accepted[a] < ranked.accepted[b];
  };
  const std::size_t head = ctx.hand.articulated ? order.size() : std::min(order.size(), std::size_t{kMaxPlaced});
  std::nth_element(order.begin(), order.begin() + head, order.end(), better);
  std::sort(order.begin(), order.begin() + head, better);
  if (ctx.hand.articulated) {
    // A real hand reaches only some families' sets (three fingers against a thumb, say, but
    // seldom two pairs from four sides): the families take turns, each in rank order, so that
    // the placement budget (kMaxPlaced) is not spent on one family the hand cannot pose.
    std::map<CandidateFamily, std::vector<long>> by_family;
    for (long k : order) by_family[ranked.accepted[k].family].push_back(k);
    std::vector<long> turns;
    for (std::size_t round = 0; turns.size() < order.size(); ++round)
      for (const auto& [family, list] : by_family)
        if (round < list.size()) turns.push_back(list[round]);
    order = std::move(turns);
  }
  Selection out;
  std::vector<std::vector<Eigen::Vector3d>> chosen;  // contact points of the grasps in `out`
  const std::size_t top_k = static_cast<std::size_t>(settings.top_k);
  // A block: the placed candidates of consecutive pools, until they give kSelectionBlock
  // distinct grasps (or the candidates run out); sorted by placed value, best first.
  struct Entry {
    long index;  // into ranked.accepted
    Placed placed;
  };
  std::vector<Entry> block;
  int block_index = 0;
  // The block's grasps in order: best first, each at least min_separation from every grasp
  // of the earlier blocks and every better one of this block.
  auto distinct_in_block = [&]() {
    std::vector<std::size_t> order_in_block(block.size());
    std::iota(order_in_block.begin(), order_in_block.end(), 0);
    std::stable_sort(order_in_block.begin(), order_in_block.end(), [&](std::size_t a, std::size_t b) {
      if (block[a].placed.rank.value != block[b].placed.rank.value)
        return block[a].placed.rank.value > block[b].placed.rank.value;
      return ranked.accepted[block[a].index] < ranked.accepted[block[b].index];
    });
    std::vector<std::size_t> kept;
    std::vector<std::vector<Eigen::Vector3d>> seen = chosen;
    for (std::size_t i : order_in_block) {
      std::vector<Eigen::Vector3d> points = ContactPoints(block[i].placed.placement.contacts);
      if (!SeparatedFromAll(points, seen, settings.min_separation)) continue;
      seen.push_back(std::move(points));
      kept.push_back(i);
    }
    return kept;
  };
  auto close_block = [&](const std::vector<std::size_t>& kept) {
    for (std::size_t i : kept) {
      if (out.grasps.size() >= top_k) break;
      const ContactSet& set = ranked.accepted[block[i].index];
      const Placed& p = block[i].placed;
      chosen.push_back(ContactPoints(p.placement.contacts));
      PlannedGrasp& g = out.grasps.emplace_back();
      g.contacts = p.placement.contacts;
      g.sites.assign(set.site.begin(), set.site.begin() + set.size);
      g.fingertip_centers = p.placement.centres;
      for (const Eigen::Vector3d& axis : p.placement.link_axes) g.approach.push_back(-axis);
      for (double tilt : p.placement.tilt) g.tilt_deg.push_back(tilt * 180.0 / M_PI);
      g.family = set.family;
      g.selection_block = block_index;
      g.ranking_value = p.rank.value;
      g.hand_posture = p.posture;
    }
    // Near-duplicates: the block's placed candidates not kept (those past top_k excepted).
    out.rejected[static_cast<int>(CandidateRejection::kNearDuplicate)] +=
        static_cast<long>(block.size() - kept.size());
    block.clear();
    ++block_index;
  };
  // At most kMaxPlaced candidates are placed, however few distinct grasps they give (an object
  // whose candidates all lie within min_separation of each other).
  const std::size_t limit =
      std::min(order.size(), static_cast<std::size_t>(ctx.hand.articulated ? kMaxPlacedWithHand : kMaxPlaced));
  std::optional<geometry::SupportPlane> table;
  if (ctx.hand.table) table.emplace(ctx.hand.table->nhat, ctx.hand.table->offset);
  std::size_t unposed_run = 0;  // placed candidates in a row the real hand could not pose
  for (std::size_t begin = 0; begin < limit && out.grasps.size() < top_k; begin += kSelectionPool) {
    if (settings.deadline.Cancelled()) break;
    const std::size_t end = std::min(limit, begin + kSelectionPool);
    std::vector<Placed> pool(end - begin);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t k = begin; k < end; ++k)
      pool[k - begin] = PlaceExactly(ranked.accepted[order[k]], ctx, object, settings, table ? &*table : nullptr);
    for (std::size_t i = 0; i < pool.size(); ++i) {
      if (pool[i].rejection) {
        ++out.rejected[static_cast<int>(*pool[i].rejection)];
        if (IsPosingRejection(*pool[i].rejection)) ++unposed_run;
      } else {
        block.push_back({order[begin + i], std::move(pool[i])});
        unposed_run = 0;
      }
    }
    // Placing moves each contact by its projection onto the mesh plus at most a quarter of
    // the sliding reach, so the placed values differ from the ranked ones: the block is
    // sorted by them once it is complete.
    const std::vector<std::size_t> kept = distinct_in_block();
    const bool give_up = unposed_run >= static_cast<std::size_t>(kMaxUnposedRun);
    if (kept.size() >= static_cast<std::size_t>(kSelectionBlock) || end == limit || give_up) close_block(kept);
    if (give_up) break;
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
      g.analysis = stability::AnalyzeGrasp(g.contacts, ctx.p_ref, AnalysisOptionsFor(g, ctx, settings.analysis));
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
