// Trials of grasps in Bullet (stability/grasp_trial.h): mass properties against closed forms,
// a grasp the model calls frictionless-stable that the engine holds, a two-finger grasp free
// about its spin axis that the engine lets turn, determinism, and bad input.
#include "stability/grasp_trial.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "geometry/mesh_validation.h"
#include "stability/grasp_stiffness.h"
#include "stability/modal_analysis.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

/// A closed ellipsoidal shell: outer semi-axes `outer`, a cavity of semi-axes `inner` (m),
/// both from a subdivided icosahedron, the cavity's faces turned to face into it.
TrialObject EllipsoidalShell(const Vector3d& outer, const Vector3d& inner, double mass) {
  const geometry::TriangleMesh unit = geometry::testing::MakeIcosphere(1.0, 4);
  const Eigen::Index nv = unit.V.rows(), nf = unit.F.rows();
  TrialObject o;
  o.mass = mass;
  o.mesh.V.resize(2 * nv, 3);
  o.mesh.F.resize(2 * nf, 3);
  o.mesh.V.topRows(nv) = unit.V * outer.asDiagonal();
  o.mesh.V.bottomRows(nv) = unit.V * inner.asDiagonal();
  o.mesh.F.topRows(nf) = unit.F;
  for (Eigen::Index f = 0; f < nf; ++f) o.mesh.F.row(nf + f) << unit.F(f, 0) + nv, unit.F(f, 2) + nv, unit.F(f, 1) + nv;
  return o;
}

/// A fingertip inside the cavity (semi-axes a) at the end of axis `axis` (0: x, 1: y) on side
/// `sign`, pressing outward with `force` N. The cavity wall's normal (outward of the
/// material) points to the centre; its curvatures there are concave: -a_axis / a_j².
Contact CavityContact(const Vector3d& a, int axis, double sign, double force) {
  Contact c;
  const Vector3d e = Vector3d::Unit(axis);
  c.p_OC = sign * a[axis] * e;
  c.nhat_C = -sign * e;
  const int j1 = axis == 0 ? 1 : 0, j2 = 2;  // the other in-plane axis, then z
  c.d1_C = Vector3d::Unit(j1);
  // d2 = n × d1 is ±z: the curvature along it is that of z.
  c.kappa1 = -a[axis] / (a[j1] * a[j1]);
  c.kappa2 = -a[axis] / (a[j2] * a[j2]);
  c.kappa_f = 1.0 / 0.010;
  c.k_C = Vector3d(1000, 1000, 1000);
  c.f_C = sign * force * e;  // outward: into the wall
  return c;
}

// The trial's body (centre, principal inertia) comes from geometry::CalcMassProperties():
// checked here against the closed forms of a box and of an ellipsoidal shell with a cavity.
TEST(GraspTrialTest, MassPropertiesOfABoxAndAnEllipsoidalShellAreTheClosedForms) {
  const Vector3d h(0.03, 0.02, 0.01);
  const geometry::TriangleMesh box = geometry::testing::MakeBox(h);
  const geometry::MassProperties b = geometry::CalcMassProperties(box);
  const double V = 8 * h.prod();
  EXPECT_NEAR(b.volume, V, 1e-12);
  EXPECT_LT(b.centroid.norm(), 1e-12);
  EXPECT_NEAR(b.inertia_per_density(0, 0), V / 3 * (h.y() * h.y() + h.z() * h.z()), 1e-15);
  EXPECT_NEAR(b.inertia_per_density(1, 1), V / 3 * (h.x() * h.x() + h.z() * h.z()), 1e-15);
  EXPECT_NEAR(b.inertia_per_density(2, 2), V / 3 * (h.x() * h.x() + h.y() * h.y()), 1e-15);
  EXPECT_NEAR(b.inertia_per_density(0, 1), 0, 1e-15);

  // A shell: the outer ellipsoid's volume and inertia less the cavity's (I_xx = V (b² + c²) / 5),
  // within the icosphere's faceting (level 4: about 0.3 % of the volume).
  const Vector3d A(0.06, 0.05, 0.04), a(0.05, 0.04, 0.03);
  const TrialObject shell = EllipsoidalShell(A, a, 1.0);
  const geometry::MassProperties s = geometry::CalcMassProperties(shell.mesh);
  auto ellipsoid_volume = [](const Vector3d& e) { return 4.0 / 3.0 * kPi * e.prod(); };
  const double Vs = ellipsoid_volume(A) - ellipsoid_volume(a);
  EXPECT_NEAR(s.volume, Vs, 0.01 * Vs);
  EXPECT_LT(s.centroid.norm(), 1e-6);
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double I = ellipsoid_volume(A) * (A[j] * A[j] + A[k] * A[k]) / 5 -
                     ellipsoid_volume(a) * (a[j] * a[j] + a[k] * a[k]) / 5;
    EXPECT_NEAR(s.inertia_per_density(i, i), I, 0.015 * I) << "axis " << i;
  }
}

// Four fingertips inside an ellipsoidal cavity (a > b > c), at the ends of its x and y axes,
// pressing outward: each sits in a valley of the wall, and a turn of the cavity about any
// axis pushes its wall in at some tip, so the model's H^s is positive definite. The engine
// holds it under gravity in all six directions and under random kicks and offsets.
TEST(GraspTrialTest, AFrictionlessStableGraspInACavityHolds) {
  const Vector3d a(0.05, 0.04, 0.03);
  const TrialObject shell = EllipsoidalShell(a + Vector3d::Constant(0.01), a, 0.05);
  const std::vector<Contact> contacts = {CavityContact(a, 0, 1, 5), CavityContact(a, 0, -1, 5),
                                         CavityContact(a, 1, 1, 5), CavityContact(a, 1, -1, 5)};
  // The model's verdict first: frictionless-stable.
  const Matrix6d H = CalcFrictionlessStiffness(contacts, Vector3d::Zero());
  const double L = CalcCharacteristicLength(contacts, Vector3d::Zero());
  ASSERT_TRUE(CalcRankingValue(H, L, std::nullopt).positive_definite);

  TrialOptions options;  // frictionless
  const GraspTrialResult r = RunGraspTrials(shell, contacts, options);
  ASSERT_EQ(r.trials.size(), 10u);
  EXPECT_EQ(r.successes, 10);
  for (const TrialOutcome& t : r.trials) {
    EXPECT_TRUE(t.success) << t.perturbation << ": " << t.max_translation * 1e3 << " mm, "
                           << t.max_rotation * 180 / kPi << " deg";
  }
  EXPECT_LT(r.settle_translation, 0.5e-3);  // the planned state is an equilibrium in the engine
}

// Two fingertips at the ends of the cavity's long axis: nothing resists a turn about that
// axis without friction (the spin mode), so a kick with any torque about it turns the object
// past 5° while its centre stays put; the model's H^s has the zero eigenvalue.
TEST(GraspTrialTest, ATwoFingerGraspTurnsFreelyAboutItsSpinAxis) {
  const Vector3d a(0.05, 0.04, 0.03);
  const TrialObject shell = EllipsoidalShell(a + Vector3d::Constant(0.01), a, 0.05);
  const std::vector<Contact> contacts = {CavityContact(a, 0, 1, 5), CavityContact(a, 0, -1, 5)};
  const Matrix6d H = CalcFrictionlessStiffness(contacts, Vector3d::Zero());
  const double L = CalcCharacteristicLength(contacts, Vector3d::Zero());
  ASSERT_FALSE(CalcRankingValue(H, L, std::nullopt).positive_definite);

  TrialOptions options;
  options.gravity_trials = false;
  options.random_trials = 4;
  const GraspTrialResult r = RunGraspTrials(shell, contacts, options);
  EXPECT_EQ(r.successes, 0);
  for (const TrialOutcome& t : r.trials) {
    EXPECT_FALSE(t.success) << t.perturbation;
    EXPECT_GT(t.max_rotation, options.max_rotation) << t.perturbation;     // it turned
    EXPECT_LT(t.max_translation, options.max_translation) << t.perturbation;  // about its axis
  }
}

TEST(GraspTrialTest, TrialsAreTheSameForTheSameSeedAndDifferForAnother) {
  const Vector3d a(0.05, 0.04, 0.03);
  const TrialObject shell = EllipsoidalShell(a + Vector3d::Constant(0.01), a, 0.05);
  const std::vector<Contact> contacts = {CavityContact(a, 0, 1, 5), CavityContact(a, 0, -1, 5),
                                         CavityContact(a, 1, 1, 5), CavityContact(a, 1, -1, 5)};
  TrialOptions options;
  options.gravity_trials = false;
  options.random_trials = 2;
  options.hold_time = 0.5;
  const GraspTrialResult first = RunGraspTrials(shell, contacts, options);
  const GraspTrialResult again = RunGraspTrials(shell, contacts, options);
  options.seed = 2;
  const GraspTrialResult other = RunGraspTrials(shell, contacts, options);
  ASSERT_EQ(first.trials.size(), 2u);
  for (std::size_t k = 0; k < first.trials.size(); ++k) {
    EXPECT_EQ(first.trials[k].max_translation, again.trials[k].max_translation);
    EXPECT_EQ(first.trials[k].max_rotation, again.trials[k].max_rotation);
    EXPECT_NE(first.trials[k].max_rotation, other.trials[k].max_rotation);
  }
}

// Placement error (TrialOptions::placement_sigma): four fingertips with friction at the
// centres of four side faces of a 60 mm cube hold under gravity in all six directions when
// placed as planned, and when each misses by σ = 0.5 mm (the four contacts resist torques
// about every axis, so a small offset only shifts the equilibrium); with σ = 30 mm, the
// cube's half-width, a tip lands beyond its face's edge in nearly every trial (each stays on
// with a chance of about 0.47, all four with 0.05) and the grasp no longer holds in most.
// The same seed gives the same trials; σ = 0 is the trial without the option.
TEST(GraspTrialTest, PlacementErrorMovesTheTipsAlongTheSurface) {
  const double h = 0.03, mass = 0.05;
  TrialObject cube;
  cube.mass = mass;
  cube.mesh = geometry::testing::MakeBox(Vector3d::Constant(h));
  std::vector<Contact> contacts;
  for (int k = 0; k < 4; ++k) {
    const Vector3d n = (k % 2 == 0 ? 1.0 : -1.0) * Vector3d::Unit(k / 2);  // ±x, ±y faces
    Contact c;
    c.p_OC = h * n;
    c.nhat_C = n;
    c.d1_C = Vector3d::UnitZ();
    c.kappa1 = c.kappa2 = 0;
    c.kappa_f = 1.0 / 0.010;
    c.k_C = Vector3d(1000, 1000, 1000);
    c.f_C = -5.0 * n;  // pressing in
    contacts.push_back(c);
  }
  TrialOptions options;
  options.mu = 0.5;
  options.random_trials = 0;
  const GraspTrialResult exact = RunGraspTrials(cube, contacts, options);
  ASSERT_EQ(exact.trials.size(), 6u);
  EXPECT_EQ(exact.successes, 6);
  EXPECT_LT(exact.settle_translation, 0.5e-3);

  options.placement_sigma = 0.0005;
  const GraspTrialResult small = RunGraspTrials(cube, contacts, options);
  EXPECT_EQ(small.successes, 6);
  // The offsets were applied: the settled pose is not the exact one's.
  EXPECT_NE(small.settle_translation, exact.settle_translation);
  EXPECT_LT(small.settle_translation, 3e-3);
  const GraspTrialResult again = RunGraspTrials(cube, contacts, options);
  for (std::size_t k = 0; k < small.trials.size(); ++k)
    EXPECT_EQ(small.trials[k].max_translation, again.trials[k].max_translation) << k;

  options.placement_sigma = h;
  const GraspTrialResult large = RunGraspTrials(cube, contacts, options);
  EXPECT_LE(large.successes, 2);

  options.placement_sigma = 0;
  const GraspTrialResult none = RunGraspTrials(cube, contacts, options);
  for (std::size_t k = 0; k < none.trials.size(); ++k)
    EXPECT_EQ(none.trials[k].max_translation, exact.trials[k].max_translation) << k;
}

TEST(GraspTrialTest, BadInputNamesTheField) {
  const Vector3d a(0.05, 0.04, 0.03);
  const TrialObject shell = EllipsoidalShell(a + Vector3d::Constant(0.01), a, 0.05);
  const std::vector<Contact> contacts = {CavityContact(a, 0, 1, 5), CavityContact(a, 0, -1, 5)};
  auto throws = [&](const TrialObject& o, const std::vector<Contact>& c, const TrialOptions& opt, const char* what) {
    EXPECT_THAT([&] { RunGraspTrials(o, c, opt); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(what)));
  };
  TrialOptions o;
  o.timestep = 0;
  throws(shell, contacts, o, "options.timestep = 0");
  o = {};
  o.mu = -1;
  throws(shell, contacts, o, "options.mu");
  o = {};
  o.placement_sigma = -0.001;
  throws(shell, contacts, o, "options.placement_sigma = -0.001");
  o = {};
  o.timestep = 0.01;  // the servo: 447 rad/s with the default 5 g tip (a tenth of 0.05 kg): unstable at this step
  throws(shell, contacts, o, "lower the timestep");
  TrialObject heavy = shell;
  heavy.mass = 0;
  throws(heavy, contacts, {}, "object.mass");
  TrialObject broken = shell;
  broken.mesh.F(0, 0) = static_cast<int>(broken.mesh.V.rows());
  throws(broken, contacts, {}, "object.mesh.F");
  TrialObject inward = shell;  // a negative volume is an error, not a silent mirror image
  inward.mesh.F.col(1).swap(inward.mesh.F.col(2));
  throws(inward, contacts, {}, "must be > 0");
  std::vector<Contact> soft = contacts;
  soft[1].k_C.y() = 0;
  throws(shell, soft, {}, "contacts[1].stiffness");
  std::vector<Contact> pulling = contacts;
  pulling[0].f_C = -pulling[0].f_C;
  throws(shell, pulling, {}, "contacts[0]");
}

}  // namespace
}  // namespace grasp::stability
