// PrepareContactSites() / SampleContactSites(): per site, once, whether a finger fits.
#include "planner/contact_sites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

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
  const SampledSites s = SampleContactSites(object, HandModel{}, 0.006, 1, 2e-4, std::nullopt);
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
  HandModel hand;
  hand.table = TablePlane{Vector3d::UnitZ(), 0.0};  // through the sphere's equator
  const ObjectModel object(Sphere(0.04));
  const SampledSites s = SampleContactSites(object, hand, 0.006, 1, 2e-4, std::nullopt);
  for (const ContactSite& site : s.sites) {
    const Vector3d centre = hand.FingertipCentre(site.p_OC, site.nhat_C);
    const Vector3d end = centre + hand.link_length * site.nhat_C;
    const bool reaches = centre.z() < hand.tip_radius || end.z() < hand.finger_link_radius();
    EXPECT_EQ(site.rejection == SiteRejection::kBelowTable, reaches) << site.p_OC.transpose();
  }
  EXPECT_GT(Count(s.sites, SiteRejection::kBelowTable), 0);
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
  const SampledSites s = SampleContactSites(object, big, 0.006, 1, 2e-4, std::nullopt);
  int inner = 0;
  for (const ContactSite& site : s.sites) {
    const double rho = std::hypot(site.p_OC.x(), site.p_OC.y());
    if (rho < 0.026) {
      ++inner;
      EXPECT_EQ(site.rejection, SiteRejection::kTighterConcavity) << site.kappa1 << " " << site.kappa2;
    }
  }
  EXPECT_GT(inner, 10);
  const SampledSites small = SampleContactSites(object, HandModel{}, 0.006, 1, 2e-4, std::nullopt);
  EXPECT_EQ(Count(small.sites, SiteRejection::kTighterConcavity), 0);
}

TEST(ContactSitesTest, APastDeadlineStopsAfterTheFirstBlock) {
  const ObjectModel object(Sphere(0.04));
  const SampledSites s = SampleContactSites(object, HandModel{}, 0.002, 1, 2e-4, std::chrono::steady_clock::now());
  EXPECT_TRUE(s.time_limit_reached);
  EXPECT_EQ(s.sites.size(), 256u);
}

}  // namespace
}  // namespace grasp::planner
