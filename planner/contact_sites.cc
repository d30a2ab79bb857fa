#include "planner/contact_sites.h"

#include <algorithm>
#include <optional>

#include "geometry/surface_point_geometry.h"


namespace grasp::planner {

const char* ToString(SiteRejection reason) {
  switch (reason) {
    case SiteRejection::kUsable: return "usable";
    case SiteRejection::kNoCurvature: return "no_curvature";
    case SiteRejection::kNearCrease: return "near_crease";
    case SiteRejection::kTighterConcavity: return "concavity_tighter_than_fingertip";
    case SiteRejection::kTipPenetrates: return "fingertip_penetrates";
    case SiteRejection::kLinkHits: return "link_hits_object";
    case SiteRejection::kBelowTable: return "below_table";
  }
  return "unknown";
}

namespace {

ContactSite Prepare(const geometry::SurfaceSample& sample, const SiteTools& tools, const HandModel& hand,
                    const std::optional<geometry::SupportPlane>& table, double delta) {
  // The point is on a face already (a surface sample): no projection needed.
  const Eigen::Vector3d& point = sample.p_OS;
  const Eigen::Vector3d facing = geometry::FaceNormal(tools.mesh, sample.face);
  const geometry::SurfaceCurvature curvature = tools.curvature.At(point, &facing);
  ContactSite site;
  site.p_OC = point;
  site.nhat_C = curvature.nhat;
  site.d1_C = curvature.d1;
  site.kappa1 = curvature.kappa1;
  site.kappa2 = curvature.kappa2;
  const double r = hand.tip_radius;
  const double kappa_f = hand.fingertip_curvature();
  const Eigen::Vector3d c_O = hand.FingertipCentre(site.p_OC, site.nhat_C);
  const Eigen::Vector3d link_end = c_O + hand.link_length * site.nhat_C;
  if (!curvature.valid) {
    site.rejection = SiteRejection::kNoCurvature;
  } else if (tools.query.NearCrease(point, hand.crease_reach(), &site.nhat_C)) {
    site.rejection = SiteRejection::kNearCrease;
  } else if (site.kappa2 + kappa_f <= 0 || site.kappa1 + kappa_f <= 0) {
    site.rejection = SiteRejection::kTighterConcavity;
  } else if (tools.clearance.FingertipPenetrates(site.p_OC, site.nhat_C, r, delta)) {
    site.rejection = SiteRejection::kTipPenetrates;
  } else if (table && (table->SphereHits(c_O, r) || table->CapsuleHits(c_O, link_end, hand.finger_link_radius()))) {
    site.rejection = SiteRejection::kBelowTable;
  } else if (hand.link_length > 0 &&
             tools.clearance.LinkHits(c_O, site.nhat_C, hand.finger_link_radius(), hand.link_length)) {
    site.rejection = SiteRejection::kLinkHits;
  }
  return site;
}

}  // namespace

std::vector<ContactSite> PrepareContactSites(const std::vector<geometry::SurfaceSample>& points, const SiteTools& tools,
                                             const HandModel& hand, double penetration_tolerance) {
  std::optional<geometry::SupportPlane> table;
  if (hand.table) table.emplace(hand.table->nhat, hand.table->offset);
  std::vector<ContactSite> sites(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < n; ++i) sites[i] = Prepare(points[i], tools, hand, table, penetration_tolerance);
  return sites;
}

SampledSites SampleContactSites(const ObjectModel& object, const HandModel& hand, double spacing,
                                std::uint64_t seed, double penetration_tolerance,
                                const std::optional<std::chrono::steady_clock::time_point>& deadline) {
  const std::vector<geometry::SurfaceSample> points = object.surface_samples(spacing, seed);
  const SiteTools tools{object.mesh(), object.query(), object.curvature(), object.clearance()};
  SampledSites out;
  constexpr std::size_t kBlock = 256;
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const std::vector<geometry::SurfaceSample> block(
        points.begin() + static_cast<long>(begin), points.begin() + static_cast<long>(std::min(points.size(), begin + kBlock)));
    const std::vector<ContactSite> done = PrepareContactSites(block, tools, hand, penetration_tolerance);
    out.sites.insert(out.sites.end(), done.begin(), done.end());
    if (deadline && std::chrono::steady_clock::now() > *deadline) {
      out.time_limit_reached = true;
      break;
    }
  }
  return out;
}

}  // namespace grasp::planner
