#pragma once
/// @file
/// The planner: from an object mesh and a hand to ranked, collision-free grasps in
/// static equilibrium, ranked by the stability of the seed's spring model.
///
/// Pipeline (docs/planner.md): orient and validate the mesh; sample contact sites
/// (Poisson disk); per site, once: curvature, crease, fingertip and link clearance;
/// propose contact sets whose normal lines nearly meet (a voxel grid of the lines) or
/// that combine antipodal pairs; balance their forces exactly (BalanceForces()); reject
/// sets that break the hand's limits or whose fingers collide; rank by the frictionless
/// stiffness λ_min(H^s_L) about the volume centroid, in parallel; analyse the best fully.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh_validation.h"
#include "geometry/triangle_mesh.h"
#include "planner/hand_model.h"
#include "stability/grasp_analysis.h"

namespace grasp::planner {

struct GraspPlanRequest {
  /// Equilibrium candidates to rank (the budget), > 0.
  int max_candidates{20000};
  /// Grasps to analyse fully and return, best first, > 0.
  int top_k{10};
  std::uint64_t seed{1};
  /// OpenMP threads; 0 uses OpenMP's default. The output does not depend on it.
  int threads{0};
  /// Wall-clock limit (s); 0 for none. Sampling stops at it, and the candidates found so
  /// far are ranked.
  double time_limit{0};
  /// When set, the time limit ends here instead of time_limit after PlanGrasps() starts: a
  /// caller whose limit covers work before planning (loading the mesh) passes its own end.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Spacing of the contact sites (m); 0 chooses sqrt(area / target_sites), at least half
  /// the fingertip radius.
  double site_spacing{0};
  int target_sites{1500};
  /// How far a frictionless contact's normal may be turned from the fitted surface normal
  /// to make the equilibrium exact (deg), > 0. Faceted meshes have normals no better.
  double max_normal_tilt_deg{2.5};
  /// How deep a fingertip may cut into faces near its own contact (m), ≥ 0.
  double penetration_tolerance{2e-4};
  /// Each finger's normal force is at least this fraction of the grip force, in (0, 1].
  double min_force_share{0.1};
  /// Called from the calling thread as each stage starts ("prepare", "sites", "generate",
  /// "rank", "analyse"), e.g. to show progress; may be empty.
  std::function<void(const std::string& stage)> on_stage;
};

/// @throws std::invalid_argument naming the field ("request.top_k = 0: ...").
void ValidateRequest(const GraspPlanRequest& request);

enum class GraspPlanStatus {
  kSuccess,          ///< at least one grasp.
  kNoGrasp,          ///< none found; `message` says which stage ran dry.
  kInvalidMesh,      ///< the mesh cannot be planned on (no area, degenerate).
};
const char* ToString(GraspPlanStatus status);

/// How a candidate's contact set was found.
enum class CandidateFamily {
  kAntipodal,    ///< two contacts on one normal line.
  kConcurrent,   ///< normal lines through one point (within a voxel).
  kPairOfPairs,  ///< two antipodal pairs.
  kPairAndTriple,///< an antipodal pair and a concurrent triple.
  kTwoAgainstOne,///< two fingers on parallel normals against one between them.
};
const char* ToString(CandidateFamily family);

/// One returned grasp.
struct PlannedGrasp {
  /// The contacts as the stability module takes them: positions on the mesh, unit
  /// normals, principal directions and curvatures, the hand's κ_f and springs, forces.
  /// Frictionless grasps: each normal is turned by tilt_deg from the fitted one onto its
  /// force, so the forces are normal and balance exactly. Frictional grasps: the fitted
  /// normals, and forces tilted by tilt_deg inside the friction cones.
  std::vector<stability::Contact> contacts;
  std::vector<int> sites;                         ///< indices of the contact sites used.
  std::vector<Eigen::Vector3d> fingertip_centers;  ///< p_OC + r nhat_C (m, in O).
  std::vector<Eigen::Vector3d> approach;           ///< unit link direction (= nhat_C).
  std::vector<double> tilt_deg;  ///< see `contacts` (deg).
  CandidateFamily family{CandidateFamily::kConcurrent};
  /// The sort key (N/m): λ_min(H^s_L) on the ranked modes for frictionless grasps,
  /// λ_min(H^r_L) for frictional ones.
  double ranking_value{0};
  /// With a friction coefficient: the Ferrari–Canny ε of the contacts
  /// (stability::CalcFerrariCanny(), 4-sided friction pyramids, torques over L).
  std::optional<double> ferrari_canny;
  stability::GraspAnalysis analysis;  ///< the full analysis about the reference point.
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
  /// Seconds per stage: prepare (orient, BVH, curvature tools, sampling), sites, generate,
  /// rank, analyse, with friction rank_frictional and analyse_frictional, and total.
  std::vector<std::pair<std::string, double>> seconds;
};

/// Every reason GraspPlanStats::candidates_rejected and frictional_candidates_rejected can
/// name, in a fixed order: per candidate (no equilibrium within the tilt, outside the
/// friction cones, span, spacing, fingers colliding), then the re-checks of the reported
/// grasps as placed ("final_..."). Tables with one column per reason use this list.
const std::vector<std::string>& CandidateRejectionReasons();

struct GraspPlanResult {
  GraspPlanStatus status{GraspPlanStatus::kNoGrasp};
  std::string message;  ///< why, when not kSuccess; notes otherwise.
  std::vector<PlannedGrasp> grasps;  ///< frictionless equilibrium, best first by H^s.
  /// With hand.friction > 0: contacts on the sites with their own normals and forces
  /// inside the friction cones (tangential parts, so H^s is undefined), best first by H^r.
  std::vector<PlannedGrasp> frictional_grasps;
  /// Of the mesh planned on: oriented, and split flat first if its mean edge exceeded the
  /// fingertip radius (then `triangles` exceeds the input's; see PlanGrasps()).
  geometry::MeshReport mesh_report;
  Eigen::Vector3d reference_point{Eigen::Vector3d::Zero()};  ///< the volume centroid (m, in O).
  double characteristic_length{0};  ///< L (m), one for all grasps.
  GraspPlanStats stats;
  bool is_success() const { return status == GraspPlanStatus::kSuccess; }
};

/// Plans grasps of `hand` on an object mesh (metres, in O) held in memory, e.g. from
/// geometry::LoadMesh() or geometry::MakeMesh(). The mesh is copied and oriented.
/// @throws std::invalid_argument for an invalid hand or request (ValidateHand(),
///   ValidateRequest()). Expected outcomes (no grasp) are in the result's status.
GraspPlanResult PlanGrasps(const geometry::TriangleMesh& mesh, const HandModel& hand,
                           const GraspPlanRequest& request = {});

/// As above, from vertex (#V×3, m) and face (#F×3, zero-based) arrays.
/// @throws std::invalid_argument as geometry::MakeMesh() for bad arrays.
GraspPlanResult PlanGrasps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const HandModel& hand,
                           const GraspPlanRequest& request = {});

}  // namespace grasp::planner
