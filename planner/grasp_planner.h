#pragma once
/// @file
/// The planner: from an object and a hand to ranked, collision-free grasps in static
/// equilibrium, ranked by the stability of the seed's spring model.
///
/// PlanGrasps() is a short sequence of stages (docs/grasp-plan.md, "Pipeline"), each in
/// its own file: prepare the object once (ObjectModel, object_model.h); sample contact
/// sites and decide per site whether a finger fits (contact_sites.h); propose contact sets
/// whose normal lines nearly meet or that sum balanced sub-sets (candidate_proposals.h,
/// contact_sets.h); place, fit and rank them in parallel by λ_min(H^s_L) about the
/// reference point (placement.h, candidate_ranking.h); place the best exactly on the mesh,
/// keep distinct ones and analyse them fully (grasp_selection.h).

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh_validation.h"
#include "geometry/triangle_mesh.h"
#include "planner/hand_model.h"
#include "planner/hand_posing.h"
#include "planner/object_model.h"
#include "planner/rejection.h"
#include "stability/grasp_analysis.h"

namespace grasp::planner {

/// How the reported grasps' robustness is sampled (GraspPlanRequest::robustness): each sample
/// moves every contact along the surface, describes the surface afresh there (normal,
/// principal curvatures), optionally perturbs those and μ further, balances the forces again
/// by the list's model and evaluates it (grasp_robustness.h). Dex-Net's settings are the
/// defaults where it has one (σ 5 mm, σ_μ 0.1, 25 samples).
struct RobustnessSettings {
  /// Perturbed copies per reported grasp; 0 (the default) evaluates none.
  int samples{0};
  /// m, ≥ 0: each contact moves by N(0, σ²) along each of its two tangent directions, then
  /// onto the mesh.
  double position_sigma{0.005};
  /// deg, ≥ 0: each re-fitted normal is turned further by N(0, σ²) about each tangent axis.
  double normal_sigma_deg{0};
  /// ≥ 0: each re-fitted principal curvature is multiplied by 1 + N(0, σ²).
  double curvature_sigma{0};
  /// ≥ 0: μ + N(0, σ²), at least 0, per sample (with a friction coefficient only).
  double friction_sigma{0.1};
};

struct GraspPlanRequest {
  /// Equilibrium candidates to rank (the budget), > 0.
  int max_candidates{20000};
  /// Grasps to return per list, best first, > 0. The first k of a plan with a larger top_k
  /// are the grasps of a plan with top_k = k (see internal::kSelectionBlock).
  int top_k{10};
  /// No two reported grasps of one list have all their contacts (under the best matching)
  /// closer than this (m, ≥ 0); default the hand's tip radius. 0 allows duplicates.
  std::optional<double> min_separation;
  std::uint64_t seed{1};
  /// OpenMP threads; 0 uses OpenMP's default. The output does not depend on it.
  int threads{0};
  /// Wall-clock limit (s); 0 for none. The planner checks it between and inside its stages
  /// (not inside the FCL BVH build); the candidates found by then are ranked, and a plan
  /// that found none ends with kTimeLimit.
  double time_limit{0};
  /// When set, the time limit ends here instead of time_limit after PlanGrasps() starts: a
  /// caller whose limit covers work before planning (loading the mesh) passes its own end.
  /// This is the one deadline; time_limit only sets it when it is not given.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// When set, the plan stops soon after `*cancel` turns true (from any thread): at the next
  /// check of its deadline (between blocks of contact sites, proposals and candidates;
  /// not inside the BVH build or one grasp's analysis), and ends with kCancelled and no
  /// grasps. The flag must outlive the call. Python's plan() sets it on Ctrl-C.
  const std::atomic<bool>* cancel{nullptr};
  /// Spacing of the contact sites (m); 0 chooses sqrt(area / target_sites), at least a
  /// quarter of the fingertip radius.
  double site_spacing{0};
  int target_sites{1500};
  /// How far a frictionless contact's normal may be turned from the fitted surface normal
  /// to make the equilibrium exact (deg), > 0. Faceted meshes have normals no better.
  double max_normal_tilt_deg{2.5};
  /// How deep a fingertip may cut into faces near its own contact (m), ≥ 0.
  double penetration_tolerance{2e-4};
  /// Each finger's normal force is at least this fraction of the grip force, in (0, 1].
  double min_force_share{0.1};
  /// The object's weight, which the grasp must hold (docs/stability-model.md, "External
  /// load"): its mass (kg, > 0), or its density (kg/m³, > 0) times the closed mesh's volume;
  /// at most one. It acts at the volume centroid (the reference point) along `gravity`. Then the
  /// forces balance it (candidates that cannot are rejected by reason: load_needs_friction,
  /// load_needs_pull, load_below_min_force_share, load_outside_friction_cones), the Hessians
  /// that rank include its term, and each grasp reports its load capacity.
  std::optional<double> mass;
  std::optional<double> density;
  /// Gravity (m/s², in O); default -9.81 × the table's normal with a table, else (0, 0, -9.81).
  std::optional<Eigen::Vector3d> gravity;
  /// Robustness of each reported grasp under perturbed contacts (PlannedGrasp::robustness);
  /// off by default (samples = 0). Seeded by `seed` and the grasp's list and index, so a
  /// grasp's figures do not depend on top_k or the thread count.
  RobustnessSettings robustness;
  /// Called from the calling thread as each stage starts, e.g. to show progress; may be
  /// empty.
  std::function<void(PlanStage stage)> on_stage;
};

/// @throws std::invalid_argument naming the field ("request.top_k = 0: ...").
void ValidateRequest(const GraspPlanRequest& request);

enum class GraspPlanStatus {
  kSuccess,          ///< the first recommended grasp is stable by its list's criterion.
  kNoStableGrasp,    ///< grasps found and reported, but none is stable; `message` says why.
  kNoGrasp,          ///< none found; `message` says which stage ran dry.
  kTimeLimit,        ///< the time limit passed before any grasp was found.
  kInvalidMesh,      ///< the mesh cannot be planned on (no area, degenerate).
  kCancelled,        ///< GraspPlanRequest::cancel was set: the plan stopped early, without grasps.
};
const char* ToString(GraspPlanStatus status);

/// How a candidate's contact set was found.
enum class CandidateFamily {
  kAntipodal,    ///< two contacts on one normal line.
  kConcurrent,   ///< normal lines through one point (within a voxel).
  kPairOfPairs,  ///< two antipodal pairs.
  kPairAndTriple,///< an antipodal pair and a concurrent triple.
  kTwoAgainstOne,///< two fingers on parallel normals against one between them.
  kThreeAgainstOne,///< three fingers on parallel normals against one (a thumb) between them.
  kPalmPose,     ///< a real hand's, from a palm pose around the object and its fingers' reach (hand_proposals.h).
};
const char* ToString(CandidateFamily family);

/// A grasp's ranking under perturbed contacts (RobustnessSettings), over its samples.
struct GraspRobustness {
  int samples{0};
  /// Samples whose forces balance by the list's model: frictionless, after the contacts
  /// slide to an equilibrium within the planner's reach and normal tilt, with Eq. 21 holding
  /// (no fingertip slides away); frictional, inside the sample's friction cones at the
  /// sample's points.
  int in_equilibrium{0};
  /// Of those, the ones stable by the list's model (the ranked modes of H^s, or H^r, ≻ 0).
  int stable{0};
  double stable_fraction{0};  ///< stable / samples: the robust stability.
  /// The list's ranking value (N/m) over the samples in equilibrium: its mean and its 10 %
  /// quantile (the ⌈0.1 n⌉-th smallest); none when no sample is in equilibrium.
  std::optional<double> ranking_value_mean, ranking_value_q10;
  /// With a friction coefficient: the Ferrari–Canny ε over all samples (0 where there is no
  /// force closure or no surface fit), mean and 10 % quantile.
  std::optional<double> ferrari_canny_mean, ferrari_canny_q10;
};

/// One returned grasp.
struct PlannedGrasp {
  /// The contacts as the stability module takes them: positions on the mesh, unit
  /// normals, principal directions and curvatures, the hand's κ_f and springs, forces.
  /// Frictionless grasps: each normal is turned by tilt_deg from the fitted one onto its
  /// force, so the forces are normal and balance exactly. Frictional grasps: the fitted
  /// normals, and forces tilted by tilt_deg inside the friction cones.
  std::vector<stability::Contact> contacts;
  std::vector<int> sites;                         ///< indices of the contact sites used.
  std::vector<Eigen::Vector3d> fingertip_centers;  ///< HandModel::FingertipCentre() (m, in O).
  /// Unit approach directions: the way each fingertip moves to reach its contact, into the
  /// object (approach · nhat_C < 0; MoveIt's and GPD's convention). Its finger link runs
  /// from the fingertip centre the other way, -approach, for link_length.
  std::vector<Eigen::Vector3d> approach;
  std::vector<double> tilt_deg;  ///< see `contacts` (deg).
  CandidateFamily family{CandidateFamily::kConcurrent};
  /// The selection block the grasp came from (0-based; internal::kSelectionBlock): a list
  /// is best first within each block, and blocks are closed independently of top_k, so the
  /// first grasps are the same for every top_k.
  int selection_block{0};
  /// The sort key (N/m): λ_min(H^s_L) on the ranked modes for frictionless grasps,
  /// λ_min(H^r_L) for frictional ones.
  double ranking_value{0};
  /// With a friction coefficient: the Ferrari–Canny ε of the contacts
  /// (stability::CalcFerrariCanny(), 4-sided friction pyramids, torques over L).
  std::optional<double> ferrari_canny;
  stability::GraspAnalysis analysis;  ///< the full analysis about the reference point.
  /// With GraspPlanRequest::robustness.samples > 0.
  std::optional<GraspRobustness> robustness;
  /// With a real hand (HandModel::articulated): the palm pose, joint angles, pre-grasp and
  /// joint torques that execute the grasp; fingertip_centers are then its forward kinematics.
  std::optional<HandPosture> hand_posture;
};

/// Counts and times of one run.
struct GraspPlanStats {
  int sites_sampled{0};
  int sites_usable{0};
  std::vector<std::pair<std::string, int>> sites_rejected;  ///< by reason (ToString(SiteRejection)).
  long proposals{0};               ///< contact sets evaluated (for both lists, with friction).
  std::vector<std::pair<std::string, long>> candidates_rejected;  ///< by reason.
  long candidates_ranked{0};       ///< balanced, collision-free: ranked.
  long candidates_stable{0};       ///< of those, H^s ≻ 0 on the ranked modes and Eq. 21 holds.
  /// With friction: candidates whose forces balance inside the friction cones, ranked by H^r.
  long frictional_candidates_ranked{0};
  long frictional_candidates_stable{0};  ///< of those, H^r ≻ 0 on the ranked modes.
  std::vector<std::pair<std::string, long>> frictional_candidates_rejected;
  bool time_limit_reached{false};
  bool budget_reached{false};
  /// With a friction coefficient the frictional stages ran.
  bool frictional_ran{false};
  /// Of the contact sets rejected as "over_max_grip_force" in the rank stages (both lists),
  /// the least peak finger force (N) one of them needed; none when there were none.
  std::optional<double> least_force_over_limit;
  /// A real hand's palm poses (the palm_pose family): how many were tried, why those that
  /// made no set failed, and the distinct sets made, by name (palm_poses, blocked, no_touch,
  /// no_site, unreachable, collides, sets); empty without a URDF hand.
  std::vector<std::pair<std::string, long>> hand_proposals;
  /// Seconds per stage (ToString(PlanStage)), and "total": prepare only when the plan built
  /// the object (PlanGrasps() from a mesh), then sites, generate, rank, analyse, and with
  /// friction rank_frictional and analyse_frictional.
  std::vector<std::pair<std::string, double>> seconds;
};

/// ToString() of every CandidateRejection, in the enum's order: the names that
/// GraspPlanStats::candidates_rejected and frictional_candidates_rejected can hold. Tables
/// with one column per reason use this list.
const std::vector<std::string>& CandidateRejectionReasons();

/// The two lists of a plan.
enum class GraspList {
  kFrictionless,  ///< GraspPlanResult::grasps, ranked by H^s.
  kFrictional,    ///< GraspPlanResult::frictional_grasps, ranked by H^r.
};
/// "grasps", "frictional_grasps": the lists' names in the plan JSON.
const char* ToString(GraspList list);

/// One grasp of a plan: its list and its 0-based index there.
struct GraspReference {
  GraspList list{GraspList::kFrictionless};
  int index{0};
  bool operator==(const GraspReference& o) const { return list == o.list && index == o.index; }
};

struct GraspPlanResult {
  GraspPlanStatus status{GraspPlanStatus::kNoGrasp};
  std::string message;  ///< why, when not kSuccess; notes otherwise.
  std::vector<PlannedGrasp> grasps;  ///< frictionless equilibrium, best first by H^s.
  /// With hand.friction > 0: contacts on the sites with their own normals and forces
  /// inside the friction cones (tangential parts, so H^s is undefined), best first by H^r.
  std::vector<PlannedGrasp> frictional_grasps;
  /// The order to execute grasps in, over both lists (internal::RecommendedOrder()): the
  /// frictionless grasps stable with or without friction, best λ_min(H^s) first; then, with
  /// a friction coefficient, the grasps stable with friction, best λ_min(H^r) first. Only
  /// stable grasps; kSuccess exactly when it is not empty.
  std::vector<GraspReference> recommended;
  /// Conditions a user should hear of (a table that cuts the object, an area centroid for
  /// an open mesh, ...); not errors.
  std::vector<std::string> warnings;
  /// Of the mesh planned on: oriented, and split flat first if its mean edge exceeded the
  /// fingertip radius (then `triangles` exceeds the input's; see PlanGrasps()).
  geometry::MeshReport mesh_report;
  /// The reference point of the stiffness (m, in O): ObjectModel::reference_point(), the
  /// volume centroid of a closed mesh, the area centroid of an open one.
  Eigen::Vector3d reference_point{Eigen::Vector3d::Zero()};
  double characteristic_length{0};  ///< L (m), one for all grasps.
  /// The weight every grasp holds (GraspPlanRequest::mass or density): F = m g at the
  /// reference point (N, m, in O); none without a mass.
  std::optional<stability::ExternalLoad> load;
  double mass{0};  ///< kg, when `load` is set.
  GraspPlanStats stats;
  bool is_success() const { return status == GraspPlanStatus::kSuccess; }
  /// The grasp a reference names. @pre the reference is of this result.
  const PlannedGrasp& at(const GraspReference& r) const {
    return r.list == GraspList::kFrictionless ? grasps.at(r.index) : frictional_grasps.at(r.index);
  }
};

/// Plans grasps of `hand` on a prepared object. The object is only read, so one object may
/// serve several hands, requests and tables. Thread-safe: host threads may call it at once,
/// on one shared object or on their own; each call sets OpenMP's thread count
/// (request.threads) for its own thread only, and the results equal those of the same calls
/// made one after another (tests/planner/concurrent_plans_test.cc).
/// @throws std::invalid_argument for an invalid hand or request (ValidateHand(),
///   ValidateRequest()). Expected outcomes (no grasp, no stable grasp, the time limit) are
///   in the result's status.
GraspPlanResult PlanGrasps(const ObjectModel& object, const HandModel& hand, const GraspPlanRequest& request = {});

/// Prepares `mesh` (m, in O; e.g. from geometry::LoadMesh() or geometry::MakeMesh()) as an
/// ObjectModel with max_mean_edge = hand.tip_radius, then plans on it; the time limit
/// covers the preparation, whose seconds are the stats' "prepare".
GraspPlanResult PlanGrasps(const geometry::TriangleMesh& mesh, const HandModel& hand,
                           const GraspPlanRequest& request = {});

/// As above, from vertex (#V×3, m) and face (#F×3, zero-based) arrays.
/// @throws std::invalid_argument as geometry::MakeMesh() for bad arrays.
GraspPlanResult PlanGrasps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const HandModel& hand,
                           const GraspPlanRequest& request = {});

}  // namespace grasp::planner
