#include "stability/grasp_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MakeSymmetricExample;
using testing::SymmetricExample;

const SymmetricExample kGraspI{0.1, 1 / 0.02, 1 / 0.02, 1 / 0.02, 1, 10, 10, 1};
const SymmetricExample kGraspII{0.1, -1 / 0.04, -1 / 0.04, 1 / 0.02, 1, 10, 10, 1};
const SymmetricExample kGraspIII{0.1, 1 / 0.02, 1 / 0.02, -1 / 0.04, 1, 10, 10, 1};

TEST(GraspAnalysisTest, SeedGraspsGetTheSeedsVerdicts) {
  // Case: Grasp II, concave object: stable without friction, so with it too.
  const GraspAnalysis ii = AnalyzeGrasp(MakeSymmetricExample(kGraspII), Vector3d::Zero());
  EXPECT_EQ(ii.verdict, Verdict::kStableWithOrWithoutFriction);
  EXPECT_TRUE(ii.in_equilibrium);
  EXPECT_TRUE(ii.slip_unstable_contacts.empty());
  EXPECT_NEAR(ii.frictionless.ranking_value, 3.5, 1e-12);
  EXPECT_NEAR(ii.characteristic_length, 0.1, 1e-15);
  EXPECT_NEAR(ii.grip_force, 1.0, 1e-15);
  EXPECT_TRUE(ii.warnings.empty());

  // Case: Grasp III, cup fingertips on a convex object. Eq. 28 allows f_x < k (l_c + 1/κ_f)
  // = 0.6 N without friction, Eq. 29 f_x < 1.667 N with it: 1 N needs friction, 0.5 N not.
  EXPECT_EQ(AnalyzeGrasp(MakeSymmetricExample(kGraspIII), Vector3d::Zero()).verdict,
            Verdict::kStableWithFriction);
  SymmetricExample light = kGraspIII;
  light.f_x = 0.5;
  EXPECT_EQ(AnalyzeGrasp(MakeSymmetricExample(light), Vector3d::Zero()).verdict,
            Verdict::kStableWithOrWithoutFriction);

  // Case: Grasp I, convex on convex: k = 10 < f κ' = 25 violates Eq. 21 at every contact,
  // which makes the frictionless grasp unstable; rolling with friction is stable.
  const GraspAnalysis i = AnalyzeGrasp(MakeSymmetricExample(kGraspI), Vector3d::Zero());
  EXPECT_THAT(i.slip_unstable_contacts, ElementsAre(0, 1, 2));
  EXPECT_NEAR(i.slip[0].margin_d1, -15.0, 1e-12);
  EXPECT_FALSE(i.frictionless.stable);
  EXPECT_EQ(i.frictionless.ranking_value, -INFINITY);
  EXPECT_TRUE(i.frictional.stable);
  EXPECT_EQ(i.verdict, Verdict::kStableWithFriction);
}

TEST(GraspAnalysisTest, ConvexGraspWithStiffSpringsIsUnstableOutOfPlane) {
  // Grasp I with Eq. 21 satisfied (k = 40): H33 < 0, three planar frictionless fingers on a
  // convex object are unstable out of the plane (ERRATA, "Facts worth knowing").
  SymmetricExample e = kGraspI;
  e.k_y = e.k_z = 40;
  const GraspAnalysis a = AnalyzeGrasp(MakeSymmetricExample(e), Vector3d::Zero());
  EXPECT_TRUE(a.slip_unstable_contacts.empty());
  EXPECT_FALSE(a.frictionless.stable);
  EXPECT_LT(a.frictionless.hessian(2, 2), 0.0);
  EXPECT_LT(a.frictionless.ranking_value, 0.0);
  EXPECT_NEAR(a.frictionless.modes.weakest_mode.head<3>().cwiseAbs().maxCoeff(), 1.0, 1e-9);
}

TEST(GraspAnalysisTest, ZeroSlipMarginGivesNoHessianRatherThanInfinity) {
  SymmetricExample e = kGraspI;
  e.k_y = e.k_z = 25;  // k - f κ' = 25 - 1 × 25 = 0 exactly
  const GraspAnalysis a = AnalyzeGrasp(MakeSymmetricExample(e), Vector3d::Zero());
  EXPECT_FALSE(a.frictionless.hessian_finite);
  EXPECT_FALSE(a.frictionless.stable);
  EXPECT_EQ(a.frictionless.ranking_value, -INFINITY);
  EXPECT_FALSE(a.difference.has_value());
  EXPECT_TRUE(a.frictional.hessian.allFinite());
}

TEST(GraspAnalysisTest, TangentialForcesLeaveTheFrictionlessModelUndefined) {
  std::mt19937_64 rng(29);
  testing::RandomGraspOptions o;
  o.contacts = 4;
  o.max_force_tilt = 0.3;
  const auto contacts = testing::RandomEquilibriumGrasp(rng, o);
  const GraspAnalysis a = AnalyzeGrasp(contacts, Vector3d::Zero());
  EXPECT_FALSE(a.frictionless.defined);
  EXPECT_THAT(a.frictionless.undefined_reason, HasSubstr("needs normal contact forces"));
  EXPECT_THAT(a.frictionless.undefined_reason, HasSubstr("contacts 0, 1, 2, 3"));
  EXPECT_TRUE(a.frictional.defined);
  EXPECT_TRUE(a.in_equilibrium);
  EXPECT_NE(a.verdict, Verdict::kStableWithOrWithoutFriction);
}

TEST(GraspAnalysisTest, FarFromEquilibriumIsAWarning) {
  auto contacts = MakeSymmetricExample(kGraspII);
  contacts[0].f_C *= 2.0;
  const GraspAnalysis a = AnalyzeGrasp(contacts, Vector3d::Zero());
  EXPECT_FALSE(a.in_equilibrium);
  EXPECT_NEAR(a.net_force.x(), -1.0, 1e-12);
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_THAT(a.warnings[0], HasSubstr("not in equilibrium"));
}

TEST(GraspAnalysisTest, TwoFingerPinchIsRankedWithoutItsSpin) {
  std::mt19937_64 rng(31);
  testing::RandomGraspOptions o;
  o.contacts = 2;
  o.surface = testing::Surface::kConcave;
  const auto contacts = testing::RandomEquilibriumGrasp(rng, o);
  const GraspAnalysis a = AnalyzeGrasp(contacts, contacts[0].p_OC);
  ASSERT_TRUE(a.spin_mode.has_value());
  EXPECT_TRUE(a.frictional.modes.spin_mode_excluded);
  EXPECT_FALSE(a.frictional.modes.positive_definite);
  EXPECT_GT(a.frictional.ranking_value, a.frictional.modes.scaled_eigenvalues[0]);
  // Strictly, no two-finger grasp is stable (ERRATA); on the other five modes it can be.
  EXPECT_FALSE(a.frictional.stable);
  EXPECT_EQ(a.verdict, Verdict::kUnstable);
  ASSERT_TRUE(a.verdict_excluding_spin.has_value());
  EXPECT_EQ(a.frictional.stable_excluding_spin, a.frictional.ranking_value > 0);
}

TEST(GraspAnalysisTest, PinchAcrossACanIsStableWithFrictionApartFromTheSpin) {
  // 5 N across a 60 mm can with 10 mm tips: frictionless, the fingers slide round the can
  // (λ < 0 along the circumference); with friction, only the spin is free.
  std::vector<Contact> c(2);
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    c[i].p_OC = Vector3d(0.03 * side, 0, 0);
    c[i].nhat_C = Vector3d(side, 0, 0);
    c[i].d1_C = Vector3d(0, 0, 1);
    c[i].kappa1 = 0.0;
    c[i].kappa2 = 1 / 0.03;
    c[i].kappa_f = 100;
    c[i].k_C = Vector3d(1000, 1000, 1000);
    c[i].f_C = Vector3d(-5 * side, 0, 0);
  }
  const GraspAnalysis a = AnalyzeGrasp(c, Vector3d::Zero());
  EXPECT_EQ(a.verdict, Verdict::kUnstable);
  ASSERT_TRUE(a.verdict_excluding_spin.has_value());
  EXPECT_EQ(*a.verdict_excluding_spin, Verdict::kStableWithFriction);
  EXPECT_LT(a.frictionless.ranking_value, 0.0);
  EXPECT_TRUE(a.frictional.stable_excluding_spin);
}

TEST(GraspAnalysisTest, ReferencePointDoesNotChangeTheVerdict) {
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 30; ++trial) {
    testing::RandomGraspOptions o;
    o.contacts = 3 + trial % 4;
    o.surface = static_cast<testing::Surface>(trial % 3);
    const auto contacts = testing::RandomEquilibriumGrasp(rng, o);
    GraspAnalysisOptions options;
    options.analyze_grip_force = false;
    const auto a = AnalyzeGrasp(contacts, Vector3d::Zero(), options);
    const auto b = AnalyzeGrasp(contacts, 0.05 * Vector3d::Random(), options);
    EXPECT_EQ(a.verdict, b.verdict) << "trial " << trial;
    EXPECT_EQ(a.frictionless.stable, b.frictionless.stable);
    EXPECT_EQ(a.frictional.stable, b.frictional.stable);
  }
}

}  // namespace
}  // namespace grasp::stability
