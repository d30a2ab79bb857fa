#pragma once
/// @file
/// The analyse stage: the ranked candidates placed exactly on the mesh, re-checked as
/// placed, reduced to distinct grasps, and analysed fully; and the recommended order over
/// both lists. Internal to the planner.

#include <Eigen/Core>
#include <vector>

#include "planner/candidate_ranking.h"
#include "planner/grasp_planner.h"
#include "planner/hand_posing.h"
#include "planner/object_model.h"
#include "planner/placement.h"
#include "stability/grasp_analysis.h"

namespace grasp::planner::internal {

/// How far apart two grasps' contacts are, as a set: the smallest, over the one-to-one
/// matchings of a's contacts to b's, of the largest distance of a matched pair (m). +∞ when
/// the sizes differ. Two grasps closer than a separation s have every contact within s of
/// a contact of the other (under the best matching).
double ContactSeparation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

/// Candidates are placed exactly in pools of kSelectionPool, in rank order (in parallel
/// within a pool). The placed candidates of consecutive pools form a block, closed as soon as
/// it holds kSelectionBlock distinct grasps (or the candidates run out); a block's grasps
/// are reported best first by their placed value. Neither depends on top_k, so the list for
/// a smaller top_k is a prefix of the list for a larger one (the first grasp is the same for
/// every top_k), and a list is best first within each block: for top_k ≤ kSelectionBlock,
/// best first throughout.
inline constexpr int kSelectionPool = 16;
inline constexpr int kSelectionBlock = 10;
/// At most this many ranked candidates are placed per list (a fixed point of the rank
/// order, so the prefix property holds): an object whose candidates are all near-duplicates
/// of a few would otherwise have every candidate placed.
inline constexpr int kMaxPlaced = 1024;
/// With a real hand most placed candidates are not reachable or collide when posed: more are
/// placed before the list is given up.
inline constexpr int kMaxPlacedWithHand = 4096;
/// ... but a list is given up after this many placed candidates in a row that the hand cannot
/// pose (a fixed point of the order too, so the prefix property holds).
inline constexpr int kMaxUnposedRun = 1024;

struct SelectionSettings {
  StiffnessModel model{StiffnessModel::kFrictionless};
  int top_k{10};
  double min_separation{0};         ///< m, ≥ 0 (see ContactSeparation()).
  double penetration_tolerance{0};  ///< m, see GraspPlanRequest.
  stability::GraspAnalysisOptions analysis;
  /// Once cancelled (Deadline::Cancelled()), the placing stops between pools; the time
  /// limit does not stop it (the best candidates found by then are still reported).
  Deadline deadline;
  /// The postures of hand-first sets (ContactSet::start), each tried first when its set is posed.
  const std::vector<ReachStart>* hand_starts{nullptr};
};

struct Selection {
  std::vector<PlannedGrasp> grasps;  ///< distinct, best first within each pool.
  RejectionCounts rejected{};        ///< of the candidates examined.
};

/// Places the ranked candidates (`ranked`, from EvaluateProposals() with ranking) on the
/// mesh in rank order (frictionless: Polish(); frictional: PlaceInCones() on the sites),
/// re-checks them as placed (FinalClearance()), keeps the first top_k that are at least
/// min_separation from every better one, and analyses those fully (AnalyzeGrasp() about
/// ctx.p_ref, and the Ferrari–Canny ε with a friction coefficient). OpenMP-parallel; the
/// result does not depend on the thread count.
Selection SelectGrasps(const Evaluation& ranked, const PlacementContext& ctx, const ObjectModel& object,
                       const SelectionSettings& settings);

/// The grasps stable by their list's criterion, in one order (GraspPlanResult::recommended):
/// first the frictionless list's grasps that are stable with or without friction (H^s ≻ 0
/// and Eq. 21; for two fingers apart from the spin about their line), best λ_min(H^s)
/// first; then, when the hand has a friction coefficient, the grasps of either list stable
/// with friction only (H^r ≻ 0), best λ_min(H^r) first, leaving out any within
/// min_separation of one already in the order. Unstable grasps are not recommended.
std::vector<GraspReference> RecommendedOrder(const std::vector<PlannedGrasp>& grasps,
                                             const std::vector<PlannedGrasp>& frictional_grasps, bool friction,
                                             double min_separation);

}  // namespace grasp::planner::internal
