// The analyse stage's rules: the separation of two grasps and the recommended order.
#include "planner/grasp_selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace grasp::planner::internal {
namespace {

using Eigen::Vector3d;

TEST(GraspSelectionTest, SeparationIsOverTheBestMatching) {
  const std::vector<Vector3d> a{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  // Case: the same contacts in another order are the same grasp.
  EXPECT_EQ(ContactSeparation(a, {{0, 1, 0}, {0, 0, 0}, {1, 0, 0}}), 0.0);
  // Case: one contact moved by 0.2, the others by 0.01: the worst matched pair counts.
  EXPECT_NEAR(ContactSeparation(a, {{0.01, 0, 0}, {1, 0.2, 0}, {0, 1.01, 0}}), 0.2, 1e-15);
  // Case: the identity matching is not the best one: b is a's contacts cycled, each moved
  // by 0.05 along z.
  EXPECT_NEAR(ContactSeparation(a, {{1, 0, 0.05}, {0, 1, 0.05}, {0, 0, 0.05}}), 0.05, 1e-15);
  // Case: different sizes are never duplicates.
  EXPECT_EQ(ContactSeparation(a, {{0, 0, 0}, {1, 0, 0}}), std::numeric_limits<double>::infinity());
}

/// A grasp with two contacts at x and x + 0.1 and the given verdicts and values.
PlannedGrasp Grasp(double x, stability::Verdict verdict, double hs, double hr) {
  PlannedGrasp g;
  g.contacts.resize(2);
  g.contacts[0].p_OC = Vector3d(x, 0, 0);
  g.contacts[1].p_OC = Vector3d(x + 0.1, 0, 0);
  g.analysis.verdict = verdict;
  g.analysis.frictionless.ranking_value = hs;
  g.analysis.frictional.ranking_value = hr;
  g.ranking_value = hs;
  return g;
}

TEST(GraspSelectionTest, RecommendedOrderPutsFrictionlessStableFirstThenFrictionalByHr) {
  using V = stability::Verdict;
  const std::vector<PlannedGrasp> grasps{Grasp(0.0, V::kStableWithOrWithoutFriction, 50, 60),
                                         Grasp(1.0, V::kStableWithFriction, -5, 80),
                                         Grasp(2.0, V::kUnstable, -10, -1)};
  std::vector<PlannedGrasp> frictional{Grasp(3.0, V::kStableWithFriction, 0, 120),
                                       Grasp(1.0005, V::kStableWithFriction, 0, 200),  // grasp #2 again
                                       Grasp(4.0, V::kUnstable, 0, -3)};
  for (PlannedGrasp& g : frictional) g.ranking_value = g.analysis.frictional.ranking_value;
  // Without friction only H^s-stable grasps count.
  EXPECT_EQ(RecommendedOrder(grasps, frictional, false, 0.01),
            (std::vector<GraspReference>{{GraspList::kFrictionless, 0}}));
  // With friction, the rest by λ_min(H^r); the frictional duplicate of #2 (within 1 mm)
  // has the larger H^r, so it is taken and #2 is left out.
  EXPECT_EQ(RecommendedOrder(grasps, frictional, true, 0.01),
            (std::vector<GraspReference>{
                {GraspList::kFrictionless, 0}, {GraspList::kFrictional, 1}, {GraspList::kFrictional, 0}}));
  // With no separation both are kept.
  EXPECT_EQ(RecommendedOrder(grasps, frictional, true, 0.0).size(), 4u);
}

TEST(GraspSelectionTest, TwoFingerVerdictsAreReadApartFromTheSpin) {
  PlannedGrasp g = Grasp(0.0, stability::Verdict::kUnstable, 30, 40);
  g.analysis.spin_mode = stability::Vector6d::Zero();
  g.analysis.verdict_excluding_spin = stability::Verdict::kStableWithOrWithoutFriction;
  EXPECT_EQ(RecommendedOrder({g}, {}, false, 0.01).size(), 1u);
}

}  // namespace
}  // namespace grasp::planner::internal
