#include "stability/modal_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "stability/grasp_stiffness.h"
#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

TEST(ModalAnalysisTest, CharacteristicLengthIsRmsContactDistance) {
  // Case: the seed's example, every contact at l_c.
  EXPECT_NEAR(CalcCharacteristicLength(testing::MakeSymmetricExample({0.07}), Vector3d::Zero()), 0.07,
              1e-15);
  // Case: distances 3 and 4 about p_ref = (1, 0, 0): sqrt((9 + 16) / 2).
  std::vector<Contact> c(2);
  c[0].p_OC = Vector3d(4, 0, 0);
  c[1].p_OC = Vector3d(1, 4, 0);
  EXPECT_NEAR(CalcCharacteristicLength(c, Vector3d(1, 0, 0)), std::sqrt(12.5), 1e-15);
  // Case: every contact at the reference point.
  c[0].p_OC = c[1].p_OC = Vector3d::Zero();
  EXPECT_THAT([&] { CalcCharacteristicLength(c, Vector3d::Zero()); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("characteristic length is zero")));
}

TEST(ModalAnalysisTest, RankingValueScalesRotationsByTheCharacteristicLength) {
  Matrix6d H = Matrix6d::Zero();
  H.diagonal() << 14, 14, 25, 0.035, 0.035, 0.07;  // seed Grasp II (ERRATA)
  const ModalAnalysis m = AnalyzeModes(H, 0.1, std::nullopt);
  EXPECT_NEAR(m.min_eigenvalue, 0.035, 1e-15);
  EXPECT_NEAR(m.ranking_value, 3.5, 1e-12);  // 0.035 N m/rad / (0.1 m)² in N/m
  Vector6d expected;
  expected << 3.5, 3.5, 7, 14, 14, 25;
  EXPECT_LT((m.scaled_eigenvalues - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(m.positive_definite);
  // The weakest mode is a rotation about x or y, normalised as |[δp; L δθ]| = 1.
  EXPECT_NEAR(m.weakest_mode.head<3>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(0.1 * m.weakest_mode.tail<3>().norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(m.weakest_mode[5]), 0.0, 1e-12);
  // The hot path agrees.
  Vector6d mode;
  const RankingValue r = CalcRankingValue(H, 0.1, std::nullopt, &mode);
  EXPECT_NEAR(r.value, m.ranking_value, 1e-12);
  EXPECT_NEAR(std::abs(mode.dot(m.weakest_mode)), m.weakest_mode.squaredNorm(), 1e-12);
  EXPECT_EQ(r.positive_definite, m.positive_definite);
}

TEST(ModalAnalysisTest, DefinitenessUsesARelativeTolerance) {
  Matrix6d H = Matrix6d::Identity();
  H(5, 5) = 1e-12;  // below 1e-9 of the largest: rounding, not stiffness
  EXPECT_FALSE(AnalyzeModes(H, 1.0, std::nullopt).positive_definite);
  H(5, 5) = 1e-6;
  EXPECT_TRUE(AnalyzeModes(H, 1.0, std::nullopt).positive_definite);
  H(5, 5) = -1e-6;
  EXPECT_FALSE(AnalyzeModes(H, 1.0, std::nullopt).positive_definite);
  EXPECT_FALSE(AnalyzeModes(Matrix6d::Zero(), 1.0, std::nullopt).positive_definite);
}

TEST(ModalAnalysisTest, CollinearContactsHaveASpinModeThatTheRankingLeavesOut) {
  std::mt19937_64 rng(23);
  testing::RandomGraspOptions o;
  o.contacts = 2;
  o.surface = testing::Surface::kConcave;
  const auto contacts = testing::RandomEquilibriumGrasp(rng, o);
  const Vector3d p_ref = (contacts[0].p_OC + contacts[1].p_OC) / 2 + Vector3d(0.01, 0, 0);
  const double L = CalcCharacteristicLength(contacts, p_ref);
  const auto spin = FindSpinMode(contacts, p_ref, L);
  ASSERT_TRUE(spin.has_value());
  // The spin axis is the line through the contacts.
  const Vector3d axis = (contacts[1].p_OC - contacts[0].p_OC).normalized();
  EXPECT_NEAR(std::abs(spin->tail<3>().dot(axis)), 1.0, 1e-12);

  const Matrix6d H = CalcRollingStiffness(contacts, p_ref);
  const ModalAnalysis with = AnalyzeModes(H, L, spin);
  const ModalAnalysis without = AnalyzeModes(H, L, std::nullopt);
  EXPECT_FALSE(without.positive_definite);  // λ_min = 0: the spin
  EXPECT_NEAR(without.scaled_eigenvalues[0], 0.0, 1e-9 * without.scaled_eigenvalues[5]);
  EXPECT_TRUE(with.spin_mode_excluded);
  EXPECT_FALSE(with.positive_definite);  // all six modes: still not ≻ 0
  // The ranked value is the smallest of the other five eigenvalues.
  EXPECT_NEAR(with.ranking_value, without.scaled_eigenvalues[1], 1e-9 * without.scaled_eigenvalues[5]);
  EXPECT_NEAR(CalcRankingValue(H, L, spin).value, with.ranking_value, 1e-9 * without.scaled_eigenvalues[5]);
  Vector6d mode;
  CalcRankingValue(H, L, spin, &mode);
  EXPECT_NEAR(std::abs(mode.dot(with.weakest_mode)) / with.weakest_mode.squaredNorm(), 1.0, 1e-9);
  // The weakest ranked mode is orthogonal to the spin in the scaled metric.
  const Vector6d d = LengthScale(L);
  EXPECT_NEAR(with.weakest_mode.cwiseQuotient(d).dot(spin->cwiseQuotient(d)), 0.0, 1e-9);
}

TEST(ModalAnalysisTest, ThreeContactsOnALineAreCollinearAndATriangleIsNot) {
  std::vector<Contact> c(3);
  c[0].p_OC = Vector3d(0, 0, 0);
  c[1].p_OC = Vector3d(0.05, 0.05, 0);
  c[2].p_OC = Vector3d(0.1, 0.1, 0);
  EXPECT_TRUE(FindSpinMode(c, Vector3d::Zero(), 0.07).has_value());
  c[2].p_OC.z() = 1e-4;
  EXPECT_FALSE(FindSpinMode(c, Vector3d::Zero(), 0.07).has_value());
}

}  // namespace
}  // namespace grasp::stability
