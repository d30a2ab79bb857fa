// End-to-end tests of PlanGrasps(): every returned grasp is re-checked here by brute
// force against the mesh, and the physics that analytic shapes fix is asserted.
#include "planner/grasp_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "geometry/mesh_loader.h"
#include "geometry/mesh_validation.h"
#include "geometry/surface_query.h"
#include "planner/contact_sites.h"
#include "planner/grasp_selection.h"
#include "stability/grasp_quality.h"
#include "stability/grasp_stiffness.h"
#include "stability/modal_analysis.h"
#include "tests/geometry/analytic_meshes.h"

namespace grasp::planner {
namespace {

using Eigen::Vector3d;
using geometry::TriangleMesh;
using ::testing::HasSubstr;

struct Nearest {
  double distance{1e300};
  Vector3d face_normal{Vector3d::Zero()};
};

/// The nearest face to p, over every face (no acceleration structure).
Nearest BruteForceNearest(const TriangleMesh& mesh, const Vector3d& p) {
  Nearest best;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const Vector3d a = mesh.Corner(f, 0), b = mesh.Corner(f, 1), c = mesh.Corner(f, 2);
    const double d = (geometry::ClosestPointOnTriangle(p, a, b, c) - p).norm();
    if (d < best.distance) {
      best.distance = d;
      best.face_normal = (b - a).cross(c - a).normalized();
    }
  }
  return best;
}

/// Re-checks a plan's grasps against the (oriented) mesh by brute force.
/// @param max_normal_angle_deg  reported normal against the nearest face's normal.
void CheckGraspsIndependently(const TriangleMesh& input, const HandModel& hand, const GraspPlanRequest& request,
                              const GraspPlanResult& result, const std::vector<PlannedGrasp>& grasps,
                              double max_normal_angle_deg, bool frictional) {
  TriangleMesh mesh = input;
  geometry::OrientAndValidate(&mesh);
  const double r = hand.tip_radius;
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    SCOPED_TRACE("grasp " + std::to_string(g));
    const PlannedGrasp& grasp = grasps[g];
    ASSERT_EQ(static_cast<int>(grasp.contacts.size()), hand.fingers);
    // Sorted, best first within each selection pool (internal::kSelectionPool).
    if (g > 0 && grasp.selection_block != grasps[g - 1].selection_block) {
      EXPECT_GT(grasp.selection_block, grasps[g - 1].selection_block);
      previous = std::numeric_limits<double>::infinity();
    }
    EXPECT_LE(grasp.ranking_value, previous);
    previous = grasp.ranking_value;
    Vector3d force = Vector3d::Zero(), moment = Vector3d::Zero();
    double normal_sum = 0;
    for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
      SCOPED_TRACE("contact " + std::to_string(i));
      const stability::Contact& c = grasp.contacts[i];
      // On the mesh, with a normal that agrees with the surface there.
      const Nearest nearest = BruteForceNearest(mesh, c.p_OC);
      EXPECT_LT(nearest.distance, 1e-9);
      EXPECT_NEAR(c.nhat_C.norm(), 1.0, 1e-12);
      EXPECT_GT(c.nhat_C.dot(nearest.face_normal), std::cos(max_normal_angle_deg * M_PI / 180));
      // Frictionless: the finger presses along the normal; frictional: inside the cone.
      const double fn = -c.f_C.dot(c.nhat_C);
      EXPECT_GT(fn, 0);
      if (frictional) {
        EXPECT_LE(c.f_C.cross(c.nhat_C).norm(), *hand.friction * fn * (1 + 1e-12));
      } else {
        EXPECT_LT(c.f_C.cross(c.nhat_C).norm(), 1e-12 * c.f_C.norm());
      }
      // Every finger presses with at least its share of the grip force, as a normal force.
      EXPECT_GE(fn, request.min_force_share * hand.grip_force * (1 - 1e-12));
      // The approach points into the object (MoveIt's convention), within the link cone.
      EXPECT_NEAR(grasp.approach[i].norm(), 1.0, 1e-12);
      EXPECT_LT(grasp.approach[i].dot(c.nhat_C), -std::cos(kLinkConeDeg * M_PI / 180) + 1e-9);
      normal_sum += fn;
      force += c.f_C;
      moment += (c.p_OC - result.reference_point).cross(c.f_C);
      // The fingertip sphere does not cut into the object beyond the tolerance.
      const Vector3d centre = c.p_OC + r * c.nhat_C;
      EXPECT_NEAR((centre - grasp.fingertip_centers[i]).norm(), 0, 1e-12);
      EXPECT_GE(BruteForceNearest(mesh, centre).distance, r - request.penetration_tolerance - 1e-12);
      // The link keeps its radius from the object, and from the table, along its axis.
      for (int k = 0; k <= 10; ++k) {
        const Vector3d q = centre - (hand.link_length * k / 10.0) * grasp.approach[i];  // the link: out of the object
        EXPECT_GE(BruteForceNearest(mesh, q).distance, hand.finger_link_radius() - 1e-12) << "link point " << k;
        if (hand.table) {
          EXPECT_GE(hand.table->nhat.dot(q) - hand.table->offset, hand.finger_link_radius() - 1e-12) << "link point " << k;
        }
      }
      if (hand.table) {
        EXPECT_GE(hand.table->nhat.dot(centre) - hand.table->offset, r - 1e-12);
      }
      // Fingers apart, within the span.
      for (std::size_t j = 0; j < i; ++j) {
        const double d = (grasp.fingertip_centers[i] - grasp.fingertip_centers[j]).norm();
        EXPECT_GE(d, hand.min_tip_spacing());
        EXPECT_LE(d, hand.max_span);
      }
    }
    // Distinct: for every other grasp some contact is at least min_separation from its
    // match, under every matching (brute force over the permutations).
    const double separation = request.min_separation ? *request.min_separation : hand.tip_radius;
    for (std::size_t h = 0; h < g; ++h) {
      std::vector<int> match(grasp.contacts.size());
      std::iota(match.begin(), match.end(), 0);
      do {
        double worst = 0;
        for (std::size_t i = 0; i < match.size(); ++i)
          worst = std::max(worst, (grasp.contacts[i].p_OC - grasps[h].contacts[match[i]].p_OC).norm());
        EXPECT_GE(worst, separation) << "grasp " << g << " duplicates grasp " << h;
      } while (std::next_permutation(match.begin(), match.end()));
    }
    // Static equilibrium (A2) at the grip force.
    EXPECT_NEAR(normal_sum / hand.fingers, hand.grip_force, 1e-9 * hand.grip_force);
    EXPECT_LT(force.norm(), 1e-9 * normal_sum);
    EXPECT_LT(moment.norm(), 1e-9 * normal_sum * result.characteristic_length);
    EXPECT_TRUE(grasp.analysis.in_equilibrium);
    EXPECT_EQ(grasp.ranking_value,
              frictional ? grasp.analysis.frictional.ranking_value : grasp.analysis.frictionless.ranking_value);
  }
}

void CheckPlanIndependently(const TriangleMesh& input, const HandModel& hand, const GraspPlanRequest& request,
                            const GraspPlanResult& result, double max_normal_angle_deg) {
  CheckGraspsIndependently(input, hand, request, result, result.grasps, max_normal_angle_deg, false);
  // Every rejection is one that tables with a column per reason (grasp-bench) list.
  const std::vector<std::string>& reasons = grasp::planner::CandidateRejectionReasons();
  for (const auto* list : {&result.stats.candidates_rejected, &result.stats.frictional_candidates_rejected})
    for (const auto& [reason, count] : *list)
      EXPECT_NE(std::find(reasons.begin(), reasons.end(), reason), reasons.end()) << reason;
  if (hand.friction) CheckGraspsIndependently(input, hand, request, result, result.frictional_grasps, max_normal_angle_deg, true);
  // The recommended order holds stable grasps only: frictionless-stable ones first, by H^s,
  // then (with friction) those stable with friction, by H^r; success exactly when it is
  // not empty.
  EXPECT_EQ(result.is_success(), !result.recommended.empty());
  bool frictionless_tier = true;
  double previous = std::numeric_limits<double>::infinity();
  for (const GraspReference& r : result.recommended) {
    const stability::GraspAnalysis& a = result.at(r).analysis;
    const stability::Verdict v = a.verdict_excluding_spin ? *a.verdict_excluding_spin : a.verdict;
    ASSERT_NE(v, stability::Verdict::kUnstable);
    if (v == stability::Verdict::kStableWithFriction && frictionless_tier) {
      frictionless_tier = false;
      previous = std::numeric_limits<double>::infinity();
    }
    EXPECT_EQ(v == stability::Verdict::kStableWithOrWithoutFriction, frictionless_tier);
    const double value = frictionless_tier ? a.frictionless.ranking_value : a.frictional.ranking_value;
    if (frictionless_tier) {
      // The frictionless tier keeps the list's order (best first within each pool).
      EXPECT_TRUE(r.list == GraspList::kFrictionless);
    } else {
      EXPECT_LE(value, previous);  // the frictional tier is sorted by H^r
      previous = value;
    }
  }
}

TriangleMesh Scaled(TriangleMesh mesh, const Vector3d& axes) {
  for (Eigen::Index v = 0; v < mesh.num_vertices(); ++v) {
    const Vector3d x = mesh.V.row(v).transpose();
    mesh.V.row(v) = axes.cwiseProduct(x).transpose();
  }
  return mesh;
}

/// An ellipsoid with semi-axes 50, 35 and 30 mm (convex everywhere).
TriangleMesh Ellipsoid(int n = 24) {
  return Scaled(geometry::testing::MakeCubeSphere(n), Vector3d(0.05, 0.035, 0.03));
}

/// Plans with the default request but `top_k`, expects `status` with grasps (success: a
/// stable one first; no_stable_grasp: grasps, none stable), and re-checks every grasp
/// independently (normals within 6° of the faces').
GraspPlanResult PlanAndCheck(const TriangleMesh& mesh, const HandModel& hand, int top_k,
                             GraspPlanStatus status = GraspPlanStatus::kSuccess) {
  GraspPlanRequest request;
  request.top_k = top_k;
  GraspPlanResult result = PlanGrasps(mesh, hand, request);
  EXPECT_EQ(result.status, status) << ToString(result.status) << ": " << result.message;
  EXPECT_FALSE(result.grasps.empty() && result.frictional_grasps.empty());
  EXPECT_EQ(result.is_success(), !result.recommended.empty());
  CheckPlanIndependently(mesh, hand, request, result, 6.0);
  return result;
}

TEST(GraspPlannerTest, SphereGraspsHaveThreeFreeRotations) {
  // A sphere's surface is unchanged by any rotation about its centre, so the frictionless
  // stiffness has three zero rotational modes there, whatever the contacts.
  const TriangleMesh sphere = Scaled(geometry::testing::MakeCubeSphere(24), Vector3d::Constant(0.04));
  const GraspPlanResult result = PlanAndCheck(sphere, HandModel{}, 8, GraspPlanStatus::kNoStableGrasp);
  ASSERT_EQ(result.grasps.size(), 8u);
  for (const PlannedGrasp& g : result.grasps) {
    const stability::Vector6d lambda = g.analysis.frictionless.modes.scaled_eigenvalues;
    const double largest = lambda.cwiseAbs().maxCoeff();
    // Three near zero (the fitted curvature and the turned normals are within ~1% of the
    // sphere's), three translations far from it.
    int near_zero = 0;
    for (int k = 0; k < 6; ++k) near_zero += std::abs(lambda[k]) < 0.02 * largest ? 1 : 0;
    EXPECT_EQ(near_zero, 3) << lambda.transpose();
    EXPECT_NE(g.analysis.verdict, stability::Verdict::kStableWithOrWithoutFriction);
  }
}

TEST(GraspPlannerTest, ThreeFingersOnAConvexEllipsoidNeedFriction) {
  // Three convex fingertips on a convex object: the frictionless grasp is unstable (the
  // contacts' normals are coplanar, and nothing resists tilting out of that plane) but
  // rolling with friction can hold it.
  const GraspPlanResult result = PlanAndCheck(Ellipsoid(), HandModel{}, 20, GraspPlanStatus::kNoStableGrasp);
  ASSERT_FALSE(result.grasps.empty());
  int with_friction = 0;
  for (const PlannedGrasp& g : result.grasps) {
    EXPECT_NE(g.analysis.verdict, stability::Verdict::kStableWithOrWithoutFriction);
    with_friction += g.analysis.verdict == stability::Verdict::kStableWithFriction ? 1 : 0;
  }
  EXPECT_GT(with_friction, 0);
}

TEST(GraspPlannerTest, WithFrictionAlsoFindsGraspsInsideTheFrictionCones) {
  // The same convex ellipsoid with μ = 0.5: contacts keep the surface's own normals and
  // the forces tilt inside the cones; rolling with friction holds them, and three
  // frictional fingers around an ellipsoid are in force closure (ε > 0).
  HandModel hand;
  hand.friction = 0.5;
  const GraspPlanResult result = PlanAndCheck(Ellipsoid(), hand, 10);
  ASSERT_EQ(result.frictional_grasps.size(), 10u);
  for (const PlannedGrasp& g : result.frictional_grasps) {
    EXPECT_EQ(g.analysis.verdict, stability::Verdict::kStableWithFriction);
    EXPECT_FALSE(g.analysis.frictionless.defined);  // tangential forces
    ASSERT_TRUE(g.ferrari_canny.has_value());
    EXPECT_GT(*g.ferrari_canny, 0);
    EXPECT_EQ(*g.ferrari_canny,
              stability::CalcFerrariCanny(g.contacts, result.reference_point, 0.5, result.characteristic_length).epsilon);
  }
  for (const PlannedGrasp& g : result.grasps) EXPECT_TRUE(g.ferrari_canny.has_value());
}

// With the object's weight (issue 13): the forces of every reported grasp carry it exactly,
// the frictional ones inside their cones, and the ranking value includes the load's term.
TEST(GraspPlannerTest, WithAMassEveryGraspCarriesItsWeight) {
  const TriangleMesh mesh = Ellipsoid();
  HandModel hand;
  hand.friction = 0.5;
  GraspPlanRequest request;
  request.top_k = 5;
  request.density = 1000;
  const GraspPlanResult result = PlanGrasps(mesh, hand, request);
  ASSERT_TRUE(result.load.has_value()) << result.message;
  geometry::TriangleMesh oriented = mesh;
  const geometry::MeshReport report = geometry::OrientAndValidate(&oriented);
  ASSERT_TRUE(report.mass.has_value());
  EXPECT_NEAR(result.mass, 1000 * report.mass->volume, 1e-12);
  EXPECT_TRUE(result.load->force.isApprox(result.mass * Vector3d(0, 0, -9.81), 1e-12));
  EXPECT_TRUE(result.load->point.isApprox(result.reference_point, 1e-12));
  ASSERT_FALSE(result.frictional_grasps.empty());
  for (const auto* list : {&result.grasps, &result.frictional_grasps}) {
    const bool frictional = list == &result.frictional_grasps;
    for (const PlannedGrasp& g : *list) {
      Vector3d force = result.load->force, moment = (result.load->point - result.reference_point).cross(result.load->force);
      double size = result.load->force.norm();
      for (const stability::Contact& c : g.contacts) {
        force += c.f_C;
        moment += (c.p_OC - result.reference_point).cross(c.f_C);
        size += c.f_C.norm();
        if (frictional) {
          EXPECT_LE(stability::TangentialForce(c), 0.5 * stability::NormalForce(c) * (1 + 1e-9));
        }
      }
      EXPECT_LT(force.norm(), 1e-9 * size);
      EXPECT_LT(moment.norm(), 1e-9 * size * result.characteristic_length);
      EXPECT_TRUE(g.analysis.in_equilibrium);
      const auto& capacity = frictional ? g.analysis.load_capacity_frictional : g.analysis.load_capacity_frictionless;
      ASSERT_TRUE(capacity.has_value());
      EXPECT_GE(capacity->max_load_factor, 1 - 1e-9);
      if (frictional) {
        const auto spin = stability::FindSpinMode(g.contacts, result.reference_point, result.characteristic_length);
        const double expected = stability::CalcRankingValue(
            stability::CalcRollingStiffness(g.contacts, result.reference_point, result.load), result.characteristic_length,
            spin).value;
        EXPECT_NEAR(g.ranking_value, expected, 1e-9 * std::abs(expected));
      }
    }
  }
  // Ten times the grip force in weight: most sets of three fingers cannot carry 50 N inside
  // μ = 0.5 (a finger below the centre of mass can, pressing harder), and the candidates say why.
  request.density.reset();
  request.mass = 5.1;
  request.top_k = 1;
  const GraspPlanResult heavy = PlanGrasps(mesh, hand, request);
  for (const PlannedGrasp& g : heavy.frictional_grasps) EXPECT_TRUE(g.analysis.in_equilibrium);
  long outside = 0;
  for (const auto& [reason, count] : heavy.stats.frictional_candidates_rejected)
    if (reason == "load_outside_friction_cones" || reason == "load_needs_pull") outside += count;
  EXPECT_GT(outside, 0);
  // Gravity along another axis turns the load.
  request.mass = 0.1;
  request.gravity = Vector3d(9.81, 0, 0);
  EXPECT_TRUE(PlanGrasps(mesh, hand, request).load->force.isApprox(Vector3d(0.981, 0, 0), 1e-12));
}

TEST(GraspPlannerTest, BadLoadRequestsNameTheField) {
  GraspPlanRequest r;
  r.mass = 1;
  r.density = 1000;
  EXPECT_THAT([&] { ValidateRequest(r); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("at most one")));
  r.density.reset();
  r.mass = -1;
  EXPECT_THAT([&] { ValidateRequest(r); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.mass = -1")));
  r.mass = 1;
  r.gravity = Vector3d::Zero();
  EXPECT_THAT([&] { ValidateRequest(r); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.gravity")));
}

TEST(GraspPlannerTest, FindsFrictionlessStableGraspsInsideATorus) {
  // The hole of a torus is concave around the axis: fingertips pressing outward on its
  // wall are held by the surface's own curvature, without friction.
  HandModel hand;
  hand.link_length = 0;  // tips only: links along the normals would cross the hole
  const GraspPlanResult result = PlanAndCheck(geometry::testing::MakeTorus(0.05, 0.025, 96, 48), hand, 10);
  ASSERT_FALSE(result.grasps.empty());
  const PlannedGrasp& best = result.grasps.front();
  EXPECT_EQ(best.analysis.verdict, stability::Verdict::kStableWithOrWithoutFriction);
  // It holds on the hole's wall, where the surface curves away from the finger around the
  // axis: at distance ρ = R + r cos v from it, that curvature is cos v / ρ (-40 /m at the
  // inner equator).
  int concave = 0;
  for (const stability::Contact& c : best.contacts) {
    if (c.kappa2 < 0) {
      ++concave;
      const double rho = std::hypot(c.p_OC.x(), c.p_OC.y());
      const double cos_v = (rho - 0.05) / 0.025;
      EXPECT_LT(rho, 0.05);
      EXPECT_NEAR(c.kappa2, cos_v / rho, 0.05 * std::abs(cos_v / rho) + 0.5);
    }
  }
  EXPECT_GE(concave, 1);
}

TEST(GraspPlannerTest, FindsFrictionlessStableGraspsInsideTheYcbBowl) {
  // The bowl's inside is concave: the best frictionless grasps press outward on it.
  const geometry::LoadedMesh bowl = geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/ycb_024_bowl.obj");
  const GraspPlanResult result = PlanGrasps(bowl.mesh, HandModel{}, GraspPlanRequest{});
  ASSERT_TRUE(result.is_success()) << result.message;
  ASSERT_FALSE(result.grasps.empty());
  const PlannedGrasp& best = result.grasps.front();
  EXPECT_EQ(best.analysis.verdict, stability::Verdict::kStableWithOrWithoutFriction);
  int concave = 0;
  for (const stability::Contact& c : best.contacts) concave += c.kappa2 < 0 ? 1 : 0;
  EXPECT_GE(concave, 1);
}

TEST(GraspPlannerTest, TwoFingerGraspsAreRankedWithoutTheSpin) {
  HandModel hand;
  hand.fingers = 2;
  const GraspPlanResult result = PlanAndCheck(Ellipsoid(), hand, 5, GraspPlanStatus::kNoStableGrasp);
  ASSERT_FALSE(result.grasps.empty());
  for (const PlannedGrasp& g : result.grasps) {
    EXPECT_EQ(g.family, CandidateFamily::kAntipodal);
    EXPECT_TRUE(g.analysis.spin_mode.has_value());
    EXPECT_TRUE(g.analysis.frictionless.modes.spin_mode_excluded);
  }
}

TEST(GraspPlannerTest, OutputDoesNotDependOnThreadsOrRun) {
  const TriangleMesh ellipsoid = Ellipsoid(20);
  HandModel hand;
  hand.fingers = 4;
  GraspPlanRequest request;
  request.top_k = 10;
  request.threads = 1;
  const GraspPlanResult one = PlanGrasps(ellipsoid, hand, request);
  request.threads = 2;
  const GraspPlanResult two = PlanGrasps(ellipsoid, hand, request);
  const GraspPlanResult again = PlanGrasps(ellipsoid, hand, request);
  ASSERT_TRUE(one.is_success()) << one.message;
  for (const GraspPlanResult* other : {&two, &again}) {
    ASSERT_EQ(one.grasps.size(), other->grasps.size());
    EXPECT_EQ(one.stats.candidates_ranked, other->stats.candidates_ranked);
    for (std::size_t g = 0; g < one.grasps.size(); ++g) {
      EXPECT_EQ(one.grasps[g].sites, other->grasps[g].sites);
      EXPECT_EQ(one.grasps[g].ranking_value, other->grasps[g].ranking_value);  // bitwise
      for (std::size_t i = 0; i < one.grasps[g].contacts.size(); ++i) {
        EXPECT_EQ(one.grasps[g].contacts[i].p_OC, other->grasps[g].contacts[i].p_OC);
        EXPECT_EQ(one.grasps[g].contacts[i].f_C, other->grasps[g].contacts[i].f_C);
      }
    }
  }
}

TEST(GraspPlannerTest, TakesVertexAndFaceArrays) {
  const TriangleMesh box = geometry::testing::MakeBox(Vector3d(0.03, 0.04, 0.05));
  // 8 vertices and 12 faces: the planner splits it flat so the curvature fits have vertices.
  HandModel hand;
  hand.fingers = 4;
  const GraspPlanResult result = PlanGrasps(box.V, box.F, hand);
  ASSERT_TRUE(result.is_success()) << result.message;
  CheckPlanIndependently(box, hand, {}, result, 3.0);
}

TEST(GraspPlannerTest, ReportsWhyNothingWasFound) {
  // A 3 mm bead: no two fingertips 25 mm apart can touch it.
  const TriangleMesh bead = Scaled(geometry::testing::MakeCubeSphere(8), Vector3d::Constant(0.003));
  const GraspPlanResult result = PlanGrasps(bead, HandModel{});
  EXPECT_EQ(result.status, GraspPlanStatus::kNoGrasp);
  EXPECT_THAT(result.message, HasSubstr("can hold a fingertip of radius 0.01 m"));
  EXPECT_TRUE(result.grasps.empty());
}

TEST(GraspPlannerTest, AnObjectWiderThanTheSpanHasNoGraspAndSaysSo) {
  // A 40 cm cube against a 25 cm span: every antipodal pair is 40 cm apart.
  const TriangleMesh crate = geometry::testing::MakeBox(Vector3d(0.2, 0.2, 0.2));
  const GraspPlanResult result = PlanGrasps(crate, HandModel{});
  EXPECT_EQ(result.status, GraspPlanStatus::kNoGrasp);
  EXPECT_THAT(result.message, HasSubstr("the object spans at least 0.4 m along each of its principal axes, more than the hand's span (0.25 m)"));
  HandModel wide;
  wide.max_span = 0.6;
  EXPECT_TRUE(PlanGrasps(crate, wide).is_success());
}

TEST(GraspPlannerTest, NoContactLiesInsideAnotherComponentOfASelfIntersectingMesh) {
  // Two 6 cm cubes overlapping by half, as one mesh that is not repaired: part of each
  // cube's surface lies inside the other. A fingertip there is clear of every face, but its
  // link, along the normal, leaves through the other cube's surface and is rejected.
  TriangleMesh a = geometry::testing::MakeBox(Vector3d::Constant(0.03));
  TriangleMesh b = a;
  const Vector3d shift(0.03, 0.02, 0.01);
  b.V.rowwise() += shift.transpose();
  TriangleMesh both;
  both.V.resize(a.V.rows() + b.V.rows(), 3);
  both.V << a.V, b.V;
  both.F.resize(a.F.rows() + b.F.rows(), 3);
  both.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  GraspPlanRequest request;
  request.top_k = 30;
  const GraspPlanResult result = PlanGrasps(both, HandModel{}, request);
  ASSERT_TRUE(result.is_success()) << result.message;
  auto inside = [](const Vector3d& p, const Vector3d& centre) {
    return ((p - centre).cwiseAbs().array() < 0.03 - 1e-4).all();
  };
  for (const PlannedGrasp& g : result.grasps)
    for (const auto& c : g.contacts) {
      EXPECT_FALSE(inside(c.p_OC, Vector3d::Zero())) << c.p_OC.transpose();
      EXPECT_FALSE(inside(c.p_OC, shift)) << c.p_OC.transpose();
    }
}

TEST(GraspPlannerTest, TimeLimitEndsTheRunWithItsStage) {
  const TriangleMesh box = geometry::testing::MakeBox(Vector3d(0.03, 0.04, 0.05));
  GraspPlanRequest request;
  request.time_limit = 1e-9;
  const GraspPlanResult result = PlanGrasps(box, HandModel{}, request);
  EXPECT_EQ(result.status, GraspPlanStatus::kTimeLimit);
  EXPECT_TRUE(result.stats.time_limit_reached);
  EXPECT_THAT(result.message, HasSubstr("time limit (1e-09 s) reached while preparing the mesh"));
  // A deadline already past (a caller's limit spent before planning) ends it the same way.
  request = GraspPlanRequest{};
  request.time_limit = 5;
  request.deadline = std::chrono::steady_clock::now();
  const GraspPlanResult late = PlanGrasps(box, HandModel{}, request);
  EXPECT_EQ(late.status, GraspPlanStatus::kTimeLimit);
  EXPECT_TRUE(late.stats.time_limit_reached);
  EXPECT_THAT(late.message, HasSubstr("time limit (5 s) reached"));
}

TEST(GraspPlannerTest, RejectsAnInvalidHandNamingTheField) {
  const TriangleMesh box = geometry::testing::MakeBox(Vector3d(0.03, 0.04, 0.05));
  HandModel hand;
  hand.fingers = 7;
  EXPECT_THAT([&] { PlanGrasps(box, hand); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("hand.fingers = 7")));
  hand = HandModel{};
  hand.link_radius = 0.02;
  EXPECT_THAT([&] { PlanGrasps(box, hand); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("hand.link_radius")));
  GraspPlanRequest request;
  request.top_k = 0;
  EXPECT_THAT([&] { PlanGrasps(box, HandModel{}, request); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("request.top_k = 0")));
}

TEST(GraspPlannerTest, FindsFiftyGraspsOnYcbMeshesForThreeAndFourFingers) {
  for (const char* name : {"ycb_006_mustard_bottle.obj", "ycb_003_cracker_box.obj", "ycb_025_mug.obj"}) {
    const geometry::LoadedMesh loaded = geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/" + name);
    for (int fingers : {3, 4}) {
      SCOPED_TRACE(std::string(name) + ", " + std::to_string(fingers) + " fingers");
      HandModel hand;
      hand.fingers = fingers;
      GraspPlanRequest request;
      request.top_k = 50;
      const GraspPlanResult result = PlanGrasps(loaded.mesh, hand, request);
      ASSERT_TRUE(result.is_success()) << result.message;
      EXPECT_EQ(result.grasps.size(), 50u);
      // Distinct contact sets.
      std::set<std::vector<int>> distinct;
      for (const PlannedGrasp& g : result.grasps) distinct.insert(g.sites);
      EXPECT_EQ(distinct.size(), result.grasps.size());
    }
  }
}

geometry::LoadedMesh LoadYcb(const char* name) {
  return geometry::LoadMesh(std::string(GRASP_SHARED_MESHES) + "/" + name);
}

/// The contact points of a list, for exact comparisons.
std::vector<std::vector<Vector3d>> Points(const std::vector<PlannedGrasp>& grasps) {
  std::vector<std::vector<Vector3d>> out;
  for (const PlannedGrasp& g : grasps) {
    out.emplace_back();
    for (const stability::Contact& c : g.contacts) out.back().push_back(c.p_OC);
  }
  return out;
}

TEST(GraspPlannerTest, TheFirstGraspsDoNotDependOnTopK) {
  // Issue 11: only the top k were placed exactly and re-sorted, so k changed the winner
  // (mustard, 3 fingers: 67.6 N/m first with k = 10, 63.1 with k = 1; cracker box with
  // friction 0.5: an unstable grasp, -17.5 N/m, was the only one for k = 1).
  struct Case {
    const char* mesh;
    std::optional<double> friction;
  };
  for (const Case& c : {Case{"ycb_006_mustard_bottle.obj", std::nullopt}, Case{"ycb_003_cracker_box.obj", 0.5}}) {
    SCOPED_TRACE(c.mesh);
    const ObjectModel object(LoadYcb(c.mesh).mesh);
    HandModel hand;
    hand.friction = c.friction;
    GraspPlanRequest request;
    request.top_k = 10;
    const GraspPlanResult ten = PlanGrasps(object, hand, request);
    ASSERT_EQ(ten.grasps.size(), 10u);
    for (int k : {1, 3}) {
      request.top_k = k;
      const GraspPlanResult few = PlanGrasps(object, hand, request);
      ASSERT_EQ(few.grasps.size(), static_cast<std::size_t>(k));
      const auto all = Points(ten.grasps), prefix = Points(few.grasps);
      EXPECT_TRUE(std::equal(prefix.begin(), prefix.end(), all.begin())) << "top " << k;
      EXPECT_EQ(few.grasps.front().ranking_value, ten.grasps.front().ranking_value);
    }
    EXPECT_GT(ten.grasps.front().ranking_value, 0);  // a stable grasp first
  }
}

TEST(GraspPlannerTest, ReportedGraspsAreDistinct) {
  // Issue 11: 6 of the mustard bottle's top 10 had every contact within 3 mm of #1's.
  const ObjectModel object(LoadYcb("ycb_006_mustard_bottle.obj").mesh);
  const HandModel hand;
  GraspPlanRequest request;
  const GraspPlanResult distinct = PlanGrasps(object, hand, request);
  CheckPlanIndependently(object.mesh(), hand, request, distinct, 10.0);  // checks the separation
  EXPECT_GT(std::count_if(distinct.stats.candidates_rejected.begin(), distinct.stats.candidates_rejected.end(),
                          [](const auto& r) { return r.first == "near_duplicate" && r.second > 0; }),
            0);
  // With the filter off, the near-duplicates come back: the filter is what separates them.
  request.min_separation = 0.0;
  const GraspPlanResult any = PlanGrasps(object, hand, request);
  double closest = 1e9;
  for (std::size_t i = 1; i < any.grasps.size(); ++i)
    closest = std::min(closest, internal::ContactSeparation(Points(any.grasps)[0], Points(any.grasps)[i]));
  EXPECT_LT(closest, 0.003);
  // A larger separation is kept too.
  request.min_separation = 0.03;
  const GraspPlanResult far = PlanGrasps(object, hand, request);
  CheckPlanIndependently(object.mesh(), hand, request, far, 10.0);
}

TEST(GraspPlannerTest, UnstableGraspsAreReportedButAreNotASuccess) {
  // Issue 11: with 2 frictionless fingers every mustard grasp is unstable, yet the status
  // was success (exit 0).
  const ObjectModel object(LoadYcb("ycb_006_mustard_bottle.obj").mesh);
  HandModel hand;
  hand.fingers = 2;
  const GraspPlanResult result = PlanGrasps(object, hand, GraspPlanRequest{});
  EXPECT_EQ(result.status, GraspPlanStatus::kNoStableGrasp);
  EXPECT_FALSE(result.grasps.empty());
  EXPECT_TRUE(result.recommended.empty());
  EXPECT_THAT(result.message, HasSubstr("no reported grasp is stable"));
  EXPECT_THAT(result.message, HasSubstr("two fingers"));
  // With friction the same hand has grasps stable with friction: they are recommended.
  hand.friction = 0.5;
  const GraspPlanResult with_friction = PlanGrasps(object, hand, GraspPlanRequest{});
  EXPECT_EQ(with_friction.status, GraspPlanStatus::kSuccess) << with_friction.message;
  ASSERT_FALSE(with_friction.recommended.empty());
  CheckPlanIndependently(object.mesh(), hand, GraspPlanRequest{}, with_friction, 6.0);
}

TEST(GraspPlannerTest, APreparedObjectServesSeveralHandsAndTables) {
  // One ObjectModel, several plans: each equals the plan that prepares the mesh itself.
  const TriangleMesh mesh = LoadYcb("ycb_025_mug.obj").mesh;
  const ObjectModel object(mesh);
  HandModel three, four, on_table;
  four.fingers = 4;
  on_table.table = TablePlane{Vector3d::UnitZ(), 0.005};
  for (const HandModel& hand : {three, four, on_table}) {
    SCOPED_TRACE(hand.fingers);
    const GraspPlanResult reused = PlanGrasps(object, hand, GraspPlanRequest{});
    const GraspPlanResult fresh = PlanGrasps(mesh, hand, GraspPlanRequest{});
    EXPECT_EQ(reused.status, fresh.status);
    EXPECT_EQ(Points(reused.grasps), Points(fresh.grasps));
    ASSERT_FALSE(reused.grasps.empty());
    EXPECT_EQ(reused.grasps.front().ranking_value, fresh.grasps.front().ranking_value);
    EXPECT_EQ(reused.stats.candidates_ranked, fresh.stats.candidates_ranked);
    // Only the plan that built the object reports a prepare stage.
    auto has_prepare = [](const GraspPlanResult& r) {
      return std::any_of(r.stats.seconds.begin(), r.stats.seconds.end(),
                         [](const auto& s) { return s.first == "prepare"; });
    };
    EXPECT_FALSE(has_prepare(reused));
    EXPECT_TRUE(has_prepare(fresh));
  }
}

TEST(GraspPlannerTest, ATableAboveOrThroughTheObjectIsNamed) {
  // Issue 11: a table above the object said only "0 of 959 contact sites can hold a
  // fingertip"; one cutting it dropped sites silently.
  const TriangleMesh box = geometry::testing::MakeBox(Vector3d(0.03, 0.04, 0.05));
  HandModel hand;
  hand.table = TablePlane{Vector3d::UnitZ(), 0.5};
  const GraspPlanResult above = PlanGrasps(box, hand, GraspPlanRequest{});
  EXPECT_EQ(above.status, GraspPlanStatus::kNoGrasp);
  EXPECT_THAT(above.message, HasSubstr("below the table (normal [0 0 1], offset 0.5 m)"));
  ASSERT_EQ(above.warnings.size(), 1u);
  EXPECT_THAT(above.warnings[0], HasSubstr("lies above the whole object"));
  hand.table = TablePlane{Vector3d::UnitZ(), 0.0};
  const GraspPlanResult cut = PlanGrasps(box, hand, GraspPlanRequest{});
  ASSERT_EQ(cut.warnings.size(), 1u);
  EXPECT_THAT(cut.warnings[0], HasSubstr("cuts the object"));
  // A table under the object (touching it) is no warning; its normal may be any direction.
  hand.table = TablePlane{Vector3d::UnitY(), -0.04};  // y up: the box's face y = -0.04 rests on it
  const GraspPlanResult under = PlanGrasps(box, hand, GraspPlanRequest{});
  EXPECT_TRUE(under.warnings.empty());
  EXPECT_FALSE(under.grasps.empty());
  for (const PlannedGrasp& g : under.grasps)
    for (const Vector3d& c : g.fingertip_centers) EXPECT_GE(c.y(), -0.04 + hand.tip_radius - 1e-9);
}

TEST(GraspPlannerTest, AnOpenMeshSaysItsReferencePointIsTheSurfaceCentroid) {
  const TriangleMesh tube = geometry::testing::MakeTube(0.03, 0.1, 48, 32);
  const GraspPlanResult result = PlanGrasps(tube, HandModel{}, GraspPlanRequest{});
  EXPECT_FALSE(result.mesh_report.centroid_is_volumetric);
  EXPECT_THAT(result.warnings, ::testing::Contains(HasSubstr("reference point is the centroid of its surface")));
}

TEST(GraspPlannerTest, LinksTiltWithinTheConeToReachUnderAnOverhang) {
  // A sphere of 40 mm held 5 mm above a table: on its lower half a fingertip fits down to
  // 44° below the equator, but a link along the normal would run into the table. Links
  // tilted up (within 45° of the normal) reach those contacts; every grasp is re-checked
  // against the mesh and the table along its own link.
  geometry::TriangleMesh sphere = geometry::testing::MakeCubeSphere(24);
  sphere.V *= 0.04;
  HandModel hand;
  hand.fingers = 4;
  hand.friction = 0.5;
  hand.table = TablePlane{Vector3d::UnitZ(), -0.045};
  GraspPlanRequest request;
  request.top_k = 20;
  const GraspPlanResult result = PlanGrasps(sphere, hand, request);
  ASSERT_FALSE(result.grasps.empty() && result.frictional_grasps.empty()) << result.message;
  CheckPlanIndependently(sphere, hand, request, result, 6.0);
  int tilted_below = 0;
  for (const auto* list : {&result.grasps, &result.frictional_grasps})
    for (const PlannedGrasp& g : *list)
      for (std::size_t i = 0; i < g.contacts.size(); ++i)
        if (g.contacts[i].p_OC.z() < -0.01 && g.approach[i].dot(g.contacts[i].nhat_C) > -0.99) ++tilted_below;
  EXPECT_GT(tilted_below, 0);
}

}  // namespace
}  // namespace grasp::planner
