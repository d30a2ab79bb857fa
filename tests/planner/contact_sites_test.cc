// PrepareContactSites() / SampleContactSites(): per site, once, whether a finger fits.
#include "planner/contact_sites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "planner/object_model.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::planner {
namespace {

using Eigen::Vector3d;

int Count(const std::vector<ContactSite>& sites, SiteRejection r) {
  return static_cast<int>(std::count_if(sites.begin(), sites.end(), [&](const ContactSite& s) { return s.rejection == r; }));
}

geometry::TriangleMesh Sphere(double radius) {
  geometry::TriangleMesh m = geometry::testing::MakeCubeSphere(24);
  m.V *= radius;
  return m;
}

TEST(ContactSitesTest, EverySiteOfASphereHoldsAFingertip) {
  const ObjectModel object(Sphere(0.04));
  const SampledSites s = SampleContactSites(object, HandModel{}, 0.006, 1, 2e-4, Deadline{});
  ASSERT_GT(s.sites.size(), 100u);
  EXPECT_EQ(Count(s.sites, SiteRejection::kUsable), static_cast<int>(s.sites.size()));
  for (const ContactSite& site : s.sites) {
    EXPECT_NEAR(site.p_OC.norm(), 0.04, 2e-4);
    EXPECT_GT(site.nhat_C.dot(site.p_OC.normalized()), 0.999);  // outward, radial
    EXPECT_NEAR(site.kappa1, 25.0, 1.0);
    EXPECT_NEAR(site.kappa2, 25.0, 1.0);
  }
}

TEST(ContactSitesTest, ATableRejectsTheSitesItsFingersWouldReachInto) {
  // A table 5 mm under a sphere of 40 mm: on the lower half a tip fits down to 44° below
  // the equator, but a link along the normal points down into the table; tilted up within
  // the cone it clears.
  HandModel hand;
  const double floor = -0.045;
  hand.table = TablePlane{Vector3d::UnitZ(), floor};
  const ObjectModel object(Sphere(0.04));
  const SampledSites s = SampleContactSites(object, hand, 0.006, 1, 2e-4, Deadline{});
  int tilted = 0;
  for (const ContactSite& site : s.sites) {
    const Vector3d centre = hand.FingertipCentre(site.p_OC, site.nhat_C);
    auto link_reaches = [&](const Vector3d& axis) {
      const double lowest = std::min(centre.z(), (centre + hand.link_length * axis).z());
      return lowest - hand.finger_link_radius() < floor;
    };
    const bool tip_reaches = centre.z() - hand.tip_radius < floor;
    if (site.usable()) {
      // Clear of the table along its link, within the cone about its normal.
      EXPECT_FALSE(tip_reaches || link_reaches(site.link_axis)) << site.p_OC.transpose();
      EXPECT_GE(site.link_axis.dot(site.nhat_C), std::cos(kLinkConeDeg * M_PI / 180) - 1e-12);
      if (!site.link_along_normal()) {
        ++tilted;
        EXPECT_TRUE(link_reaches(site.nhat_C));  // tilted only where the normal is blocked
      }
    } else if (site.rejection == SiteRejection::kBelowTable) {
      // Every direction tried reaches into the table.
      bool all = link_reaches(site.nhat_C);
      for (const Vector3d& axis : LinkAxisCandidates(site.nhat_C, site.d1_C, Vector3d::UnitZ()))
        all = all && link_reaches(axis);
      EXPECT_TRUE(tip_reaches || all) << site.p_OC.transpose();
    }
  }
  EXPECT_GT(Count(s.sites, SiteRejection::kBelowTable), 0);
  EXPECT_GT(tilted, 20);
}

TEST(ContactSitesTest, AConcavityTighterThanTheTipIsRejected) {
  // The torus's hole: along the major circle it curves cos v / ρ (ρ = R + r cos v, the
  // distance from the axis), -40 1/m at the inner equator; a tip of 30 mm (κ_f = 33 1/m)
  // does not fit where that is below -33 (ρ < 27.3 mm), one of 10 mm (100 1/m) fits
  // everywhere. Checked within ρ < 26 mm (below -36.9 1/m), clear of the fit's error.
  const ObjectModel object(geometry::testing::MakeTorus(0.05, 0.025, 96, 48));
  HandModel big;
  big.tip_radius = 0.03;
  big.max_span = 0.5;
  const SampledSites s = SampleContactSites(object, big, 0.006, 1, 2e-4, Deadline{});
  int inner = 0;
  for (const ContactSite& site : s.sites) {
    const double rho = std::hypot(site.p_OC.x(), site.p_OC.y());
    if (rho < 0.026) {
      ++inner;
      EXPECT_EQ(site.rejection, SiteRejection::kTighterConcavity) << site.kappa1 << " " << site.kappa2;
    }
  }
  EXPECT_GT(inner, 10);
  const SampledSites small = SampleContactSites(object, HandModel{}, 0.006, 1, 2e-4, Deadline{});
  EXPECT_EQ(Count(small.sites, SiteRejection::kTighterConcavity), 0);
}

TEST(ContactSitesTest, APastDeadlineStopsAfterTheFirstBlock) {
  const ObjectModel object(Sphere(0.04));
  const SampledSites s = SampleContactSites(object, HandModel{}, 0.002, 1, 2e-4, Deadline(std::chrono::steady_clock::now(), nullptr));
  EXPECT_TRUE(s.time_limit_reached);
  EXPECT_EQ(s.sites.size(), 256u);
}

}  // namespace
}  // namespace grasp::planner
