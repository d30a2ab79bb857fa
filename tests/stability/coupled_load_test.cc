// The two extensions of the seed's model (docs/stability-model.md): a coupled fingertip
// stiffness K_C in place of three springs, and a constant external load (the object's
// weight). Every closed form is checked against the independent energy model
// (tests/stability/energy_model.cc), which only knows the potential: ½ δᵀ K δ per spring and
// -F · (point(ε) - point(0)) for the load.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>

#include "stability/grasp_analysis.h"
#include "stability/grasp_stiffness.h"
#include "stability/grip_force.h"
#include "stability/modal_analysis.h"
#include "tests/stability/energy_model.h"
#include "tests/stability/random_grasps.h"

namespace grasp::stability {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using testing::Coupling;
using testing::Fingertip;
using testing::RandomEquilibriumGrasp;
using testing::RandomGraspOptions;
using testing::ScaledRelativeDifference;
using testing::Surface;

struct Case {
  const char* name;
  Surface surface;
  Fingertip tip;
};
const Case kCases[] = {
    {"convex/sphere", Surface::kConvex, Fingertip::kSphere},
    {"concave/sphere", Surface::kConcave, Fingertip::kSphere},
    {"convex/cup", Surface::kConvex, Fingertip::kCup},
    {"mixed/mixed", Surface::kMixed, Fingertip::kMixed},
};

struct NamedCoupling {
  const char* name;
  Coupling coupling;
};
const NamedCoupling kCouplings[] = {
    {"random K", Coupling::kRandom},
    {"strongly coupled K", Coupling::kStrong},
    {"K from a finger Jacobian", Coupling::kJacobian},
};

/// The largest off-diagonal entry of a contact's K in its own frame, relative to the largest:
/// the coupling the test exercises.
double CouplingOf(const Contact& c) {
  Matrix3d R_f;
  R_f << c.nhat_C, c.d1_C, c.nhat_C.cross(c.d1_C);
  Matrix3d K = R_f.transpose() * *c.K_C * R_f;
  const double size = K.cwiseAbs().maxCoeff();
  K.diagonal().setZero();
  return K.cwiseAbs().maxCoeff() / size;
}

TEST(CoupledStiffnessTest, FrictionlessMatchesNumericalHessianOfPotentialEnergy) {
  std::mt19937_64 rng(20261216);
  double coupling_seen = 0;
  for (const auto& c : kCases) {
    for (const auto& k : kCouplings) {
      for (int n = 3; n <= 5; ++n) {
        SCOPED_TRACE(std::string(c.name) + ", " + k.name + ", n=" + std::to_string(n));
        RandomGraspOptions o;
        o.contacts = n;
        o.surface = c.surface;
        o.fingertip = c.tip;
        o.coupling = k.coupling;
        const auto contacts = RandomEquilibriumGrasp(rng, o);
        for (const Contact& contact : contacts) coupling_seen = std::max(coupling_seen, CouplingOf(contact));
        const Vector3d p_ref = 0.02 * Vector3d::Random();
        const double L = CalcCharacteristicLength(contacts, p_ref);
        const Matrix6d H = CalcFrictionlessStiffness(contacts, p_ref);
        const Matrix6d H_num = testing::NumericalFrictionlessHessian(contacts, p_ref, L);
        EXPECT_LT(ScaledRelativeDifference(H, H_num, L), 1e-6);
      }
    }
  }
  EXPECT_GT(coupling_seen, 0.3);  // the off-diagonal terms are exercised, not negligible
}

TEST(CoupledStiffnessTest, RollingMatchesIntegratedPureRolling) {
  std::mt19937_64 rng(31);
  for (const auto& c : kCases) {
    for (const auto& k : kCouplings) {
      for (int n : {3, 5}) {
        for (double tilt : {0.0, 0.3}) {
          SCOPED_TRACE(std::string(c.name) + ", " + k.name + ", n=" + std::to_string(n) +
                       " tilt=" + std::to_string(tilt));
          RandomGraspOptions o;
          o.contacts = n;
          o.surface = c.surface;
          o.fingertip = c.tip;
          o.coupling = k.coupling;
          o.max_force_tilt = tilt;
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
}

// The seed's three springs written as a matrix, K_C = R_f diag(k) R_fᵀ, take the coupled code
// path (rounding leaves off-diagonal entries of 1e-16) and must give today's numbers.
TEST(CoupledStiffnessTest, SeedSpringsAsAMatrixReproduceTheDiagonalModel) {
  std::mt19937_64 rng(5);
  for (const auto& c : kCases) {
    for (int n = 2; n <= 5; ++n) {
      SCOPED_TRACE(std::string(c.name) + " n=" + std::to_string(n));
      RandomGraspOptions o;
      o.contacts = n;
      o.surface = c.surface;
      o.fingertip = c.tip;
      o.slip_stable = n % 2 == 0;  // also grasps where Eq. 21 fails
      auto diagonal = RandomEquilibriumGrasp(rng, o);
      auto matrix = diagonal;
      for (Contact& k : matrix) {
        Matrix3d R_f;
        R_f << k.nhat_C, k.d1_C, k.nhat_C.cross(k.d1_C);
        k.K_C = R_f * k.k_C.asDiagonal() * R_f.transpose();
        k.k_C = Vector3d(1, 2, 3);  // ignored when K_C is set
      }
      const Vector3d p_ref = 0.02 * Vector3d::Random();
      const auto Hd = MakeFrictionlessStiffness(diagonal, p_ref), Hm = MakeFrictionlessStiffness(matrix, p_ref);
      ASSERT_TRUE(Hm.sliding[0].coupled);
      for (double s : {0.3, 1.0}) {
        if (!Hd.SlipConditionHolds(s)) continue;
        EXPECT_LT((Hd.At(s) - Hm.At(s)).cwiseAbs().maxCoeff(), 1e-12 * Hd.At(s).cwiseAbs().maxCoeff());
      }
      if (std::isinf(Hd.SlipLimitScale())) {
        EXPECT_EQ(Hd.SlipLimitScale(), Hm.SlipLimitScale());
      } else {
        EXPECT_NEAR(Hd.SlipLimitScale(), Hm.SlipLimitScale(), 1e-12 * Hd.SlipLimitScale());
      }
      for (std::size_t i = 0; i < Hd.sliding.size(); ++i) {
        EXPECT_EQ(Hd.sliding[i].Holds(1.0), Hm.sliding[i].Holds(1.0));
        EXPECT_NEAR(Hd.sliding[i].MinMargin(1.0), Hm.sliding[i].MinMargin(1.0), 1e-9);
      }
      const Matrix6d Hr = CalcRollingStiffness(diagonal, p_ref);
      EXPECT_LT((Hr - CalcRollingStiffness(matrix, p_ref)).cwiseAbs().maxCoeff(), 1e-12 * Hr.cwiseAbs().maxCoeff());
    }
  }
}

// A coupled K changes the answer: the normal spring left when the tip slides freely is
// 1 / (K⁻¹)_nn, below K_nn, and a frictionless grasp of point fingers on flat faces (where only
// the normal springs act, Nguyen's model) has exactly that stiffness.
TEST(CoupledStiffnessTest, FrictionlessPointFingersOnFlatFacesFeelTheSlidingNormalSpring) {
  // Three fingers pressing a triangular prism's faces at 120°, all in the xy-plane.
  std::vector<Contact> contacts;
  const Matrix3d K = (Eigen::Matrix3d() << 900, 300, 200, 300, 500, -100, 200, -100, 400).finished();
  for (int i = 0; i < 3; ++i) {
    const double theta = 2 * M_PI * i / 3;
    Contact c;
    c.nhat_C = Vector3d(std::cos(theta), std::sin(theta), 0);
    c.d1_C = Vector3d(-std::sin(theta), std::cos(theta), 0);
    c.p_OC = 0.05 * c.nhat_C;
    c.kappa_f = 1e6;  // a point
    c.K_C = K;        // the same matrix in O for every finger: differently coupled in each frame
    c.f_C = -2.0 * c.nhat_C;
    contacts.push_back(c);
  }
  const Matrix6d H = CalcFrictionlessStiffness(contacts, Vector3d::Zero());
  const Matrix6d H_num = testing::NumericalFrictionlessHessian(contacts, Vector3d::Zero(), 0.05);
  EXPECT_LT(ScaledRelativeDifference(H, H_num, 0.05), 1e-6);
  // Translation along x: Σ k_eff,i (n_i · x)² for the normal springs alone.
  double expected = 0;
  const Matrix3d K_inv = K.inverse();
  for (const Contact& c : contacts) expected += std::pow(c.nhat_C.x(), 2) / c.nhat_C.dot(K_inv * c.nhat_C);
  EXPECT_NEAR(H(0, 0), expected, 1e-6 * expected);
  double uncoupled = 0;
  for (const Contact& c : contacts) uncoupled += std::pow(c.nhat_C.x(), 2) * c.nhat_C.dot(K * c.nhat_C);
  EXPECT_LT(H(0, 0), 0.95 * uncoupled);
}

TEST(CoupledStiffnessTest, ForceDerivativeAndSlipLimitOfCoupledSlidingBlocks) {
  std::mt19937_64 rng(77);
  RandomGraspOptions o;
  o.contacts = 4;
  o.surface = Surface::kConvex;
  o.coupling = Coupling::kStrong;
  const auto contacts = RandomEquilibriumGrasp(rng, o);
  const auto H = MakeFrictionlessStiffness(contacts, Vector3d::Zero());
  ASSERT_TRUE(H.sliding[0].coupled);
  for (double s : {0.3, 1.0, 1.7}) {
    const double h = 1e-5 * s;
    const Matrix6d numeric = (H.At(s + h) - H.At(s - h)) / (2 * h);
    EXPECT_LT((H.DerivativeAt(s) - numeric).cwiseAbs().maxCoeff(), 1e-7 * numeric.cwiseAbs().maxCoeff());
  }
  // The slip limit is where a 2×2 margin k_tt - s f_x diag(κ') first becomes singular.
  const double limit = H.SlipLimitScale();
  ASSERT_TRUE(std::isfinite(limit));
  EXPECT_TRUE(H.SlipConditionHolds(limit * (1 - 1e-6)));
  EXPECT_FALSE(H.SlipConditionHolds(limit * (1 + 1e-6)));
  double det_min = 1e300;
  for (const auto& t : H.sliding) det_min = std::min(det_min, std::abs(t.Margin(limit).determinant() / t.k.determinant()));
  EXPECT_LT(det_min, 1e-9);
}

/// A grasp of n contacts in equilibrium with a load: one contact of an (n + 1)-contact
/// equilibrium grasp becomes the load, acting at a point moved along its line of action.
std::pair<std::vector<Contact>, ExternalLoad> RandomLoadedGrasp(std::mt19937_64& rng, RandomGraspOptions o) {
  o.contacts += 1;
  std::vector<Contact> contacts = RandomEquilibriumGrasp(rng, o);
  const Contact dropped = contacts.back();
  contacts.pop_back();
  ExternalLoad load;
  load.force = dropped.f_C;
  load.point = dropped.p_OC + std::uniform_real_distribution<double>(-0.05, 0.05)(rng) * dropped.f_C.normalized();
  return {contacts, load};
}

TEST(ExternalLoadTest, LoadTermMatchesTheEnergyModelInBothModels) {
  std::mt19937_64 rng(2026);
  double load_term_seen = 0;
  for (const auto& c : kCases) {
    for (Coupling coupling : {Coupling::kSeedSprings, Coupling::kJacobian}) {
      for (int n = 3; n <= 5; ++n) {
        SCOPED_TRACE(std::string(c.name) + " n=" + std::to_string(n) +
                     (coupling == Coupling::kSeedSprings ? "" : ", coupled K"));
        RandomGraspOptions o;
        o.contacts = n;
        o.surface = c.surface;
        o.fingertip = c.tip;
        o.coupling = coupling;
        const auto [contacts, load] = RandomLoadedGrasp(rng, o);
        const Vector3d p_ref = 0.02 * Vector3d::Random();
        const double L = CalcCharacteristicLength(contacts, p_ref);
        const Matrix6d Hs = CalcFrictionlessStiffness(contacts, p_ref, load);
        EXPECT_LT(ScaledRelativeDifference(Hs, testing::NumericalFrictionlessHessian(contacts, p_ref, L, load), L),
                  1e-6);
        const Matrix6d Hr = CalcRollingStiffness(contacts, p_ref, load);
        EXPECT_LT(ScaledRelativeDifference(Hr, testing::NumericalRollingHessian(contacts, p_ref, L, load), L), 1e-6);
        // The load's own term is not negligible in these grasps.
        load_term_seen = std::max(load_term_seen, ScaledRelativeDifference(CalcLoadStiffness(load, p_ref) + Hs, Hs, L));
      }
    }
  }
  EXPECT_GT(load_term_seen, 1e-2);
}

// The reference point is arbitrary: with the load the grasp is in equilibrium, so moving the
// reference point is a congruence of the whole Hessian (fingers and load).
TEST(ExternalLoadTest, ChangeOfReferencePointIsACongruenceWithTheLoad) {
  std::mt19937_64 rng(8);
  RandomGraspOptions o;
  o.contacts = 4;
  const auto [contacts, load] = RandomLoadedGrasp(rng, o);
  const Vector3d a = 0.02 * Vector3d::Random(), b = 0.03 * Vector3d::Random();
  for (bool rolling : {false, true}) {
    const Matrix6d Ha = rolling ? CalcRollingStiffness(contacts, a, load) : CalcFrictionlessStiffness(contacts, a, load);
    const Matrix6d Hb = rolling ? CalcRollingStiffness(contacts, b, load) : CalcFrictionlessStiffness(contacts, b, load);
    EXPECT_LT((ShiftReferencePoint(Ha, b - a) - Hb).cwiseAbs().maxCoeff(), 1e-10 * Hb.cwiseAbs().maxCoeff());
  }
}

TEST(ExternalLoadTest, SplitCarriesTheLoadAndLeavesABalancedGrip) {
  std::mt19937_64 rng(12);
  RandomGraspOptions o;
  o.contacts = 4;
  const auto [contacts, load] = RandomLoadedGrasp(rng, o);
  const Vector3d p_ref = 0.01 * Vector3d::Random();
  for (bool normal_only : {true, false}) {
    const ForceSplit split = SplitContactForces(contacts, load, p_ref, normal_only);
    Vector6d load_sum = LoadWrench(load, p_ref), grip_sum = Vector6d::Zero();
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const Vector3d c = contacts[i].p_OC - p_ref;
      load_sum.head<3>() += split.load_share[i];
      load_sum.tail<3>() += c.cross(split.load_share[i]);
      grip_sum.head<3>() += split.internal[i];
      grip_sum.tail<3>() += c.cross(split.internal[i]);
      if (normal_only) {
        EXPECT_LT(split.load_share[i].cross(contacts[i].nhat_C).norm(), 1e-12 * split.load_share[i].norm() + 1e-15);
      }
    }
    EXPECT_LT(load_sum.norm(), 1e-10 * load.force.norm());
    EXPECT_LT(grip_sum.norm(), 1e-10 * load.force.norm());
  }
}

// With a load the grip-force scan scales the internal share only: H(1) is the Hessian at the
// given forces, dH/ds matches a finite difference, and at s = 0 only the load share presses.
// Normal forces at n ≤ 6 generic contacts that carry a load have no internal share left (the
// 6 × n map of normal wrenches has no null space): the frictionless H(s) is flat.
TEST(ExternalLoadTest, ForceScaleWithALoadScalesTheGripOnly) {
  std::mt19937_64 rng(41);
  RandomGraspOptions o;
  o.contacts = 4;
  o.surface = Surface::kConvex;
  o.coupling = Coupling::kJacobian;
  const auto [contacts, load] = RandomLoadedGrasp(rng, o);
  const Vector3d p_ref = Vector3d::Zero();
  for (bool rolling : {false, true}) {
    SCOPED_TRACE(rolling ? "rolling" : "frictionless");
    const ForceScaledStiffness H =
        rolling ? MakeRollingStiffness(contacts, p_ref, load) : MakeFrictionlessStiffness(contacts, p_ref, load);
    const Matrix6d at_one =
        rolling ? CalcRollingStiffness(contacts, p_ref, load) : CalcFrictionlessStiffness(contacts, p_ref, load);
    EXPECT_LT((H.At(1.0) - at_one).cwiseAbs().maxCoeff(), 1e-10 * at_one.cwiseAbs().maxCoeff());
    const ForceSplit split = SplitContactForces(contacts, load, p_ref, !rolling);
    double grip = 0;
    for (const Vector3d& f : split.internal) grip = std::max(grip, f.norm());
    if (!rolling) {
      EXPECT_LT(grip, 1e-9 * load.force.norm());
      EXPECT_LT((H.At(2.0) - at_one).cwiseAbs().maxCoeff(), 1e-9 * at_one.cwiseAbs().maxCoeff());
      continue;
    }
    EXPECT_GT(grip, 0.1);
    for (double s : {0.5, 1.0, 1.5}) {
      const double h = 1e-5 * s;
      const Matrix6d numeric = (H.At(s + h) - H.At(s - h)) / (2 * h);
      EXPECT_GT(numeric.cwiseAbs().maxCoeff(), 1e-3);
      EXPECT_LT((H.DerivativeAt(s) - numeric).cwiseAbs().maxCoeff(), 1e-6 * numeric.cwiseAbs().maxCoeff());
    }
    auto loaded_only = contacts;
    for (std::size_t i = 0; i < contacts.size(); ++i) loaded_only[i].f_C = split.load_share[i];
    const Matrix6d H0 = CalcRollingStiffness(loaded_only, p_ref, load);
    EXPECT_LT((H.At(0.0) - H0).cwiseAbs().maxCoeff(), 1e-10 * H0.cwiseAbs().maxCoeff());
  }
}

// A two-finger horizontal pinch of a weight W at the midpoint: each finger carries W/2 by
// friction against its grip g, so the grasp holds t W for t ≤ 2 μ g / W, and the grip needed
// for W is W / (2 μ).
/// Two fingers at x = ±4 cm pressing with `grip` N along x and each lifting `weight` / 2 N
/// along z: a pinch that carries a weight by friction.
std::vector<Contact> Pinch(double grip, double weight) {
  std::vector<Contact> contacts(2);
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    contacts[i].p_OC = Vector3d(0.04 * side, 0, 0);
    contacts[i].nhat_C = Vector3d(side, 0, 0);
    contacts[i].d1_C = Vector3d(0, 1, 0);
    contacts[i].kappa_f = 100;
    contacts[i].k_C = Vector3d(1000, 1000, 1000);
    contacts[i].f_C = Vector3d(-side * grip, 0, weight / 2);
  }
  return contacts;
}

TEST(ExternalLoadTest, LoadCapacityOfAPinchIsTheFrictionConeBound) {
  const double g = 8.0, W = 5.0, mu = 0.6;
  const std::vector<Contact> contacts = Pinch(g, W);
  ExternalLoad load;
  load.force = Vector3d(0, 0, -W);
  const LoadCapacity cap = CalcLoadCapacity(contacts, load, Vector3d::Zero(), mu, false);
  EXPECT_NEAR(cap.max_load_factor, 2 * mu * g / W, 1e-9);
  EXPECT_NEAR(cap.grip_force_needed, W / (2 * mu), 1e-9);
  EXPECT_EQ(cap.min_load_factor, 0.0);
  // Without friction the pinch cannot carry a sideways weight at all.
  EXPECT_EQ(CalcLoadCapacity(contacts, load, Vector3d::Zero(), 0.0, false).max_load_factor, 0.0);
  // The analysis reports it, and the equilibrium includes the load.
  GraspAnalysisOptions options;
  options.load = load;
  options.friction = mu;
  const GraspAnalysis a = AnalyzeGrasp(contacts, Vector3d::Zero(), options);
  EXPECT_TRUE(a.in_equilibrium);
  ASSERT_TRUE(a.load_capacity_frictional);
  EXPECT_NEAR(a.load_capacity_frictional->max_load_factor, 2 * mu * g / W, 1e-9);
  EXPECT_FALSE(a.load_capacity_frictionless);  // the forces are not normal: H^s undefined
  EXPECT_FALSE(AnalyzeGrasp(contacts, Vector3d::Zero()).in_equilibrium);
}

// A weight hanging below a two-finger pinch axis makes the spin a pendulum: stiffness W d
// about the axis (d the depth of the centre of mass below it), which the fingers alone lack.
TEST(ExternalLoadTest, AHangingWeightStiffensTheSpinLikeAPendulum) {
  const double W = 4.0, depth = 0.03;
  const std::vector<Contact> contacts = Pinch(6.0, W);
  ExternalLoad load{Vector3d(0, 0, -W), Vector3d(0, 0, -depth)};
  const Matrix6d H = CalcRollingStiffness(contacts, Vector3d::Zero(), load);
  const Matrix6d H0 = CalcRollingStiffness(contacts, Vector3d::Zero());
  EXPECT_NEAR(H(3, 3) - H0(3, 3), W * depth, 1e-12);  // spin about x, the pinch axis
  load.point = Vector3d(0, 0, depth);  // above the axis: an inverted pendulum
  EXPECT_NEAR(CalcRollingStiffness(contacts, Vector3d::Zero(), load)(3, 3) - H0(3, 3), -W * depth, 1e-12);
}

}  // namespace
}  // namespace grasp::stability
