// Placement: from patches to balanced contacts with the hand on them, and the re-checks.
#include "planner/placement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/object_model.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::planner::internal {
namespace {

using Eigen::Vector3d;

SurfacePatch SpherePatch(double R, const Vector3d& d) {
  const Vector3d n = d.normalized();
  return SurfacePatch{R * n, n, n.unitOrthogonal(), 1 / R, 1 / R};
}

struct Fixture {
  std::vector<ContactSite> sites;  // unused by Place(): the patches are given
  HandModel hand;
  PlacementContext ctx() const {
    return PlacementContext{sites, hand, Vector3d::Zero(), 0.04, 2.5 * M_PI / 180, 0.01, hand.friction, 0.1};
  }
};

TEST(PlacementTest, AntipodalPatchesArePlacedInExactEquilibrium) {
  Fixture f;
  Placement out;
  const double a = 1 * M_PI / 180;  // 1° short of antipodal: refinement closes it
  const std::vector<SurfacePatch> patches{SpherePatch(0.04, {1, 0, 0}), SpherePatch(0.04, {-std::cos(a), std::sin(a), 0})};
  ASSERT_FALSE(Place(patches, f.ctx(), 0.01, &out).has_value());
  ASSERT_EQ(out.contacts.size(), 2u);
  Vector3d net = Vector3d::Zero();
  for (int i = 0; i < 2; ++i) {
    const stability::Contact& c = out.contacts[i];
    net += c.f_C;
    EXPECT_NEAR(-c.f_C.dot(c.nhat_C), f.hand.grip_force, 1e-9);  // normal, at the grip force
    EXPECT_TRUE(out.centres[i].isApprox(f.hand.FingertipCentre(c.p_OC, c.nhat_C), 1e-15));
    EXPECT_TRUE(out.link_axes[i].isApprox(c.nhat_C, 1e-15));
    EXPECT_EQ(c.kappa_f, f.hand.fingertip_curvature());
    EXPECT_EQ(c.k_C, f.hand.stiffness);
  }
  EXPECT_LT(net.norm(), 1e-12);
}

TEST(PlacementTest, FrictionalPlacementNeedsForcesInsideTheCones) {
  // Two contacts 20° from antipodal, on their own normals: the forces along the chord tilt
  // 10° from each normal, inside cones of μ = 0.5 (26.6°), outside μ = 0.1 (5.7°).
  Fixture f;
  const double a = 20 * M_PI / 180;
  const std::vector<SurfacePatch> patches{SpherePatch(0.04, {1, 0, 0}), SpherePatch(0.04, {-std::cos(a), std::sin(a), 0})};
  Placement out;
  f.hand.friction = 0.5;
  EXPECT_FALSE(PlaceInCones(patches, f.ctx(), &out).has_value());
  for (double tilt : out.tilt) EXPECT_NEAR(tilt, a / 2, 1e-9);
  f.hand.friction = 0.1;
  EXPECT_EQ(PlaceInCones(patches, f.ctx(), &out), CandidateRejection::kOutsideFrictionCones);
  // Frictionless, the same set is too far from balance for a 2.5° tilt within 1 mm.
  EXPECT_EQ(Place(patches, f.ctx(), 0.001, &out), CandidateRejection::kNoEquilibrium);
}

TEST(PlacementTest, FinalClearanceChecksTipsLinksAndTheTable) {
  geometry::TriangleMesh sphere = geometry::testing::MakeCubeSphere(24);
  sphere.V *= 0.04;
  const ObjectModel object(sphere);
  Fixture f;
  Placement p;
  p.contacts.resize(1);
  p.contacts[0].p_OC = Vector3d(0.04, 0, 0);
  p.contacts[0].nhat_C = Vector3d::UnitX();
  p.centres = {f.hand.FingertipCentre(p.contacts[0].p_OC, p.contacts[0].nhat_C)};
  p.link_axes = {Vector3d::UnitX()};
  EXPECT_FALSE(FinalClearance(p, object.clearance(), f.hand, 5e-4).has_value());
  // A link turned back over the object hits it.
  p.link_axes = {Vector3d(-0.5, 0, 1).normalized()};
  EXPECT_EQ(FinalClearance(p, object.clearance(), f.hand, 5e-4), CandidateRejection::kFinalLinkHits);
  // A table just under the fingertip.
  p.link_axes = {Vector3d::UnitX()};
  f.hand.table = TablePlane{Vector3d::UnitZ(), -0.005};
  EXPECT_EQ(FinalClearance(p, object.clearance(), f.hand, 5e-4), CandidateRejection::kFinalBelowTable);
  // A contact inside the sphere: the tip cuts into it.
  f.hand.table.reset();
  p.contacts[0].p_OC = Vector3d(0.035, 0, 0);
  p.centres = {f.hand.FingertipCentre(p.contacts[0].p_OC, p.contacts[0].nhat_C)};
  EXPECT_EQ(FinalClearance(p, object.clearance(), f.hand, 5e-4), CandidateRejection::kFinalTipPenetrates);
}

}  // namespace
}  // namespace grasp::planner::internal
