#include "planner/contact_sites.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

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

ContactSite Prepare(const geometry::SurfaceSample& sample, const geometry::SurfaceCurvature& curvature,
                    const SiteTools& tools, const HandModel& hand, const std::optional<geometry::SupportPlane>& table,
                    double delta) {
  // The point is on a face already (a surface sample): no projection needed.
  const Eigen::Vector3d& point = sample.p_OS;
  ContactSite site;
  site.p_OC = point;
  site.nhat_C = curvature.nhat;
  site.d1_C = curvature.d1;
  site.kappa1 = curvature.kappa1;
  site.kappa2 = curvature.kappa2;
  site.link_axis = site.nhat_C;
  const double r = hand.tip_radius;
  const double kappa_f = hand.fingertip_curvature();
  const Eigen::Vector3d c_O = hand.FingertipCentre(site.p_OC, site.nhat_C);
  if (!curvature.valid) {
    site.rejection = SiteRejection::kNoCurvature;
  } else if (tools.query.NearCrease(point, hand.crease_reach(), &site.nhat_C)) {
    site.rejection = SiteRejection::kNearCrease;
  } else if (site.kappa2 + kappa_f <= 0 || site.kappa1 + kappa_f <= 0) {
    site.rejection = SiteRejection::kTighterConcavity;
  } else if (tools.clearance.FingertipPenetrates(site.p_OC, site.nhat_C, r, delta)) {
    site.rejection = SiteRejection::kTipPenetrates;
  } else if (table && table->SphereHits(c_O, r)) {
    site.rejection = SiteRejection::kBelowTable;
  } else {
    // The link: along the normal if it fits, else the first direction of the cone that does.
    auto blocked = [&](const Eigen::Vector3d& axis) -> std::optional<SiteRejection> {
      if (table && table->CapsuleHits(c_O, c_O + hand.link_length * axis, hand.finger_link_radius()))
        return SiteRejection::kBelowTable;
      if (hand.link_length > 0 && tools.clearance.LinkHits(c_O, axis, hand.finger_link_radius(), hand.link_length))
        return SiteRejection::kLinkHits;
      return std::nullopt;
    };
    const std::optional<SiteRejection> along_normal = blocked(site.nhat_C);
    if (along_normal) {
      site.rejection = *along_normal;
      const std::optional<Eigen::Vector3d> up = table ? std::optional<Eigen::Vector3d>(hand.table->nhat) : std::nullopt;
      for (const Eigen::Vector3d& axis : LinkAxisCandidates(site.nhat_C, site.d1_C, up)) {
        if (!blocked(axis)) {
          site.link_axis = axis;
          site.rejection = SiteRejection::kUsable;
          break;
        }
      }
    }
  }
  return site;
}

}  // namespace

std::vector<Eigen::Vector3d> LinkAxisCandidates(const Eigen::Vector3d& nhat, const Eigen::Vector3d& d1,
                                                const std::optional<Eigen::Vector3d>& up) {
  // The first azimuth: toward `up` in the tangent plane (when it has a tangent part).
  Eigen::Vector3d first = d1;
  if (up) {
    const Eigen::Vector3d tangent = *up - up->dot(nhat) * nhat;
    if (tangent.norm() > 1e-6) first = tangent.normalized();
  }
  const Eigen::Vector3d second = nhat.cross(first);
  std::vector<Eigen::Vector3d> axes;
  constexpr int kTilts = 3, kAzimuths = 8;
  for (int t = 1; t <= kTilts; ++t) {
    const double tilt = kLinkConeDeg * M_PI / 180.0 * t / kTilts;
    for (int a = 0; a < kAzimuths; ++a) {
      // Azimuths in the order 0, +45°, -45°, +90°, -90°, ... from `first`.
      const int k = (a + 1) / 2 * (a % 2 ? 1 : -1);
      const double phi = 2 * M_PI * k / kAzimuths;
      axes.push_back((std::cos(tilt) * nhat + std::sin(tilt) * (std::cos(phi) * first + std::sin(phi) * second))
                         .normalized());
    }
  }
  return axes;
}

std::vector<ContactSite> PrepareContactSites(const std::vector<geometry::SurfaceSample>& points,
                                             const std::vector<geometry::SurfaceCurvature>& curvature,
                                             const SiteTools& tools, const HandModel& hand,
                                             double penetration_tolerance) {
  if (curvature.size() != points.size())
    throw std::invalid_argument("PrepareContactSites: " + std::to_string(curvature.size()) + " curvature fits for " +
                                std::to_string(points.size()) + " samples");
  std::optional<geometry::SupportPlane> table;
  if (hand.table) table.emplace(hand.table->nhat, hand.table->offset);
  std::vector<ContactSite> sites(points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < n; ++i) sites[i] = Prepare(points[i], curvature[i], tools, hand, table, penetration_tolerance);
  return sites;
}

SampledSites SampleContactSites(const ObjectModel& object, const HandModel& hand, double spacing,
                                std::uint64_t seed, double penetration_tolerance,
                                const Deadline& deadline) {
  const std::vector<geometry::SurfaceSample> points = object.surface_samples(spacing, seed);
  // Fitted while the object was prepared, for the spacing and seed it presampled; else here,
  // a block at a time.
  const std::vector<geometry::SurfaceCurvature> fitted = object.presampled_curvatures(spacing, seed);
  const SiteTools tools{object.mesh(), object.query(), object.curvature(), object.clearance()};
  SampledSites out;
  constexpr std::size_t kBlock = 256;
  for (std::size_t begin = 0; begin < points.size(); begin += kBlock) {
    const auto from = static_cast<long>(begin), to = static_cast<long>(std::min(points.size(), begin + kBlock));
    const std::vector<geometry::SurfaceSample> block(points.begin() + from, points.begin() + to);
    const std::vector<geometry::SurfaceCurvature> curvature =
        fitted.size() == points.size() ? std::vector<geometry::SurfaceCurvature>(fitted.begin() + from, fitted.begin() + to)
                                       : CurvatureAtSamples(object.mesh(), object.curvature(), block);
    const std::vector<ContactSite> done = PrepareContactSites(block, curvature, tools, hand, penetration_tolerance);
    out.sites.insert(out.sites.end(), done.begin(), done.end());
    if (deadline.Passed()) {
      out.time_limit_reached = true;
      break;
    }
  }
  return out;
}

}  // namespace grasp::planner
