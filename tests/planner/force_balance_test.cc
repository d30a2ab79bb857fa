// BalanceForces(): exact equilibrium nearest to normal pressing, at the grip force.
#include "planner/force_balance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace grasp::planner {
namespace {

using Eigen::Vector3d;

struct Wrench {
  Vector3d force{Vector3d::Zero()}, moment{Vector3d::Zero()};
};
Wrench Net(const std::vector<Vector3d>& p, const std::vector<Vector3d>& f, const Vector3d& p_ref) {
  Wrench w;
  for (std::size_t i = 0; i < p.size(); ++i) {
    w.force += f[i];
    w.moment += (p[i] - p_ref).cross(f[i]);
  }
  return w;
}

TEST(ForceBalanceTest, AntipodalPairPressesEquallyAlongItsNormals) {
  const std::vector<Vector3d> p{{0.03, 0, 0}, {-0.03, 0, 0}}, n{{1, 0, 0}, {-1, 0, 0}};
  const auto b = BalanceForces(p, n, Vector3d::Zero(), 0.03, 5.0, 0.1);
  ASSERT_TRUE(b.has_value());
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(b->f_C[i].isApprox(-5.0 * n[i], 1e-12));
    EXPECT_NEAR(b->tilt[i], 0.0, 1e-12);
  }
}

TEST(ForceBalanceTest, ForcesBalanceExactlyAtTheGripForce) {
  // Case: four contacts on a sphere near tetrahedral directions, with normals turned a few
  // degrees: the balance is exact to rounding and the mean normal force is the grip force.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  const std::vector<Vector3d> dirs{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  std::vector<Vector3d> p, n;
  for (const Vector3d& d : dirs) {
    p.push_back(0.04 * d.normalized());
    n.push_back((d.normalized() + Vector3d(noise(rng), noise(rng), noise(rng))).normalized());
  }
  const Vector3d p_ref(0.001, -0.002, 0.0015);
  const auto b = BalanceForces(p, n, p_ref, 0.04, 3.0, 0.1);
  ASSERT_TRUE(b.has_value());
  const Wrench w = Net(p, b->f_C, p_ref);
  EXPECT_LT(w.force.norm(), 1e-12 * 12);
  EXPECT_LT(w.moment.norm(), 1e-12 * 12 * 0.04);
  double mean_normal = 0;
  for (int i = 0; i < 4; ++i) mean_normal += -b->f_C[i].dot(n[i]) / 4;
  EXPECT_NEAR(mean_normal, 3.0, 1e-12);
  EXPECT_GT(b->max_tilt, 0.0);
}

TEST(ForceBalanceTest, MinimumShareBoundsTheNormalForceNotTheMagnitude) {
  // Issue 11: the share was tested on |f|, so a finger whose force is mostly tangential
  // (0.46 N of normal force on the drill against the 10 % of 5 N) passed. Find a balanced
  // set (seeded) with every |f_i| above the share but some normal force below it: it must
  // now be refused, and every accepted set must meet the share on its normal forces.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int refused_by_normal = 0, accepted = 0;
  for (int trial = 0; trial < 20000 && refused_by_normal < 5; ++trial) {
    std::vector<Vector3d> p, n;
    for (int i = 0; i < 3; ++i) {
      const Vector3d d = Vector3d(u(rng), u(rng), u(rng)).normalized();
      p.push_back(0.04 * d);
      n.push_back((d + 0.8 * Vector3d(u(rng), u(rng), u(rng))).normalized());
    }
    const auto loose = BalanceForces(p, n, Vector3d::Zero(), 0.04, 5.0, 1e-9);
    if (!loose) continue;
    bool all_magnitudes = true, all_normals = true;
    for (int i = 0; i < 3; ++i) {
      all_magnitudes = all_magnitudes && loose->f_C[i].norm() >= 0.5;
      all_normals = all_normals && -loose->f_C[i].dot(n[i]) >= 0.5;
    }
    const auto strict = BalanceForces(p, n, Vector3d::Zero(), 0.04, 5.0, 0.1);
    EXPECT_EQ(strict.has_value(), all_normals);
    if (strict) ++accepted;
    if (all_magnitudes && !all_normals) ++refused_by_normal;
  }
  EXPECT_GE(refused_by_normal, 5);  // the case the old test let through
  EXPECT_GT(accepted, 0);
}

TEST(ForceBalanceTest, NoPositiveDistributionIsNoBalance) {
  // Two contacts pushing the same way cannot balance.
  const std::vector<Vector3d> p{{0.03, 0, 0}, {0.03, 0.01, 0}}, n{{1, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(BalanceForces(p, n, Vector3d::Zero(), 0.03, 5.0, 0.1).has_value());
}

// With a load the forces carry it exactly: Σ f + F = 0 and Σ c × f + d × F = 0 to rounding.
// A pinch from the sides holds a weight only by tangential forces (friction): the tilt is
// atan(W / 2 / g); a weight pushed up from below by a third finger is carried by pressing.
TEST(ForceBalanceTest, ALoadIsCarriedExactly) {
  const Vector3d p_ref = Vector3d::Zero();
  const Vector3d F(0, 0, -4.0), point(0, 0, -0.01);
  Eigen::Matrix<double, 6, 1> load;
  load << F, (point - p_ref).cross(F);
  const std::vector<Vector3d> p{{0.03, 0, 0}, {-0.03, 0, 0}}, n{{1, 0, 0}, {-1, 0, 0}};
  BalanceFailure why = BalanceFailure::kNotFinite;
  const auto pinch = BalanceForces(p, n, p_ref, 0.03, 5.0, 0.1, load, &why);
  ASSERT_TRUE(pinch.has_value());
  EXPECT_EQ(why, BalanceFailure::kNone);
  Wrench w = Net(p, pinch->f_C, p_ref);
  EXPECT_LT((w.force + F).norm(), 1e-12);
  EXPECT_LT((w.moment + (point - p_ref).cross(F)).norm(), 1e-12);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(std::tan(pinch->tilt[i]), 2.0 / 5.0, 1e-9);  // W/2 over the grip
  // Three fingers, one below: its press carries the weight, the tilt stays small.
  const std::vector<Vector3d> p3{{0.03, 0, 0}, {-0.03, 0, 0}, {0, 0, -0.03}}, n3{{1, 0, 0}, {-1, 0, 0}, {0, 0, -1}};
  Eigen::Matrix<double, 6, 1> centred;
  centred << F, Vector3d::Zero();
  const auto below = BalanceForces(p3, n3, p_ref, 0.03, 5.0, 0.1, centred, &why);
  ASSERT_TRUE(below.has_value());
  w = Net(p3, below->f_C, p_ref);
  EXPECT_LT((w.force + F).norm(), 1e-12);
  EXPECT_LT(below->max_tilt, 0.01);  // step 1 nearly balances (regularised), step 2 the rest
  EXPECT_GT(-below->f_C[2].dot(n3[2]), 4.0);  // the lower finger presses with at least the weight
  // The same weight pulling the object up, away from the lower finger: it would have to pull.
  Eigen::Matrix<double, 6, 1> lift;
  lift << -20 * F, Vector3d::Zero();
  EXPECT_FALSE(BalanceForces(p3, n3, p_ref, 0.03, 5.0, 0.1, lift, &why).has_value());
  EXPECT_TRUE(why == BalanceFailure::kPulls || why == BalanceFailure::kNoPositiveDistribution);
  // A light weight leaves the lower finger pressing with it alone, below half the grip force.
  lift << F / 4.0, Vector3d::Zero();
  EXPECT_FALSE(BalanceForces(p3, n3, p_ref, 0.03, 5.0, 0.5, lift, &why).has_value());
  EXPECT_EQ(why, BalanceFailure::kBelowShare);
}

}  // namespace
}  // namespace grasp::planner
