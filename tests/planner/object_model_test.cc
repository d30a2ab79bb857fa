// ObjectModel: prepared once, reusable, movable; bad input named.
#include "planner/object_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <omp.h>

#include <utility>
#include <vector>

#include "geometry/surface_point_geometry.h"
#include "planner/grasp_planner.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::planner {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

TEST(ObjectModelTest, ACoarseMeshIsSplitAndTheCentroidIsTheReferencePoint) {
  // A 12-triangle box with 60 mm edges: split until its edges are a quarter of 10 mm.
  const geometry::TriangleMesh box = geometry::testing::MakeBox(Vector3d(0.03, 0.03, 0.03));
  const ObjectModel object(box);
  ASSERT_TRUE(object.plannable());
  EXPECT_GT(object.mesh().num_faces(), 12 * 100);
  EXPECT_TRUE(object.report().centroid_is_volumetric);
  EXPECT_LT(object.reference_point().norm(), 1e-12);
  EXPECT_NEAR(object.smallest_principal_extent(), 0.06, 1e-9);
  EXPECT_GT(object.prepare_seconds(), 0.0);
}

TEST(ObjectModelTest, AMeshWithoutAreaIsNotPlannable) {
  geometry::TriangleMesh flat;
  flat.V = Eigen::MatrixX3d::Zero(3, 3);
  flat.F = Eigen::MatrixX3i(1, 3);
  flat.F << 0, 1, 2;
  const ObjectModel object(flat);
  EXPECT_FALSE(object.plannable());
  const GraspPlanResult r = PlanGrasps(object, HandModel{}, GraspPlanRequest{});
  EXPECT_EQ(r.status, GraspPlanStatus::kInvalidMesh);
}

TEST(ObjectModelTest, AMovedObjectStillPlans) {
  ObjectModel first(geometry::testing::MakeTorus(0.05, 0.025, 96, 48));
  const GraspPlanResult before = PlanGrasps(first, HandModel{}, GraspPlanRequest{});
  const ObjectModel moved(std::move(first));
  const GraspPlanResult after = PlanGrasps(moved, HandModel{}, GraspPlanRequest{});
  ASSERT_FALSE(after.grasps.empty());
  EXPECT_EQ(before.grasps.front().ranking_value, after.grasps.front().ranking_value);
}

TEST(ObjectModelTest, ALargeMeshIsPreparedWithItsTreeInParts) {
  // 120 000 triangles: the clearance tree is built in parts, as tasks beside the surface
  // tools (scripts/test-tsan.sh runs this under ThreadSanitizer). The torus (R 50 mm, r 20 mm)
  // is 30 mm from its centre and 20 mm from each point of its core circle, which crosses
  // every quarter: the queries see every part.
  const ObjectModel object(geometry::testing::MakeTorus(0.05, 0.02, 400, 150));
  ASSERT_TRUE(object.plannable());
  EXPECT_NEAR(object.clearance().DistanceToSurface(Vector3d::Zero()), 0.03, 1e-4);
  for (const Vector3d& on_ring : {Vector3d(0.05, 0, 0), Vector3d(-0.05, 0, 0), Vector3d(0, 0.05, 0),
                                  Vector3d(0, -0.05, 0)})
    EXPECT_NEAR(object.clearance().DistanceToSurface(on_ring), 0.02, 1e-4) << on_ring.transpose();
  EXPECT_FALSE(object.clearance().FingertipPenetrates(Vector3d(0.07, 0, 0), Vector3d::UnitX(), 0.01, 1e-4));
  EXPECT_TRUE(object.clearance().FingertipPenetrates(Vector3d(0.03, 0, 0), -Vector3d::UnitX(), 0.04, 1e-4));
}

// The curvature fits of the presampled sites are made as tasks while the tree is built: the
// same fits, in the same order, as fitting each sample afterwards, on any thread count; and
// none are kept for a spacing or seed the object did not presample.
TEST(ObjectModelTest, PresampledCurvatureFitsAreEachSamplesOwn) {
  geometry::TriangleMesh torus = geometry::testing::MakeTorus(0.05, 0.02, 90, 40);
  ObjectOptions options;
  options.presample_spacing = [](const geometry::MeshReport&) { return 0.004; };
  options.presample_seed = 3;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const ObjectModel object(torus, options);
    const std::vector<geometry::SurfaceSample> samples = object.surface_samples(0.004, 3);
    const std::vector<geometry::SurfaceCurvature> fitted = object.presampled_curvatures(0.004, 3);
    ASSERT_GT(samples.size(), 500u);
    ASSERT_EQ(fitted.size(), samples.size());
    int convex = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Vector3d facing = geometry::FaceNormal(object.mesh(), samples[i].face);
      const geometry::SurfaceCurvature alone = object.curvature().At(samples[i].p_OS, &facing);
      ASSERT_EQ(fitted[i].p_OS, alone.p_OS) << i;
      ASSERT_EQ(fitted[i].nhat, alone.nhat) << i;
      ASSERT_EQ(fitted[i].kappa1, alone.kappa1) << i;
      ASSERT_EQ(fitted[i].kappa2, alone.kappa2) << i;
      ASSERT_EQ(fitted[i].valid, alone.valid) << i;
      convex += alone.kappa2 > 0;
    }
    EXPECT_GT(convex, 100);  // the torus's outer half: the fits are real ones
    EXPECT_TRUE(object.presampled_curvatures(0.004, 4).empty());
    EXPECT_TRUE(object.presampled_curvatures(0.005, 3).empty());
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(ObjectModelTest, RefusesANonPositiveEdgeLimit) {
  ObjectOptions options;
  options.max_mean_edge = 0;
  EXPECT_THAT([&] { ObjectModel(geometry::testing::MakeBox(Vector3d(0.01, 0.01, 0.01)), options); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_mean_edge = 0")));
}

}  // namespace
}  // namespace grasp::planner
