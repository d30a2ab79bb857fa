#include "stability/grip_force.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stability/modal_analysis.h"
#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using testing::MakeSymmetricExample;
using testing::SymmetricExample;

ForceScaleAnalysis Analyze(const SymmetricExample& e, bool rolling) {
  const auto contacts = MakeSymmetricExample(e);
  const auto H = rolling ? MakeRollingStiffness(contacts, Vector3d::Zero())
                         : MakeFrictionlessStiffness(contacts, Vector3d::Zero());
  return AnalyzeForceScale(H, CalcCharacteristicLength(contacts, Vector3d::Zero()), std::nullopt);
}

// Eq. 28: 0 < f_x < min{k_y (l_c + 1/κ_f), k_z (l_c + 1/κ_f)}.
double SeedEq28(const SymmetricExample& e) {
  return std::min(e.k_y, e.k_z) * (e.l_c + 1.0 / e.kappa_f);
}

// Eq. 29: 0 < f_x < min{k_z l_c² (κ_a + κ_f) / (l_c (κ_a + κ_f) - 1), same with k_y, κ_b}.
double SeedEq29(const SymmetricExample& e) {
  auto bound = [&](double k, double kappa) {
    const double s = kappa + e.kappa_f;
    return k * e.l_c * e.l_c * s / (e.l_c * s - 1.0);
  };
  return std::min(bound(e.k_z, e.kappa_a), bound(e.k_y, e.kappa_b));
}

// Section 4.2's optimum with the sign erratum (ERRATA item 2), as printed there.
double ErrataOptimum(double k, double kappa, double kappa_f, double l_c) {
  return k * (1 / kappa + 1 / kappa_f -
              (1 / kappa) * std::sqrt((1 / kappa_f) * (kappa + kappa_f) * (1 - l_c * kappa)));
}

// The root of ∂H44/∂f_x = 0 in general: f* = k (1/κ + 1/κ_f)(1 - √(κ_f (1 - l_c κ)/(κ + κ_f))).
// It equals ErrataOptimum() when κ' = κ κ_f/(κ + κ_f) and κ have the same sign (Grasp II);
// for a cup on a convex object (Grasp III) the errata's form takes the other root.
double GeneralOptimum(double k, double kappa, double kappa_f, double l_c) {
  return k * (1 / kappa + 1 / kappa_f) *
         (1 - std::sqrt(kappa_f * (1 - l_c * kappa) / (kappa + kappa_f)));
}

const SymmetricExample kGraspII{0.1, -1 / 0.04, -1 / 0.04, 1 / 0.02, 1, 10, 10, 1};
const SymmetricExample kGraspIII{0.1, 1 / 0.02, 1 / 0.02, -1 / 0.04, 1, 10, 10, 1};
const SymmetricExample kGraspI{0.1, 1 / 0.02, 1 / 0.02, 1 / 0.02, 1, 10, 10, 1};

TEST(GripForceTest, FrictionlessRangeIsSeedEq28) {
  for (SymmetricExample e : {kGraspII, kGraspIII, SymmetricExample{0.1, -1 / 0.04, -1 / 0.05, 1 / 0.02, 3, 7, 12, 0.6},
                             SymmetricExample{0.06, 1 / 0.015, 1 / 0.02, -1 / 0.05, 2, 90, 150, 1.5}}) {
    const ForceScaleAnalysis a = Analyze(e, /*rolling=*/false);
    ASSERT_EQ(a.stable.size(), 1u);
    EXPECT_EQ(a.stable[0].lower, 0.0);
    ASSERT_TRUE(a.stable[0].upper_bounded);
    EXPECT_NEAR(a.stable[0].upper * e.f_x, SeedEq28(e), 1e-9 * SeedEq28(e));
  }
}

TEST(GripForceTest, FrictionalRangeIsSeedEq29) {
  for (SymmetricExample e : {kGraspI, kGraspII, kGraspIII, SymmetricExample{0.08, 1 / 0.03, 1 / 0.05, 1 / 0.01, 50, 20, 35, 2}}) {
    const ForceScaleAnalysis a = Analyze(e, /*rolling=*/true);
    ASSERT_EQ(a.stable.size(), 1u);
    EXPECT_EQ(a.stable[0].lower, 0.0);
    ASSERT_TRUE(a.stable[0].upper_bounded);
    EXPECT_NEAR(a.stable[0].upper * e.f_x, SeedEq29(e), 1e-9 * SeedEq29(e));
  }
}

TEST(GripForceTest, ConvexObjectWithConvexFingertipsHasNoFrictionlessStableForce) {
  // Grasp I: unstable for any force (Section 4.1): H33 < 0 while Eq. 21 holds, slip beyond.
  EXPECT_TRUE(Analyze(kGraspI, false).stable.empty());
  EXPECT_FALSE(Analyze(kGraspI, false).optimal_scale.has_value());
}

TEST(GripForceTest, OptimumIsTheCorrectedClosedFormWhenRotationIsWeakest) {
  // Stiff normal springs (k_x = 100) make a rotation the weakest mode, so the s maximising
  // λ_min(H_L) is the maximiser of H44 of the seed.
  SymmetricExample e = kGraspII;
  e.k_x = 100;
  const double expected = ErrataOptimum(e.k_z, e.kappa_a, e.kappa_f, e.l_c);
  EXPECT_NEAR(expected, 0.3292, 5e-5);  // ERRATA item 2
  const ForceScaleAnalysis a = Analyze(e, false);
  ASSERT_TRUE(a.optimal_scale.has_value());
  EXPECT_NEAR(*a.optimal_scale * e.f_x, expected, 1e-9 * expected);
  EXPECT_EQ(a.optimum_location, OptimumLocation::kInterior);

  // k_y ≠ k_z: H44 (k_z) stays the weakest, its optimum is k_z's.
  e.k_y = 30;
  const ForceScaleAnalysis b = Analyze(e, false);
  ASSERT_TRUE(b.optimal_scale.has_value());
  const double expected_z = ErrataOptimum(e.k_z, e.kappa_a, e.kappa_f, e.l_c);
  EXPECT_NEAR(*b.optimal_scale * e.f_x, expected_z, 1e-9 * expected_z);

  // Grasp III (a cup on a convex object): the other root of the same quadratic.
  SymmetricExample g = kGraspIII;
  g.k_x = 100;
  const double cup = GeneralOptimum(g.k_z, g.kappa_a, g.kappa_f, g.l_c);
  EXPECT_NEAR(cup, 0.02 * g.k_z, 1e-12);
  EXPECT_LT(ErrataOptimum(g.k_z, g.kappa_a, g.kappa_f, g.l_c), 0.0);
  const ForceScaleAnalysis c = Analyze(g, false);
  ASSERT_TRUE(c.optimal_scale.has_value());
  EXPECT_NEAR(*c.optimal_scale * g.f_x, cup, 1e-9 * cup);
  EXPECT_NEAR(GeneralOptimum(e.k_z, e.kappa_a, e.kappa_f, e.l_c), expected_z, 1e-12);
}

TEST(GripForceTest, OptimumIsTheMaximumOfADenseScan) {
  // With the seed's k_x = 1 a translation becomes the weakest mode before H44 peaks: the
  // optimum is then a crossing of two eigenvalues, below which nothing on a scan may rise.
  const auto contacts = MakeSymmetricExample(kGraspII);
  const auto H = MakeFrictionlessStiffness(contacts, Vector3d::Zero());
  const double L = CalcCharacteristicLength(contacts, Vector3d::Zero());
  const ForceScaleAnalysis a = AnalyzeForceScale(H, L, std::nullopt);
  ASSERT_TRUE(a.optimal_scale.has_value());
  double scan_best = -1e300, scan_arg = 0;
  for (int i = 1; i < 20000; ++i) {
    const double s = 1.2 * i / 20000.0;
    const double v = CalcRankingValue(H.At(s), L, std::nullopt).value;
    if (v > scan_best) { scan_best = v; scan_arg = s; }
  }
  EXPECT_GE(a.optimal_ranking_value, scan_best - 1e-9 * std::abs(scan_best));
  EXPECT_NEAR(*a.optimal_scale, scan_arg, 1e-4);
  EXPECT_GT(*a.optimal_scale, ErrataOptimum(10, kGraspII.kappa_a, kGraspII.kappa_f, 0.1));
}

TEST(GripForceTest, FrictionalOptimumAtVanishingForceIsFlagged) {
  // H^r of Grasp II only loses stiffness as the force grows: the best force tends to zero.
  const ForceScaleAnalysis a = Analyze(kGraspII, true);
  ASSERT_TRUE(a.optimal_scale.has_value());
  EXPECT_EQ(a.optimum_location, OptimumLocation::kVanishingForce);
  EXPECT_LE(*a.optimal_scale, 2e-6);
}

// A stiffness that is linear in s with no sliding terms: H(s) = K0 + s K1, diagonal, so
// λ_min(s) is the least of six straight lines, known in closed form.
ForceScaledStiffness Diagonal(const Vector6d& k0, const Vector6d& k1) {
  ForceScaledStiffness H;
  H.K0 = k0.asDiagonal();
  H.K1 = k1.asDiagonal();
  return H;
}

TEST(GripForceTest, OptimumBetweenTheLastStableGridPointAndTheUpperBoundIsFound) {
  // λ_a(s) = 1 + s rises; λ_b(s) = 41 (1.1 - s) falls to zero at s = 1.1 (the upper
  // bound). λ_min peaks where they cross, s* = 44.1/42 = 1.05, λ* = 2.05: above the
  // search grid's point at s = 1 and below its next one (10^(1/20) = 1.122), which is
  // unstable. A refinement towards the previous grid point only would report s = 1.
  Vector6d k0, k1;
  k0 << 1, 41 * 1.1, 100, 100, 100, 100;
  k1 << 1, -41, 0, 0, 0, 0;
  const ForceScaleAnalysis a = AnalyzeForceScale(Diagonal(k0, k1), 1.0, std::nullopt);
  ASSERT_EQ(a.stable.size(), 1u);
  EXPECT_NEAR(a.stable[0].upper, 1.1, 1e-12);
  ASSERT_TRUE(a.optimal_scale.has_value());
  EXPECT_NEAR(*a.optimal_scale, 44.1 / 42, 1e-9);
  EXPECT_NEAR(a.optimal_ranking_value, 1 + 44.1 / 42, 1e-9);
  EXPECT_EQ(a.optimum_location, OptimumLocation::kInterior);
}

TEST(GripForceTest, LowerBoundIsZeroWhenLambdaMinOnlyTendsToZero) {
  // λ_min(s) = s > 0 for every s > 0, against |λ|_max = 10^6: below s = 10^-3 it is within
  // the definiteness tolerance (10^-9 |λ|_max) of zero, but it never crosses it, so the
  // stable range starts at 0, not at a grid point where the tolerance flips.
  Vector6d k0, k1;
  k0 << 0, 1e6, 1e6, 1e6, 1e6, 1e6;
  k1 << 1, 0, 0, 0, 0, 0;
  const ForceScaleAnalysis a = AnalyzeForceScale(Diagonal(k0, k1), 1.0, std::nullopt);
  ASSERT_EQ(a.stable.size(), 1u);
  EXPECT_EQ(a.stable[0].lower, 0.0);
  EXPECT_FALSE(a.stable[0].upper_bounded);
}

TEST(GripForceTest, RunWithinTheToleranceOnlyIsNotStable) {
  // λ_min(s) = 10^-4 s stays below 10^-9 |λ|_max = 10^3 up to s = 10^7, beyond the search:
  // positive, but never definite within the tolerance, so no stable range.
  Vector6d k0, k1;
  k0 << 0, 1e12, 1e12, 1e12, 1e12, 1e12;
  k1 << 1e-4, 0, 0, 0, 0, 0;
  const ForceScaleAnalysis a = AnalyzeForceScale(Diagonal(k0, k1), 1.0, std::nullopt);
  EXPECT_TRUE(a.stable.empty());
  EXPECT_FALSE(a.optimal_scale.has_value());
}

}  // namespace
}  // namespace grasp::stability
