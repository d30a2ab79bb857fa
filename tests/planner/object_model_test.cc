// ObjectModel: prepared once, reusable, movable; bad input named.
#include "planner/object_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <utility>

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

TEST(ObjectModelTest, RefusesANonPositiveEdgeLimit) {
  ObjectOptions options;
  options.max_mean_edge = 0;
  EXPECT_THAT([&] { ObjectModel(geometry::testing::MakeBox(Vector3d(0.01, 0.01, 0.01)), options); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("max_mean_edge = 0")));
}

}  // namespace
}  // namespace grasp::planner
