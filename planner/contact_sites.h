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
  kLinkHits,          ///< the finger link along the approach hits the object.
  kBelowTable,        ///< the fingertip or the link reaches into the table.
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
  SiteRejection rejection{SiteRejection::kUsable};
  bool usable() const { return rejection == SiteRejection::kUsable; }
};

/// The object-side tools a site needs, built once per mesh.
struct SiteTools {
  const geometry::TriangleMesh& mesh;  ///< oriented outward.
  const geometry::SurfaceQuery& query;
  const geometry::CurvatureEstimator& curvature;
  const geometry::ClearanceChecker& clearance;
};

/// Describes the surface at each point and decides whether a finger of `hand` fits there
/// (OpenMP-parallel; the result does not depend on the thread count).
/// @param samples  points on the mesh's faces (m, in O) with their faces, e.g. from
///   geometry::SampleSurfacePoissonDisk(); used as they are, not projected.
/// @param penetration_tolerance  δ (m) ≥ 0: how deep the fingertip may cut into faces
///   near its contact (faceting).
std::vector<ContactSite> PrepareContactSites(const std::vector<geometry::SurfaceSample>& samples,
                                             const SiteTools& tools,
                                             const HandModel& hand, double penetration_tolerance);

/// The sites stage: Poisson-disk samples of spacing `spacing` (m) on the object's surface
/// (seeded), each described and checked once (PrepareContactSites()), in blocks of a few
/// hundred so that the deadline is checked between them.
struct SampledSites {
  std::vector<ContactSite> sites;
  bool time_limit_reached{false};  ///< the deadline passed; `sites` holds those done by then.
};
/// @pre object.plannable().
SampledSites SampleContactSites(const ObjectModel& object, const HandModel& hand, double spacing,
                                std::uint64_t seed, double penetration_tolerance,
                                const std::optional<std::chrono::steady_clock::time_point>& deadline);

}  // namespace grasp::planner
