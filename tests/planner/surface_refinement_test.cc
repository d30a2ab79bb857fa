// RefineOnSurface(): contacts slide along their patches until the normals balance.
#include "planner/surface_refinement.h"

#include <gtest/gtest.h>

#include <cmath>

namespace grasp::planner {
namespace {

using Eigen::Vector3d;

/// The patch of a sphere of radius R about the origin at unit direction d.
SurfacePatch SpherePatch(double R, const Vector3d& d) {
  const Vector3d n = d.normalized();
  const Vector3d t = n.unitOrthogonal();
  return SurfacePatch{R * n, n, t, 1 / R, 1 / R};
}

TEST(SurfaceRefinementTest, NearlyAntipodalContactsSlideIntoBalance) {
  // Two contacts on a sphere 3° short of antipodal: their normals balance once the two
  // lie on one diameter, which is a slide of about R × 1.5° each.
  const double R = 0.04, a = 3 * M_PI / 180;
  const std::vector<SurfacePatch> patches{SpherePatch(R, {1, 0, 0}), SpherePatch(R, {-std::cos(a), std::sin(a), 0})};
  const auto r = RefineOnSurface(patches, Vector3d::Zero(), R, 0.01, 1e-9);
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(r->residual, 1e-9);
  EXPECT_NEAR(r->nhat_C[0].dot(r->nhat_C[1]), -1.0, 1e-9);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r->p_OC[i].norm(), R, 1e-5);  // on the sphere, to the patch's third order
    EXPECT_LE(r->offset[i].norm(), 0.01);
    EXPECT_GT(r->offset[i].norm(), 0.2 * R * a);  // both moved
  }
}

TEST(SurfaceRefinementTest, ASlideFartherThanTheReachIsRefused) {
  const double R = 0.04, a = 30 * M_PI / 180;  // needs ~R a / 2 = 10 mm each
  const std::vector<SurfacePatch> patches{SpherePatch(R, {1, 0, 0}), SpherePatch(R, {-std::cos(a), std::sin(a), 0})};
  EXPECT_FALSE(RefineOnSurface(patches, Vector3d::Zero(), R, 0.002, 1e-9).has_value());
}

TEST(SurfaceRefinementTest, PatchPointsFollowTheQuadric) {
  const SurfacePatch p{Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), 50.0, -20.0};
  const Vector3d q = p.PointAt(Eigen::Vector2d(0.01, 0.02));
  EXPECT_TRUE(q.isApprox(Vector3d(0.01, 0.02, -0.5 * (50 * 1e-4 - 20 * 4e-4)), 1e-12));
  EXPECT_TRUE(p.NormalAt(Eigen::Vector2d(0.01, 0)).isApprox(Vector3d(0.5, 0, 1).normalized(), 1e-12));
}

}  // namespace
}  // namespace grasp::planner
