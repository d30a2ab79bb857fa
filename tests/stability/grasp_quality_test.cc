#include "stability/grasp_quality.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

namespace grasp::stability {
namespace {

using Eigen::Vector3d;

/// Contacts on a sphere of radius R at the given unit directions (outward normals).
std::vector<Contact> OnSphere(const std::vector<Vector3d>& directions, double R) {
  std::vector<Contact> contacts;
  for (const Vector3d& d : directions) {
    Contact c;
    c.nhat_C = d.normalized();
    c.p_OC = R * c.nhat_C;
    c.d1_C = c.nhat_C.unitOrthogonal();
    contacts.push_back(c);
  }
  return contacts;
}

/// An independent upper bound of ε: the smallest support value max_k u·w_k over many
/// random unit directions u (ε is the minimum over all of them).
double SampledSupportMinimum(const std::vector<Contact>& contacts, double mu, double L, int samples) {
  std::vector<Vector6d> w;
  for (const Contact& c : contacts) {
    const Vector3d d2 = c.nhat_C.cross(c.d1_C);
    for (int k = 0; k < kFrictionPyramidSides; ++k) {
      const double a = 2 * M_PI * k / kFrictionPyramidSides;
      const Vector3d f = -c.nhat_C + mu * (std::cos(a) * c.d1_C + std::sin(a) * d2);
      Vector6d v;
      v << f, c.p_OC.cross(f) / L;
      w.push_back(v);
    }
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  double best = 1e300;
  for (int s = 0; s < samples; ++s) {
    Vector6d u;
    for (int k = 0; k < 6; ++k) u[k] = normal(rng);
    u.normalize();
    double h = -1e300;
    for (const Vector6d& v : w) h = std::max(h, u.dot(v));
    best = std::min(best, h);
  }
  return best;
}

const std::vector<Vector3d> kTripod{{1, 0, 0}, {-0.5, 0.8660254037844386, 0}, {-0.5, -0.8660254037844386, 0}};

TEST(GraspQualityTest, TwoContactsCannotResistSpinAboutTheirLine) {
  const auto contacts = OnSphere({{1, 0, 0}, {-1, 0, 0}}, 0.04);
  EXPECT_FALSE(CalcFerrariCanny(contacts, Vector3d::Zero(), 0.5, 0.04).force_closure);
}

TEST(GraspQualityTest, FrictionlessContactsHaveNoForceClosureWithThree) {
  EXPECT_FALSE(CalcFerrariCanny(OnSphere(kTripod, 0.04), Vector3d::Zero(), 0.0, 0.04).force_closure);
}

TEST(GraspQualityTest, ATripodWithFrictionIsForceClosureAndAgreesWithSampledDirections) {
  const auto contacts = OnSphere(kTripod, 0.04);
  const FerrariCanny q = CalcFerrariCanny(contacts, Vector3d::Zero(), 0.5, 0.04);
  ASSERT_TRUE(q.force_closure);
  // No direction has a smaller support value than ε, and sampled directions come close.
  const double sampled = SampledSupportMinimum(contacts, 0.5, 0.04, 200000);
  EXPECT_LE(q.epsilon, sampled + 1e-12);
  EXPECT_GT(q.epsilon, 0.8 * sampled);
}

TEST(GraspQualityTest, MoreFrictionNeverLowersEpsilon) {
  const auto contacts = OnSphere({{1, 0.1, 0.2}, {-0.6, 0.8, -0.1}, {-0.4, -0.9, 0.1}, {0.1, 0.0, 1.0}}, 0.05);
  double previous = 0;
  for (double mu : {0.2, 0.4, 0.6, 0.8}) {
    const double e = CalcFerrariCanny(contacts, Vector3d::Zero(), mu, 0.05).epsilon;
    EXPECT_GE(e, previous - 1e-12) << "mu " << mu;
    previous = e;
  }
  EXPECT_GT(previous, 0);
}

TEST(GraspQualityTest, RejectsBadArguments) {
  const auto contacts = OnSphere(kTripod, 0.04);
  EXPECT_THROW(CalcFerrariCanny(contacts, Vector3d::Zero(), -0.1, 0.04), std::invalid_argument);
  EXPECT_THROW(CalcFerrariCanny(contacts, Vector3d::Zero(), 0.5, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace grasp::stability
