#include "stability/grasp_stiffness.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>

#include "stability/modal_analysis.h"
#include "tests/stability/energy_model.h"
#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using testing::Fingertip;
using testing::MakeSymmetricExample;
using testing::RandomEquilibriumGrasp;
using testing::RandomGraspOptions;
using testing::ScaledRelativeDifference;
using testing::Surface;
using testing::SymmetricExample;

Vector6d Diagonal(const Matrix6d& H) { return H.diagonal(); }

double OffDiagonalMax(const Matrix6d& H) {
  Matrix6d off = H;
  off.diagonal().setZero();
  return off.cwiseAbs().maxCoeff();
}

// Eq. 26 with the leading minus sign of H44 = H55 and H66 restored (ERRATA item 1).
Vector6d SeedEq26(const SymmetricExample& e) {
  const double kap = e.kappa_a * e.kappa_f / (e.kappa_a + e.kappa_f);
  const double kbp = e.kappa_b * e.kappa_f / (e.kappa_b + e.kappa_f);
  const double f = e.f_x;
  Vector6d d;
  d[0] = d[1] = -1.5 * e.k_y * f * kbp / (e.k_y - f * kbp) + 1.5 * e.k_x;
  d[2] = -3.0 * e.k_z * f * kap / (e.k_z - f * kap);
  d[3] = d[4] = -1.5 * (e.l_c - 1.0 / e.kappa_a) * (e.k_z * (e.l_c + 1.0 / e.kappa_f) - f) * f *
                kap / (e.k_z - f * kap);
  d[5] = -3.0 * (e.l_c - 1.0 / e.kappa_b) * (e.k_y * (e.l_c + 1.0 / e.kappa_f) - f) * f * kbp /
         (e.k_y - f * kbp);
  return d;
}

// Eq. 27 as printed.
Vector6d SeedEq27(const SymmetricExample& e) {
  const double f = e.f_x, l = e.l_c;
  Vector6d d;
  d[0] = d[1] = 1.5 * (e.k_x + e.k_y);
  d[2] = 3.0 * e.k_z;
  d[3] = d[4] = 1.5 * (e.k_z * l * l - f * l + f / (e.kappa_a + e.kappa_f));
  d[5] = 3.0 * (e.k_y * l * l - f * l + f / (e.kappa_b + e.kappa_f));
  return d;
}

struct NamedExample {
  const char* name;
  SymmetricExample e;
};

// The seed's Grasps I, II, III (Section 4.1: k_x = 1, f_x = 1, l_c = 0.1) and others,
// with k_y ≠ k_z and κ_a ≠ κ_b so that no entry can be right by symmetry alone.
const NamedExample kExamples[] = {
    {"Grasp I", {0.1, 1 / 0.02, 1 / 0.02, 1 / 0.02, 1, 10, 10, 1}},
    {"Grasp I stiff", {0.1, 1 / 0.02, 1 / 0.02, 1 / 0.02, 1, 40, 30, 1}},
    {"Grasp II", {0.1, -1 / 0.04, -1 / 0.04, 1 / 0.02, 1, 10, 10, 1}},
    {"Grasp II asym", {0.1, -1 / 0.04, -1 / 0.05, 1 / 0.02, 3, 7, 12, 0.6}},
    {"Grasp III", {0.1, 1 / 0.02, 1 / 0.02, -1 / 0.04, 1, 10, 10, 1}},
    {"Grasp III asym", {0.08, 1 / 0.015, 1 / 0.03, -1 / 0.06, 2, 90, 150, 1.5}},
    {"mixed saddle", {0.05, 30, -10, 80, 500, 300, 400, 4}},
    {"small pinch", {0.03, 80, 40, 100, 1000, 800, 900, 5}},
};

TEST(GraspStiffnessTest, SymmetricExampleMatchesSeedEq26WithSignErratum) {
  for (const auto& [name, e] : kExamples) {
    SCOPED_TRACE(name);
    const Matrix6d H = CalcFrictionlessStiffness(MakeSymmetricExample(e), Vector3d::Zero());
    const Vector6d expected = SeedEq26(e);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(H(i, i), expected[i], 1e-9 * std::abs(expected[i])) << "H" << i + 1 << i + 1;
    }
    EXPECT_LE(OffDiagonalMax(H), 1e-12 * Diagonal(H).cwiseAbs().maxCoeff());
  }
}

TEST(GraspStiffnessTest, SymmetricExampleMatchesSeedEq27) {
  for (const auto& [name, e] : kExamples) {
    SCOPED_TRACE(name);
    const Matrix6d H = CalcRollingStiffness(MakeSymmetricExample(e), Vector3d::Zero());
    const Vector6d expected = SeedEq27(e);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(H(i, i), expected[i], 1e-9 * std::abs(expected[i])) << "H" << i + 1 << i + 1;
    }
    EXPECT_LE(OffDiagonalMax(H), 1e-12 * Diagonal(H).cwiseAbs().maxCoeff());
  }
}

TEST(GraspStiffnessTest, GraspIIWithErrataValues) {
  // seed/ERRATA.md: Grasp II with k_y = k_z = 10, f_x = 1, k_x = 1.
  const Matrix6d H = CalcFrictionlessStiffness(MakeSymmetricExample(kExamples[2].e), Vector3d::Zero());
  Vector6d expected;
  expected << 14, 14, 25, 0.035, 0.035, 0.07;
  EXPECT_LE((Diagonal(H) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

struct RandomCase {
  const char* name;
  Surface surface;
  Fingertip tip;
};
const RandomCase kRandomCases[] = {
    {"convex/sphere", Surface::kConvex, Fingertip::kSphere},
    {"concave/sphere", Surface::kConcave, Fingertip::kSphere},
    {"mixed/sphere", Surface::kMixed, Fingertip::kSphere},
    {"convex/cup", Surface::kConvex, Fingertip::kCup},
    {"mixed/mixed", Surface::kMixed, Fingertip::kMixed},
};

TEST(GraspStiffnessTest, FrictionlessMatchesNumericalHessianOfPotentialEnergy) {
  std::mt19937_64 rng(20261213);
  for (const auto& c : kRandomCases) {
    for (int n = 3; n <= 6; ++n) {
      for (bool slip_stable : {true, false}) {
        SCOPED_TRACE(std::string(c.name) + " n=" + std::to_string(n) +
                     (slip_stable ? "" : " (tangential springs may slip)"));
        RandomGraspOptions o;
        o.contacts = n;
        o.surface = c.surface;
        o.fingertip = c.tip;
        o.slip_stable = slip_stable;
        const auto contacts = RandomEquilibriumGrasp(rng, o);
        const Vector3d p_ref = 0.02 * Vector3d::Random();
        const double L = CalcCharacteristicLength(contacts, p_ref);
        const Matrix6d H = CalcFrictionlessStiffness(contacts, p_ref);
        const Matrix6d H_num = testing::NumericalFrictionlessHessian(contacts, p_ref, L);
        EXPECT_LT(ScaledRelativeDifference(H, H_num, L), 1e-6);
      }
    }
  }
}

TEST(GraspStiffnessTest, RollingMatchesIntegratedPureRolling) {
  std::mt19937_64 rng(7);
  for (const auto& c : kRandomCases) {
    for (int n = 3; n <= 6; ++n) {
      for (double tilt : {0.0, 0.3}) {
        SCOPED_TRACE(std::string(c.name) + " n=" + std::to_string(n) + " tilt=" + std::to_string(tilt));
        RandomGraspOptions o;
        o.contacts = n;
        o.surface = c.surface;
        o.fingertip = c.tip;
        o.max_force_tilt = tilt;  // > 0: tangential preloads f_y, f_z
        const auto contacts = RandomEquilibriumGrasp(rng, o);
        const Vector3d p_ref = 0.02 * Vector3d::Random();
        const double L = CalcCharacteristicLength(contacts, p_ref);
        const Matrix6d H = CalcRollingStiffness(contacts, p_ref);
        const Matrix6d H_num = testing::NumericalRollingHessian(contacts, p_ref, L);
        EXPECT_LT(ScaledRelativeDifference(H, H_num, L), 1e-6);
      }
    }
  }
}

TEST(GraspStiffnessTest, FrictionNeverReducesStabilityWhenEq21HoldsAndPreloadIsNormal) {
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    RandomGraspOptions o;
    o.contacts = 2 + trial % 5;
    o.surface = static_cast<Surface>(trial % 3);
    o.fingertip = static_cast<Fingertip>(trial % 3);
    const auto contacts = RandomEquilibriumGrasp(rng, o);
    const Vector3d p_ref = 0.02 * Vector3d::Random();
    const double L = CalcCharacteristicLength(contacts, p_ref);
    const auto Hs = MakeFrictionlessStiffness(contacts, p_ref);
    ASSERT_TRUE(Hs.SlipConditionHolds(1.0));
    const Vector6d d = LengthScale(L);
    const Matrix6d Hd = d.asDiagonal() * (CalcRollingStiffness(contacts, p_ref) - Hs.At(1.0)) *
                        d.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hd);
    worst = std::min(worst, es.eigenvalues()[0] / es.eigenvalues().cwiseAbs().maxCoeff());
  }
  EXPECT_GT(worst, -1e-10);
}

TEST(GraspStiffnessTest, RigidTangentialSpringsGiveTheOneDimensionalSpringModel) {
  // Rimon–Burdick and Howard–Kumar: k_y, k_z → ∞ leaves H_f + H_c + H_kx, the stiffness of
  // fingertips held on their normal lines. Compared with that model's own energy.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 8; ++trial) {
    RandomGraspOptions o;
    o.contacts = 3 + trial % 4;
    o.fingertip = trial % 2 ? Fingertip::kSphere : Fingertip::kMixed;
    auto contacts = RandomEquilibriumGrasp(rng, o);
    for (auto& c : contacts) c.k_C[1] = c.k_C[2] = 1e12;
    const Vector3d p_ref = Vector3d::Zero();
    const double L = CalcCharacteristicLength(contacts, p_ref);
    const Matrix6d H = CalcFrictionlessStiffness(contacts, p_ref);
    const Matrix6d H_1d = testing::NumericalNormalSpringHessian(contacts, p_ref, L);
    EXPECT_LT(ScaledRelativeDifference(H, H_1d, L), 1e-6) << "trial " << trial;
  }
}

TEST(GraspStiffnessTest, PointFingersOnFlatFacesGiveNguyen) {
  // Nguyen: κ_f → ∞, κ_a = κ_b = 0, k_y, k_z → ∞. Point fingers (1 µm tips) on planes.
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    RandomGraspOptions o;
    o.contacts = 3 + trial % 4;
    auto contacts = RandomEquilibriumGrasp(rng, o);
    for (auto& c : contacts) {
      c.kappa1 = c.kappa2 = 0.0;
      c.kappa_f = 1e6;
      c.k_C[1] = c.k_C[2] = 1e12;
    }
    const Vector3d p_ref = 0.01 * Vector3d::Random();
    const double L = CalcCharacteristicLength(contacts, p_ref);
    const Matrix6d H = CalcFrictionlessStiffness(contacts, p_ref);
    EXPECT_LT(ScaledRelativeDifference(H, testing::NumericalNormalSpringHessian(contacts, p_ref, L), L),
              1e-6);
  }
}

TEST(GraspStiffnessTest, FlatTipAndFlatObjectAreLimitsWithoutSingularity) {
  std::mt19937_64 rng(9);
  RandomGraspOptions o;
  o.contacts = 4;
  o.surface = Surface::kConvex;
  auto contacts = RandomEquilibriumGrasp(rng, o);
  auto flat_tip = contacts, nearly_flat_tip = contacts;
  for (auto& c : flat_tip) c.kappa_f = 0.0;
  for (auto& c : nearly_flat_tip) c.kappa_f = 1e-7;
  const double L = CalcCharacteristicLength(contacts, Vector3d::Zero());
  const Matrix6d H0 = CalcFrictionlessStiffness(flat_tip, Vector3d::Zero());
  ASSERT_TRUE(H0.allFinite());
  EXPECT_LT(ScaledRelativeDifference(H0, CalcFrictionlessStiffness(nearly_flat_tip, Vector3d::Zero()), L),
            1e-6);

  auto flat_object = contacts, nearly_flat_object = contacts;
  for (auto& c : flat_object) c.kappa1 = c.kappa2 = 0.0;
  for (auto& c : nearly_flat_object) c.kappa1 = c.kappa2 = 1e-9;
  const Matrix6d H1 = CalcFrictionlessStiffness(flat_object, Vector3d::Zero());
  ASSERT_TRUE(H1.allFinite());
  EXPECT_LT(ScaledRelativeDifference(H1, CalcFrictionlessStiffness(nearly_flat_object, Vector3d::Zero()), L),
            1e-6);
}

TEST(GraspStiffnessTest, ChangeOfReferencePointIsACongruence) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    RandomGraspOptions o;
    o.contacts = 3 + trial % 4;
    o.max_force_tilt = trial % 2 ? 0.3 : 0.0;
    const auto contacts = RandomEquilibriumGrasp(rng, o);
    const Vector3d p1 = 0.03 * Vector3d::Random(), p2 = 0.03 * Vector3d::Random();
    const double L = CalcCharacteristicLength(contacts, p2);
    for (bool rolling : {false, true}) {
      if (!rolling && o.max_force_tilt > 0) continue;
      auto calc = [&](const Vector3d& p) {
        return rolling ? CalcRollingStiffness(contacts, p) : CalcFrictionlessStiffness(contacts, p);
      };
      const Matrix6d H1 = calc(p1), H2 = calc(p2);
      EXPECT_LT(ScaledRelativeDifference(ShiftReferencePoint(H1, p2 - p1), H2, L), 1e-9);
      // Sylvester: the signs of the eigenvalues do not depend on the reference point.
      const Eigen::SelfAdjointEigenSolver<Matrix6d> e1(H1), e2(H2);
      for (int i = 0; i < 6; ++i) {
        const double tol1 = 1e-9 * e1.eigenvalues().cwiseAbs().maxCoeff();
        const double tol2 = 1e-9 * e2.eigenvalues().cwiseAbs().maxCoeff();
        const int neg1 = (e1.eigenvalues().array() < -tol1).count();
        const int neg2 = (e2.eigenvalues().array() < -tol2).count();
        EXPECT_EQ(neg1, neg2);
      }
    }
  }
}

TEST(GraspStiffnessTest, TwoFingerSpinAboutTheGraspAxisHasZeroStiffness) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    RandomGraspOptions o;
    o.contacts = 2;
    o.fingertip = static_cast<Fingertip>(trial % 3);
    const auto contacts = RandomEquilibriumGrasp(rng, o);
    const Vector3d p_ref = 0.02 * Vector3d::Random();
    const double L = CalcCharacteristicLength(contacts, p_ref);
    const auto spin = FindSpinMode(contacts, p_ref, L);
    ASSERT_TRUE(spin.has_value());
    const Vector6d d = LengthScale(L);
    const Vector6d spin_L = spin->cwiseQuotient(d).normalized();
    for (const Matrix6d& H : {CalcFrictionlessStiffness(contacts, p_ref), CalcRollingStiffness(contacts, p_ref)}) {
      const Matrix6d H_L = d.asDiagonal() * H * d.asDiagonal();
      EXPECT_LT((H_L * spin_L).norm(), 1e-12 * H_L.norm());
    }
  }
}

TEST(GraspStiffnessTest, SlidingTermsGiveTheForceDerivative) {
  std::mt19937_64 rng(19);
  RandomGraspOptions o;
  o.contacts = 5;
  const auto contacts = RandomEquilibriumGrasp(rng, o);
  const auto H = MakeFrictionlessStiffness(contacts, Vector3d::Zero());
  for (double s : {0.3, 1.0, 1.7}) {
    const double h = 1e-5 * s;
    const Matrix6d numeric = (H.At(s + h) - H.At(s - h)) / (2 * h);
    EXPECT_LT((H.DerivativeAt(s) - numeric).cwiseAbs().maxCoeff(),
              1e-7 * numeric.cwiseAbs().maxCoeff());
  }
}

}  // namespace
}  // namespace grasp::stability
