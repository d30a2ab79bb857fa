#pragma once
/// @file
/// Contact sites: the sampled surface points a fingertip may be placed on, with
/// everything that depends on the point alone, computed once per point: the surface
/// point, its outward normal and principal curvatures, and whether a finger fits there
/// (fingertip clearance, link clearance along the approach, creases, the table).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/clearance.h"
#include "geometry/curvature.h"
#include "geometry/surface_query.h"
#include "geometry/surface_sampling.h"
#include "planner/deadline.h"
#include "planner/hand_model.h"
#include "planner/object_model.h"

namespace grasp::planner {

/// Why a site cannot hold a finger; kUsable when it can.
enum class SiteRejection {
  kUsable,
  kNoCurvature,       ///< no curvature fit: too few vertices, or a degenerate patch.
  kNearCrease,        ///< a crease or boundary within HandModel::crease_reach(): no smooth contact.
  kTighterConcavity,  ///< κ + κ_f ≤ 0: a concavity tighter than the fingertip.
  kTipPenetrates,     ///< the fingertip sphere cuts into the object elsewhere.
  kLinkHits,          ///< the finger link hits the object along every direction tried.
  kBelowTable,        ///< the fingertip, or the link along every direction tried, reaches into the table.
};
inline constexpr int kSiteRejectionCount = 7;

/// "usable", "no_curvature", "near_crease", "concavity_tighter_than_fingertip",
/// "fingertip_penetrates", "link_hits_object", "below_table".
const char* ToString(SiteRejection reason);

struct ContactSite {
  Eigen::Vector3d p_OC{Eigen::Vector3d::Zero()};    ///< on the mesh (m, in O).
  Eigen::Vector3d nhat_C{Eigen::Vector3d::UnitZ()}; ///< fitted outward unit normal.
  Eigen::Vector3d d1_C{Eigen::Vector3d::UnitX()};   ///< direction of kappa1, ⊥ nhat_C.
  double kappa1{0}, kappa2{0};  ///< principal curvatures (1/m), convex > 0.
  /// Unit direction of the finger link from the fingertip centre (out of the object): the
  /// outward normal when the link fits along it, else the first direction of a fixed search
  /// within kLinkConeDeg of it that fits (FindLinkAxis()). The finger approaches along its
  /// opposite.
  Eigen::Vector3d link_axis{Eigen::Vector3d::UnitZ()};
  SiteRejection rejection{SiteRejection::kUsable};
  /// The link runs along the (fitted) normal. Either way a contact that slides from the site
  /// turns its link with its normal (placement.h).
  bool link_along_normal() const { return link_axis == nhat_C; }
  bool usable() const { return rejection == SiteRejection::kUsable; }
};

/// How far a finger link may turn from the contact normal (deg): a finger approaching more
/// obliquely than this would slide off rather than press.
inline constexpr double kLinkConeDeg = 45.0;

/// The link directions tried for a site whose normal is blocked, in order: tilts of 15°,
/// 30° and 45° from nhat, each at 8 azimuths about it, the first azimuth toward `up` (the
/// table's normal; else d1), so that a finger over a table comes from above. Unit vectors.
std::vector<Eigen::Vector3d> LinkAxisCandidates(const Eigen::Vector3d& nhat, const Eigen::Vector3d& d1,
                                                const std::optional<Eigen::Vector3d>& up);

/// The object-side tools a site needs, built once per mesh.
struct SiteTools {
  const geometry::TriangleMesh& mesh;  ///< oriented outward.
  const geometry::SurfaceQuery& query;
  const geometry::CurvatureEstimator& curvature;
  const geometry::ClearanceChecker& clearance;
};

/// Decides at each point whether a finger of `hand` fits there (OpenMP-parallel; the result
/// does not depend on the thread count).
/// @param samples  points on the mesh's faces (m, in O) with their faces, e.g. from
///   geometry::SampleSurfacePoissonDisk(); used as they are, not projected.
/// @param curvature  the surface fitted at each sample, CurvatureAtSamples() (same size).
/// @param penetration_tolerance  δ (m) ≥ 0: how deep the fingertip may cut into faces
///   near its contact (faceting).
std::vector<ContactSite> PrepareContactSites(const std::vector<geometry::SurfaceSample>& samples,
                                             const std::vector<geometry::SurfaceCurvature>& curvature,
                                             const SiteTools& tools, const HandModel& hand,
                                             double penetration_tolerance);

/// The sites stage: Poisson-disk samples of spacing `spacing` (m) on the object's surface
/// (seeded), each described once (the object's presampled curvature fits, or
/// CurvatureAtSamples()) and checked once (PrepareContactSites()), in blocks of a few hundred
/// so that the deadline is checked between them.
struct SampledSites {
  std::vector<ContactSite> sites;
  bool time_limit_reached{false};  ///< the deadline passed; `sites` holds those done by then.
};
/// @pre object.plannable().
SampledSites SampleContactSites(const ObjectModel& object, const HandModel& hand, double spacing,
                                std::uint64_t seed, double penetration_tolerance,
                                const Deadline& deadline);

}  // namespace grasp::planner
