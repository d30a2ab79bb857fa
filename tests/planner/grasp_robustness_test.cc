// The robustness stage: perturbed contacts re-described on the mesh, re-balanced and re-ranked.
#include "planner/grasp_robustness.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "planner/grasp_planner.h"
#include "planner/object_model.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::planner {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

/// An ellipsoid (semi-axes a, b, c, m) from a scaled icosphere: convex, curvature everywhere.
geometry::TriangleMesh Ellipsoid(double a, double b, double c) {
  geometry::TriangleMesh mesh = geometry::testing::MakeIcosphere(1.0, 5);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    mesh.V.row(v) = mesh.V.row(v).cwiseProduct(Eigen::RowVector3d(a, b, c));
  return mesh;
}

GraspPlanResult Plan(const ObjectModel& object, int samples, double position_sigma, double friction_sigma,
                     int top_k = 5, int threads = 0) {
  HandModel hand;
  hand.friction = 0.5;
  GraspPlanRequest request;
  request.top_k = top_k;
  request.max_candidates = 4000;
  request.threads = threads;
  request.robustness.samples = samples;
  request.robustness.position_sigma = position_sigma;
  request.robustness.friction_sigma = friction_sigma;
  return PlanGrasps(object, hand, request);
}

// With no perturbation every sample is the planned grasp described again where it is: the
// samples must come back in equilibrium, stable, with the plan's own ranking value and ε.
// (The sample's path is not the plan's: it re-fits the surface at the contact, slides and
// balances again, so the agreement is to the fits' accuracy, not to rounding.)
TEST(GraspRobustnessTest, UnperturbedSamplesReproduceThePlannedGrasp) {
  const ObjectModel object(Ellipsoid(0.05, 0.035, 0.025));
  const GraspPlanResult plan = Plan(object, 3, 0.0, 0.0);
  ASSERT_FALSE(plan.grasps.empty());
  ASSERT_FALSE(plan.frictional_grasps.empty());
  int stable_grasps = 0;
  for (const auto* list : {&plan.grasps, &plan.frictional_grasps}) {
    for (const PlannedGrasp& g : *list) {
      SCOPED_TRACE("ranking value " + std::to_string(g.ranking_value));
      ASSERT_TRUE(g.robustness.has_value());
      const GraspRobustness& r = *g.robustness;
      EXPECT_EQ(r.samples, 3);
      EXPECT_EQ(r.in_equilibrium, 3);
      EXPECT_EQ(r.stable, g.ranking_value > 0 ? 3 : 0);  // the list's own criterion
      stable_grasps += g.ranking_value > 0 ? 1 : 0;
      ASSERT_TRUE(r.ranking_value_mean && r.ranking_value_q10);
      EXPECT_NEAR(*r.ranking_value_mean, g.ranking_value, 0.05 * std::abs(g.ranking_value) + 1.0);
      EXPECT_DOUBLE_EQ(*r.ranking_value_q10, *r.ranking_value_mean);  // three equal samples
      ASSERT_TRUE(g.ferrari_canny && r.ferrari_canny_mean);
      EXPECT_NEAR(*r.ferrari_canny_mean, *g.ferrari_canny, 0.05 * *g.ferrari_canny + 1e-3);
    }
  }
  EXPECT_GT(stable_grasps, 0);  // the frictional list's H^r-stable grasps (its H^s ones are not)
}

// Moving the contacts costs stability: on the ellipsoid a 5 mm σ leaves fewer samples
// stable than none does (the frictional list: all are H^r-stable as planned), and the robust
// ε is below the planned ε on average.
TEST(GraspRobustnessTest, PerturbedContactsLoseStabilityAndQuality) {
  const ObjectModel object(Ellipsoid(0.05, 0.035, 0.025));
  const GraspPlanResult plan = Plan(object, 25, 0.005, 0.1);
  ASSERT_FALSE(plan.frictional_grasps.empty());
  int stable = 0, samples = 0;
  double eps_planned = 0, eps_robust = 0;
  for (const PlannedGrasp& g : plan.frictional_grasps) {
    ASSERT_GT(g.ranking_value, 0);
    ASSERT_TRUE(g.robustness.has_value());
    const GraspRobustness& r = *g.robustness;
    EXPECT_LE(r.stable, r.in_equilibrium);
    EXPECT_LE(r.in_equilibrium, r.samples);
    EXPECT_DOUBLE_EQ(r.stable_fraction, static_cast<double>(r.stable) / r.samples);
    if (r.ranking_value_q10) {
      EXPECT_LE(*r.ranking_value_q10, *r.ranking_value_mean);
    }
    EXPECT_LE(*r.ferrari_canny_q10, *r.ferrari_canny_mean);
    stable += r.stable;
    samples += r.samples;
    eps_planned += *g.ferrari_canny;
    eps_robust += *r.ferrari_canny_mean;
  }
  EXPECT_LT(stable, samples);
  EXPECT_GT(stable, 0);
  EXPECT_LT(eps_robust, eps_planned);
}

// Near an edge a perturbed contact falls off the face: a two-finger grasp 3 mm from a box's
// edge has far fewer samples in equilibrium than the same grasp at the face's centre.
TEST(GraspRobustnessTest, AGraspNearAnEdgeIsLessRobustThanOneAtTheFaceCentre) {
  const ObjectModel object(geometry::testing::MakeBox(Vector3d(0.04, 0.04, 0.015)));
  HandModel hand;
  hand.fingers = 2;
  hand.friction = 0.5;
  const std::vector<ContactSite> sites;
  const internal::PlacementContext ctx{sites, hand, object.reference_point(), 0.04, 2.5 * M_PI / 180, 0.004,
                                       hand.friction, 0.1};
  auto pinch_at = [&](double x) {
    PlannedGrasp g;
    for (double side : {1.0, -1.0}) {
      stability::Contact& c = g.contacts.emplace_back();
      c.p_OC = Vector3d(x, 0, side * 0.015);
      c.nhat_C = Vector3d(0, 0, side);
      c.d1_C = Vector3d::UnitX();
      c.kappa_f = hand.fingertip_curvature();
      c.k_C = hand.stiffness;
      c.f_C = -hand.grip_force * c.nhat_C;
    }
    RobustnessSettings s;
    s.samples = 40;
    return internal::EvaluateRobustness(g, ctx, internal::StiffnessModel::kFrictional, object, s, 7);
  };
  const GraspRobustness centre = pinch_at(0.0);
  const GraspRobustness edge = pinch_at(0.037);
  EXPECT_GE(centre.in_equilibrium, 36);  // 5 mm is far from every edge there
  EXPECT_LE(edge.in_equilibrium, 30);    // ~ a third of the samples land within the crease reach
  EXPECT_LT(edge.in_equilibrium, centre.in_equilibrium);
}

// A grasp's figures come from the plan's seed, its list and its index only: the same for 1
// and 2 threads, and for every top_k that reports it.
TEST(GraspRobustnessTest, FiguresDependOnNeitherThreadsNorTopK) {
  const ObjectModel object(Ellipsoid(0.05, 0.035, 0.025));
  const GraspPlanResult one = Plan(object, 10, 0.005, 0.1, 6, 1);
  const GraspPlanResult two = Plan(object, 10, 0.005, 0.1, 6, 2);
  const GraspPlanResult fewer = Plan(object, 10, 0.005, 0.1, 3, 2);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  ASSERT_GE(fewer.grasps.size(), 1u);
  auto same = [](const GraspRobustness& a, const GraspRobustness& b) {
    EXPECT_EQ(a.in_equilibrium, b.in_equilibrium);
    EXPECT_EQ(a.stable, b.stable);
    EXPECT_EQ(a.ranking_value_mean, b.ranking_value_mean);
    EXPECT_EQ(a.ferrari_canny_q10, b.ferrari_canny_q10);
  };
  for (std::size_t i = 0; i < one.grasps.size(); ++i) same(*one.grasps[i].robustness, *two.grasps[i].robustness);
  for (std::size_t i = 0; i < fewer.grasps.size(); ++i) same(*one.grasps[i].robustness, *fewer.grasps[i].robustness);
  for (std::size_t i = 0; i < fewer.frictional_grasps.size(); ++i)
    same(*one.frictional_grasps[i].robustness, *fewer.frictional_grasps[i].robustness);
  // Without samples, none is reported.
  EXPECT_FALSE(Plan(object, 0, 0.005, 0.1, 2).grasps.front().robustness.has_value());
}

TEST(GraspRobustnessTest, BadSettingsNameTheField) {
  GraspPlanRequest request;
  request.robustness.samples = -1;
  EXPECT_THAT([&] { ValidateRequest(request); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.robustness.samples = -1")));
  request.robustness.samples = 25;
  request.robustness.position_sigma = std::nan("");
  EXPECT_THAT([&] { ValidateRequest(request); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.robustness.position_sigma")));
  request.robustness.position_sigma = 0.005;
  request.robustness.normal_sigma_deg = 90;
  EXPECT_THAT([&] { ValidateRequest(request); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.robustness.normal_sigma_deg = 90")));
  request.robustness.normal_sigma_deg = 0;
  request.robustness.friction_sigma = -0.1;
  EXPECT_THAT([&] { ValidateRequest(request); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.robustness.friction_sigma")));
}

}  // namespace
}  // namespace grasp::planner
