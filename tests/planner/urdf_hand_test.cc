// Real hands from URDF: loading, kinematics, and every reported grasp re-checked with a
// second, minimal URDF walk of the test's own (tinyxml2, not urdfdom; its own rpy and joint
// motion), brute-force table checks and FCL on the posed link meshes.

#include <fcl/fcl.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <tinyxml2.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "apps/file_io.h"
#include "apps/plan_json.h"
#include "geometry/clearance.h"
#include "geometry/mesh_loader.h"
#include "planner/articulated_hand.h"
#include "planner/grasp_planner.h"
#include "planner/contact_sites.h"
#include "planner/force_balance.h"
#include "planner/hand_posing.h"
#include "planner/hand_proposals.h"
#include "planner/object_model.h"
#include "tests/geometry/analytic_meshes.h"
#include "tests/planner/hand_recheck.h"

namespace grasp::planner {
namespace {

const char* const kHands[] = {"allegro_right", "barrett_bh282", "robotiq_3f", "franka_hand"};

std::string HandFile(const std::string& name) { return std::string(GRASP_SOURCE_DIR) + "/hands/" + name + "/hand.json"; }

HandModel LoadHand(const std::string& name) {
  return io::ParseHandJson(io::ReadTextFile(HandFile(name)), HandFile(name));
}

using test::UrdfWalk;

TEST(UrdfHandTest, BundledHandsLoadWithTheirJointsAndCouplings) {
  struct Expected {
    const char* name;
    int fingers, joints_moving, variables;
  };
  // Allegro 16 independent; Barrett 8 moving, 4 mimic; Robotiq 11, the scissor coupled;
  // Franka 2, one mimic.
  for (const Expected& e : {Expected{"allegro_right", 4, 16, 16}, Expected{"barrett_bh282", 3, 8, 4},
                            Expected{"robotiq_3f", 3, 11, 10}, Expected{"franka_hand", 2, 2, 1}}) {
    const HandModel hand = LoadHand(e.name);
    ASSERT_TRUE(hand.articulated) << e.name;
    const ArticulatedHand& a = *hand.articulated;
    EXPECT_EQ(hand.fingers, e.fingers) << e.name;
    int moving = 0;
    for (const HandJoint& j : a.joints) moving += j.moves() ? 1 : 0;
    EXPECT_EQ(moving, e.joints_moving) << e.name;
    EXPECT_EQ(a.num_variables(), e.variables) << e.name;
    EXPECT_FALSE(a.self_collision_pairs.empty()) << e.name;
    EXPECT_TRUE(a.WithinLimits(a.preshape)) << e.name << ": the preshape is clamped into the limits";
    EXPECT_GT(hand.max_span, 0.05) << e.name;
    EXPECT_LT(hand.max_span, 0.6) << e.name;
  }
}

TEST(UrdfHandTest, ForwardKinematicsAgreesWithAnIndependentWalk) {
  for (const char* name : kHands) {
    const HandModel hand = LoadHand(name);
    const ArticulatedHand& a = *hand.articulated;
    const UrdfWalk walk(a.urdf_path);
    std::uint64_t state = 12345;
    auto uniform = [&]() {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd x(a.num_variables());
      for (int k = 0; k < a.num_variables(); ++k)
        x[k] = a.variables[k].lower + (a.variables[k].upper - a.variables[k].lower) * uniform();
      const Eigen::VectorXd q = a.JointPositions(x);
      std::map<std::string, double> named;
      for (std::size_t j = 0; j < a.joints.size(); ++j) named[a.joints[j].name] = q[static_cast<Eigen::Index>(j)];
      // The URDF's mimic rule holds for every mimic joint.
      for (const UrdfWalk::Joint& j : walk.joints())
        if (!j.mimic.empty()) {
          EXPECT_NEAR(named[j.name], j.multiplier * named[j.mimic] + j.offset, 1e-12) << j.name;
        }
      std::vector<Eigen::Isometry3d> X;
      a.LinkPoses(x, &X);
      for (std::size_t l = 0; l < a.links.size(); ++l)
        EXPECT_LT((X[l].matrix() - walk.Pose(a.links[l].name, named).matrix()).cwiseAbs().maxCoeff(), 1e-12)
            << name << " link " << a.links[l].name;
    }
  }
}

TEST(UrdfHandTest, TheReachJacobianIsTheDerivativeOfItsResidual) {
  // Central differences of the residual, palm perturbed as the solver does (rotation about the
  // palm origin, then a translation), joints one variable at a time; contacts chosen where no
  // pad hinge switches within the step.
  for (const char* name : kHands) {
    const HandModel hand = LoadHand(name);
    const ArticulatedHand& a = *hand.articulated;
    std::vector<stability::Contact> contacts(a.fingers.size());
    std::vector<int> finger(a.fingers.size());
    std::vector<Eigen::Isometry3d> X;
    const Eigen::VectorXd x0 = a.preshape;
    a.LinkPoses(x0, &X);
    Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
    X_OB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    X_OB.translation() << 0.01, -0.02, 0.03;
    for (std::size_t i = 0; i < a.fingers.size(); ++i) {
      finger[i] = static_cast<int>(i);
      const Finger& f = a.fingers[i];
      // A contact near the tip (for a pad, beyond the edge of its usable part, so that the
      // hinge rows are active), with a normal turned from the tip's: residuals off zero.
      const Eigen::Vector3d offset = f.kind == TipKind::kPad
                                         ? Eigen::Vector3d((f.half_extent[0] + 0.003) * f.u_L + 0.001 * f.n_L)
                                         : Eigen::Vector3d(0.002, -0.001, 0.003);
      const Eigen::Vector3d p = X_OB * X[f.tip_link] * (f.p_LT + offset);
      const Eigen::Vector3d n = (X_OB.linear() * X[f.tip_link].linear() *
                                 (f.kind == TipKind::kPad ? Eigen::Vector3d(-f.n_L) : Eigen::Vector3d(f.n_L)) +
                                 Eigen::Vector3d(0.1, 0.05, -0.08))
                                    .normalized();
      contacts[i].p_OC = p;
      contacts[i].nhat_C = n;
    }
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    internal::ReachResidual(a, contacts, finger, X_OB, x0, &r, &J);
    EXPECT_GT(r.cwiseAbs().maxCoeff(), 1e-4) << name << ": the residuals are off zero";
    if (a.fingers[0].kind == TipKind::kPad) {
      EXPECT_NE(r[3], 0) << name << ": the pad hinge is active";
    } else {  // the normal points along the tip's +z: the contact lies outside the contact cone
      ASSERT_GT(a.fingers[0].cone_cos, -1) << name;
      EXPECT_GT(r[3], 0) << name << ": the cone's hinge is active";
    }
    const double h = 1e-6;
    for (int c = 0; c < J.cols(); ++c) {
      Eigen::Isometry3d Xp = X_OB, Xm = X_OB;
      Eigen::VectorXd xp = x0, xm = x0;
      if (c < 3) {
        Xp.linear() = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(c)) * X_OB.linear();
        Xm.linear() = Eigen::AngleAxisd(-h, Eigen::Vector3d::Unit(c)) * X_OB.linear();
      } else if (c < 6) {
        Xp.translation()[c - 3] += h;
        Xm.translation()[c - 3] -= h;
      } else {
        xp[c - 6] += h;
        xm[c - 6] -= h;
      }
      Eigen::VectorXd rp, rm;
      internal::ReachResidual(a, contacts, finger, Xp, xp, &rp, nullptr);
      internal::ReachResidual(a, contacts, finger, Xm, xm, &rm, nullptr);
      const Eigen::VectorXd numeric = (rp - rm) / (2 * h);
      EXPECT_LT((numeric - J.col(c)).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, numeric.cwiseAbs().maxCoeff()))
          << name << " column " << c << "\nnumeric " << numeric.transpose() << "\nclosed  " << J.col(c).transpose();
    }
  }
}

TEST(UrdfHandTest, AllegroIndexFlexionMovesTheTipAsDocumented) {
  // shared/hands/README.md: joint_1.0..3.0 = 0.8 moves link_3.0_tip from (0, 0.055, 0.133)
  // to (0.095, 0.046, 0.032).
  const UrdfWalk walk(std::string(GRASP_SOURCE_DIR) + "/hands/allegro_right/allegro_right.urdf");
  const Eigen::Vector3d straight = walk.Pose("link_3.0_tip", {}).translation();
  const Eigen::Vector3d flexed =
      walk.Pose("link_3.0_tip", {{"joint_1.0", 0.8}, {"joint_2.0", 0.8}, {"joint_3.0", 0.8}}).translation();
  EXPECT_LT((straight - Eigen::Vector3d(0, 0.055, 0.133)).norm(), 1.5e-3);
  EXPECT_LT((flexed - Eigen::Vector3d(0.095, 0.046, 0.032)).norm(), 1.5e-3);
}

// The fingertip stiffness from the joint servos (issue 13) against a finite-difference model
// of the finger: displace the fingertip by δ, let the finger's joints settle under their
// springs (and the links' own spring), and measure the restoring force; K = -dF/dδ. The model
// only uses forward kinematics (its Jacobian by differences), not the closed form's Jacobian.
TEST(UrdfHandTest, FingertipStiffnessIsTheRestoringForceOfTheSettledFinger) {
  std::mt19937_64 rng(13);
  for (const char* name : kHands) {
    SCOPED_TRACE(name);
    const HandModel model = LoadHand(name);
    const ArticulatedHand& hand = *model.articulated;
    ASSERT_EQ(hand.variable_stiffness.size(), hand.num_variables()) << "the bundled hand files give joint_stiffness";
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd x0(hand.num_variables());
      for (int k = 0; k < hand.num_variables(); ++k)
        x0[k] = std::uniform_real_distribution<double>(hand.variables[k].lower, hand.variables[k].upper)(rng);
      for (std::size_t f = 0; f < hand.fingers.size(); ++f) {
        const Finger& finger = hand.fingers[f];
        std::vector<int> free;  // the finger's independent variables
        for (int j : finger.joints)
          if (hand.joints[j].variable >= 0 &&
              std::find(free.begin(), free.end(), hand.joints[j].variable) == free.end())
            free.push_back(hand.joints[j].variable);
        auto tip = [&](const Eigen::VectorXd& x) {
          std::vector<Eigen::Isometry3d> X_BL;
          hand.LinkPoses(x, &X_BL);
          return Eigen::Vector3d(X_BL[finger.tip_link] * finger.p_LT);
        };
        const Eigen::Vector3d p0 = tip(x0);
        const double k_s = hand.structure_stiffness;
        // The settled finger for a fingertip held at p0 + δ: min ½ Σ k (x - x0)² + ½ k_s |p0 + δ - P(x)|².
        auto restoring_force = [&](const Eigen::Vector3d& delta) {
          Eigen::VectorXd x = x0;
          for (int iter = 0; iter < 100; ++iter) {
            Eigen::MatrixXd J(3, free.size());
            for (std::size_t c = 0; c < free.size(); ++c) {
              Eigen::VectorXd a = x, b = x;
              a[free[c]] += 1e-7;
              b[free[c]] -= 1e-7;
              J.col(c) = (tip(a) - tip(b)) / 2e-7;
            }
            const Eigen::Vector3d r = p0 + delta - tip(x);
            Eigen::VectorXd gradient(free.size());
            Eigen::MatrixXd H = k_s * J.transpose() * J;
            for (std::size_t c = 0; c < free.size(); ++c) {
              gradient[c] = hand.variable_stiffness[free[c]] * (x[free[c]] - x0[free[c]]) - k_s * J.col(c).dot(r);
              H(c, c) += hand.variable_stiffness[free[c]];
            }
            const Eigen::VectorXd step = H.ldlt().solve(-gradient);
            for (std::size_t c = 0; c < free.size(); ++c) x[free[c]] += step[c];
            if (step.norm() < 1e-14) break;
          }
          return Eigen::Vector3d(-k_s * (p0 + delta - tip(x)));  // the structure spring pulls the tip back
        };
        Eigen::Matrix3d K_fd;
        const double h = 1e-6;
        for (int a = 0; a < 3; ++a)
          K_fd.col(a) = -(restoring_force(h * Eigen::Vector3d::Unit(a)) - restoring_force(-h * Eigen::Vector3d::Unit(a))) / (2 * h);
        std::vector<Eigen::Isometry3d> X_BL0;
        hand.LinkPoses(x0, &X_BL0);
        const Eigen::Matrix3d K = hand.FingertipStiffness(static_cast<int>(f), X_BL0, p0);
        EXPECT_LT((K - K_fd).cwiseAbs().maxCoeff(), 1e-6 * K.cwiseAbs().maxCoeff())
            << finger.name << "\nclosed form\n" << K << "\nfinite differences\n" << K_fd;
        // The servos, not the links, set the stiffness where the finger can move.
        EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(K).eigenvalues()[0], 0.5 * k_s) << finger.name;
      }
    }
  }
}

TEST(UrdfHandTest, BadHandFilesNameTheField) {
  const std::string dir = std::string(GRASP_SOURCE_DIR) + "/hands/allegro_right/";
  auto parse = [&](const std::string& text) { return io::ParseHandJson(text, dir + "bad.json"); };
  auto message = [&](const std::string& text) {
    try {
      parse(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string finger =
      R"({"tip_link": "link_3.0_tip", "sphere": {"center": [0,0,0], "radius": 0.012}, "joints": ["joint_0.0","joint_1.0","joint_2.0","joint_3.0"]})";
  const std::string thumb =
      R"({"tip_link": "link_15.0_tip", "sphere": {"center": [0,0,0], "radius": 0.012}, "joints": ["joint_12.0","joint_13.0","joint_14.0","joint_15.0"]})";
  auto hand = [&](const std::string& urdf, const std::string& palm, const std::string& fingers) {
    return R"({"urdf": ")" + urdf + R"(", "palm_link": ")" + palm + R"(", "approach_axis": [1,0,0], "fingers": [)" +
           fingers + "]}";
  };
  EXPECT_NO_THROW(parse(hand("allegro_right.urdf", "palm_link", finger + "," + thumb)));
  EXPECT_NE(message(hand("missing.urdf", "palm_link", finger + "," + thumb)).find("missing.urdf"), std::string::npos);
  EXPECT_NE(message(hand("allegro_right.urdf", "hand", finger + "," + thumb)).find("palm_link = 'hand'"), std::string::npos);
  std::string wrong_joints = thumb;
  wrong_joints.replace(wrong_joints.find("joint_15.0"), 10, "joint_3.0");
  EXPECT_NE(message(hand("allegro_right.urdf", "palm_link", finger + "," + wrong_joints)).find("fingers[1].joints"),
            std::string::npos);
  EXPECT_NE(message(hand("allegro_right.urdf", "palm_link", finger)).find("2 to 5 fingers"), std::string::npos);
  EXPECT_NE(message(R"({"urdf": "allegro_right.urdf", "palm_link": "palm_link"})").find("approach_axis"),
            std::string::npos);
  auto with = [&](const std::string& extra) {
    std::string text = hand("allegro_right.urdf", "palm_link", finger + "," + thumb);
    return text.substr(0, text.size() - 1) + ", " + extra + "}";
  };
  EXPECT_NO_THROW(parse(with(R"("joint_stiffness": 2.0, "structure_stiffness": 5e4)")));
  EXPECT_NE(message(with(R"("joint_stiffness": {"joint_0.0": 2})")).find("no value for joint 'joint_1.0'"),
            std::string::npos);
  EXPECT_NE(message(with(R"("joint_stiffness": -1)")).find("must be > 0"), std::string::npos);
  EXPECT_NE(message(with(R"("joint_stiffness": {"joint_99": 1})")).find("joint_99"), std::string::npos);
  EXPECT_NE(message(with(R"("joint_stiffness": 2, "structure_stiffness": 0)")).find("structure_stiffness"),
            std::string::npos);
}

/// The test's own FCL model of a mesh whose vertices are moved by X.
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> FclMesh(const geometry::TriangleMesh& mesh, const Eigen::Isometry3d& X) {
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i) v.push_back(X * Eigen::Vector3d(mesh.V.row(i)));
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) t.emplace_back(mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel();
  bvh->addSubModel(v, t);
  bvh->endModel();
  return bvh;
}

/// How deep any point of a posed hand may be inside the object, and how far a contact may lie
/// off its finger's collision surface, in the independent re-check (m; the planner's own
/// bound is kOnSurfaceTolerance, 0.5 mm).
constexpr double kRecheckTolerance = 1e-3;

/// Every reported grasp of a hand plan, re-checked independently.
void CheckGrasps(const std::string& name, const HandModel& hand, const GraspPlanResult& result,
                 const geometry::TriangleMesh& mesh) {
  const ArticulatedHand& a = *hand.articulated;
  const UrdfWalk walk(a.urdf_path);
  // FCL model of the object, for the posed link meshes.
  const fcl::CollisionObjectd object(FclMesh(mesh, Eigen::Isometry3d::Identity()), fcl::Transform3d::Identity());
  // Points where a posed link touches the object.
  auto touches = [&](const geometry::TriangleMesh& body, const Eigen::Isometry3d& X_OS) {
    const fcl::CollisionObjectd link(FclMesh(body, X_OS), fcl::Transform3d::Identity());
    fcl::CollisionRequestd request(64, true);
    fcl::CollisionResultd out;
    fcl::collide(&link, &object, request, out);
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < out.numContacts(); ++i) points.push_back(out.getContact(i).pos);
    return points;
  };
  auto pose_of = [&](const nlohmann::json& p) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) X.linear()(r, c) = p["rotation"][3 * r + c].get<double>();
      X.translation()[r] = p["translation"][r].get<double>();
    }
    return X;
  };
  const nlohmann::json plan = io::PlanToJson(result, {"mesh", 1.0, mesh.num_faces(), {}}, hand, {});
  // What the writer writes, every reader of a plan reads (the validation they all call).
  try {
    io::ValidatePlanJson(plan, name);
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "the plan as written is refused by its reader: " << e.what();
  }
  const test::SampledHand samples(a, 0.0005);
  const test::SignedDistance signed_distance(mesh);
  int checked = 0;
  for (const char* list : {"grasps", "frictional_grasps"}) {
    for (const nlohmann::json& g : plan[list]) {
      ++checked;
      const std::string where = name + " " + list + " rank " + std::to_string(g["rank"].get<int>());
      ASSERT_TRUE(g.contains("hand_pose")) << where;
      std::map<std::string, double> q, q_pre;
      for (const auto& item : g["joint_positions"].items()) q[item.key()] = item.value().get<double>();
      for (const auto& item : g["pregrasp_joint_positions"].items()) q_pre[item.key()] = item.value().get<double>();
      // Every moving joint is reported, within its limits, mimic joints following.
      for (const UrdfWalk::Joint& j : walk.joints()) {
        if (j.type == "fixed") continue;
        ASSERT_TRUE(q.count(j.name)) << where << " " << j.name;
        EXPECT_GE(q[j.name], j.lower - 1e-9) << where << " " << j.name;
        EXPECT_LE(q[j.name], j.upper + 1e-9) << where << " " << j.name;
        EXPECT_GE(q_pre[j.name], j.lower - 1e-9) << where << " pre-grasp " << j.name;
        EXPECT_LE(q_pre[j.name], j.upper + 1e-9) << where << " pre-grasp " << j.name;
        if (!j.mimic.empty()) {
          EXPECT_NEAR(q[j.name], j.multiplier * q[j.mimic] + j.offset, 1e-9) << where;
        }
      }
      // The palm pose (palm link = root link for every bundled hand), the tips on their targets.
      const Eigen::Isometry3d X_OB = pose_of(g["hand_pose"]) * a.X_BP.inverse();
      const Eigen::Isometry3d X_OB_pre = pose_of(g["pregrasp_hand_pose"]) * a.X_BP.inverse();
      std::map<std::string, double> torque;
      for (std::size_t i = 0; i < g["contacts"].size(); ++i) {
        const nlohmann::json& c = g["contacts"][i];
        const Eigen::Vector3d p(c["position"][0], c["position"][1], c["position"][2]);
        const Eigen::Vector3d n(c["normal"][0], c["normal"][1], c["normal"][2]);
        const Eigen::Vector3d f(c["force"][0], c["force"][1], c["force"][2]);
        const std::string link = g["finger_links"][i];
        const Finger* finger = nullptr;
        for (const Finger& k : a.fingers)
          if (a.links[k.tip_link].name == link) finger = &k;
        ASSERT_NE(finger, nullptr) << where << " " << link;
        const Eigen::Isometry3d X_OL = X_OB * walk.Pose(link, q);
        const Eigen::Vector3d centre = X_OL * finger->p_LT;
        const Eigen::Vector3d reported(g["fingertip_centers"][i][0], g["fingertip_centers"][i][1],
                                       g["fingertip_centers"][i][2]);
        EXPECT_LT((centre - reported).norm(), 1e-4) << where << " contact " << i << ": FK of the reported joints";
        if (finger->kind == TipKind::kSphere) {
          EXPECT_LT((centre - (p + finger->radius * n)).norm(), 1e-4) << where << " contact " << i;
        } else {
          const Eigen::Vector3d m = X_OL.linear() * finger->n_L;
          EXPECT_LT(std::abs(m.dot(p - centre)), 1e-4) << where << " contact " << i << ": pad plane through it";
          EXPECT_LT(m.dot(n), -std::cos(2.6 * M_PI / 180)) << where << " contact " << i << ": pad against it";
          const Eigen::Vector3d u = X_OL.linear() * finger->u_L, w = m.cross(u);
          EXPECT_LE(std::abs(u.dot(p - centre)), finger->half_extent[0] + 1e-4) << where << " on the pad";
          EXPECT_LE(std::abs(w.dot(p - centre)), finger->half_extent[1] + 1e-4) << where << " on the pad";
        }
        for (int j : finger->joints) {  // τ = Jᵀ f with the test's own joint axes
          Eigen::Vector3d axis = Eigen::Vector3d::Zero(), origin = Eigen::Vector3d::Zero();
          walk.Axis(a.joints[j].name, q, &axis, &origin);
          axis = X_OB.linear() * axis;
          origin = X_OB * origin;
          torque[a.joints[j].name] +=
              a.joints[j].type == JointType::kPrismatic ? axis.dot(f) : axis.cross(p - origin).dot(f);
        }
      }
      for (const UrdfWalk::Joint& j : walk.joints()) {
        if (j.type == "fixed") continue;
        EXPECT_NEAR(g["joint_torques"][j.name].get<double>(), torque[j.name], 1e-6) << where << " " << j.name;
        if (j.effort > 0) {
          EXPECT_LE(std::abs(torque[j.name]), j.effort) << where << " " << j.name;
        }
      }
      // Only the tip links that carry a contact touch the object (FCL on the posed link
      // meshes); none at the pre-grasp; none below the table (every posed vertex, brute force).
      std::set<std::string> carrying(g["finger_links"].begin(), g["finger_links"].end());
      for (std::size_t l = 0; l < a.links.size(); ++l) {
        for (const LinkBody& body : a.links[l].bodies) {
          const Eigen::Isometry3d X = X_OB * walk.Pose(a.links[l].name, q) * body.X_LS;
          for (const Eigen::Vector3d& point : touches(body.shape.triangles(), X)) {
            EXPECT_TRUE(carrying.count(a.links[l].name))
                << where << ": link " << a.links[l].name << " touches the object at " << point.transpose();
          }
          const Eigen::Isometry3d X_pre = X_OB_pre * walk.Pose(a.links[l].name, q_pre) * body.X_LS;
          EXPECT_TRUE(touches(body.shape.triangles(), X_pre).empty())
              << where << ": pre-grasp link " << a.links[l].name << " touches the object";
          if (!hand.table) continue;
          for (Eigen::Index v = 0; v < body.shape.triangles().num_vertices(); ++v) {
            EXPECT_GE(hand.table->nhat.dot(X * Eigen::Vector3d(body.shape.triangles().V.row(v))),
                      hand.table->offset - 1e-9)
                << where << ": " << a.links[l].name << " below the table";
          }
        }
      }
      // And how deep: every link's surface sampled 0.5 mm apart, each sample's exact signed
      // distance to the object (the test's own, no FCL): no point of the hand deeper than
      // kRecheckTolerance, the fingertips included; every contact on its finger's surface.
      test::PlannedHandGrasp planned;
      planned.X_OP = pose_of(g["hand_pose"]);
      planned.q = q;
      for (std::size_t i = 0; i < g["contacts"].size(); ++i) {
        const auto& p = g["contacts"][i]["position"];
        planned.p_OC.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
        planned.finger_links.push_back(g["finger_links"][i].get<std::string>());
      }
      const test::HandClearance clearance = test::RecheckHandGrasp(a, walk, samples, signed_distance, planned);
      for (const auto& d : clearance.links)
        EXPECT_LE(d.depth, kRecheckTolerance) << where << ": " << d.link << " inside the object at "
                                              << d.where.transpose() << ", " << d.from_contact * 1e3
                                              << " mm from " << (d.carries_contact ? "its contact" : "a contact");
      for (std::size_t i = 0; i < clearance.contact_off_surface.size(); ++i)
        EXPECT_LE(clearance.contact_off_surface[i], kRecheckTolerance)
            << where << " contact " << i << " off its finger's collision surface";
    }
  }
  EXPECT_GT(checked, 0) << name << ": no grasp to check";
}

GraspPlanRequest SmallRequest(int threads) {
  GraspPlanRequest request;
  request.max_candidates = 6000;
  request.top_k = 5;
  request.threads = threads;
  return request;
}

class EveryHand : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryHand, EveryReportedGraspChecksOutIndependently) {
  const geometry::TriangleMesh mesh = geometry::LoadMesh(GRASP_SHARED_MESHES "/ycb_006_mustard_bottle.obj").mesh;
  const HandModel hand = LoadHand(GetParam());
  const GraspPlanResult result = PlanGrasps(mesh, hand, SmallRequest(2));
  EXPECT_NE(result.status, GraspPlanStatus::kNoGrasp) << GetParam() << ": " << result.message;
  CheckGrasps(GetParam(), hand, result, mesh);
}

INSTANTIATE_TEST_SUITE_P(BundledHands, EveryHand, ::testing::ValuesIn(kHands));

/// A sphere of 35 mm radius (an apple's size), the object both palm-pose tests grasp.
geometry::TriangleMesh Apple() { return geometry::testing::MakeIcosphere(0.035, 4); }

/// The set's pressing forces balance with every force within `allowed` (rad) of its site's
/// inward normal: the forces BalanceForces() finds, summed by the test, leave no net force or
/// moment about ctx.p_ref, and the test measures each one's tilt itself.
void ExpectBalancedWithin(const ContactSet& set, const std::vector<ContactSite>& sites,
                          const internal::PlacementContext& ctx, double allowed, const std::string& where) {
  std::vector<Eigen::Vector3d> p, n;
  for (int i = 0; i < set.size; ++i) {
    p.push_back(sites[static_cast<std::size_t>(set.site[i])].p_OC);
    n.push_back(sites[static_cast<std::size_t>(set.site[i])].nhat_C);
  }
  const auto balanced = BalanceForces(p, n, ctx.p_ref, ctx.L, ctx.hand.grip_force, ctx.min_force_share);
  ASSERT_TRUE(balanced.has_value()) << where;
  Eigen::Vector3d net_force = Eigen::Vector3d::Zero(), net_moment = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d& f = balanced->f_C[i];
    net_force += f;
    net_moment += (p[i] - ctx.p_ref).cross(f);
    const double tilt = std::acos(std::clamp(-f.normalized().dot(n[i]), -1.0, 1.0));
    EXPECT_LE(tilt, allowed + 1e-9) << where << " contact " << i << ": its force tilts too far from its normal";
  }
  EXPECT_LT(net_force.norm(), 1e-6 * ctx.hand.grip_force) << where;
  EXPECT_LT(net_moment.norm(), 1e-6 * ctx.hand.grip_force * ctx.L) << where;
}

TEST(UrdfHandTest, PalmPoseSetsAreWhereTheHandsOwnTipsTakeThem) {
  // What ProposeFromHand() claims of each set, re-checked from outside: the posture that took
  // it, walked by the test's own URDF reader, puts every tip exactly on its site within the
  // joint limits, and no point of the posed hand lies inside the sphere (exact signed distance
  // of the link surfaces sampled 0.5 mm apart); and the sets do not depend on the threads.
  const geometry::TriangleMesh mesh = Apple();
  const ObjectModel object(mesh);
  const test::SignedDistance signed_distance(mesh);
  for (const char* name : {"allegro_right", "barrett_bh282"}) {
    const HandModel hand = LoadHand(name);
    const ArticulatedHand& a = *hand.articulated;
    const double spacing = 0.005;
    const SampledSites sampled = SampleContactSites(object, hand, spacing, 1, 5e-4, Deadline{});
    const internal::PlacementContext ctx{sampled.sites, hand, object.reference_point(), 0.035, 2.5 * M_PI / 180,
                                         2 * spacing, hand.friction, 0.1};
    const internal::PosingContext posing{a, object.clearance(), nullptr, object.reference_point()};
    auto propose = [&](int threads) {
      omp_set_num_threads(threads);
      return internal::ProposeFromHand(ctx, posing, Deadline{});
    };
    const internal::HandProposals one = propose(1), two = propose(2);
    ASSERT_EQ(one.sets.size(), two.sets.size()) << name;
    for (std::size_t k = 0; k < one.sets.size(); ++k) {
      EXPECT_EQ(one.sets[k].site, two.sets[k].site) << name << " set " << k;
      EXPECT_TRUE(one.starts[k].X_OB.isApprox(two.starts[k].X_OB, 0)) << name << " set " << k;
      EXPECT_EQ(one.starts[k].x, two.starts[k].x) << name << " set " << k;
    }
    // On a sphere every hand has many: each palm pose is counted once, by its outcome.
    const internal::HandProposalCounts& c = one.counts;
    EXPECT_GE(c.sets, 5) << name;
    EXPECT_EQ(c.sets, static_cast<long>(one.sets.size())) << name;
    // Both hands have finger variables the pre-grasp does not open (the Allegro's spreads and
    // thumb rotation, the Barrett's spread), so both take all three shapes.
    EXPECT_EQ(c.shapes, 3) << name;
    EXPECT_EQ(c.palm_poses,
              (6 + internal::kHandApproachDirections) * internal::kHandRolls * c.shapes * internal::kHandDepths);
    EXPECT_LE(c.blocked + c.no_target + c.not_balanced + c.unreachable + c.collides + c.sets, c.palm_poses) << name;

    const UrdfWalk walk(a.urdf_path);
    const test::SampledHand samples(a, 0.0005);
    std::set<std::array<int, 5>> distinct;
    for (std::size_t k = 0; k < one.sets.size(); ++k) {
      const ContactSet& set = one.sets[k];
      const internal::ReachStart& start = one.starts[k];
      const std::string where = std::string(name) + " set " + std::to_string(k);
      EXPECT_EQ(set.family, CandidateFamily::kPalmPose) << where;
      EXPECT_EQ(set.start, static_cast<int>(k)) << where;
      EXPECT_TRUE(distinct.insert(set.site).second) << where << ": proposed twice";
      ASSERT_EQ(set.size, static_cast<int>(a.fingers.size())) << where;
      ASSERT_EQ(start.finger.size(), a.fingers.size()) << where;
      EXPECT_TRUE(a.WithinLimits(start.x)) << where;
      const Eigen::VectorXd q_all = a.JointPositions(start.x);
      std::map<std::string, double> q;
      for (std::size_t j = 0; j < a.joints.size(); ++j) q[a.joints[j].name] = q_all[static_cast<Eigen::Index>(j)];
      test::PlannedHandGrasp planned;
      planned.X_OP = start.X_OB * a.X_BP;
      planned.q = q;
      std::set<int> fingers;
      for (int i = 0; i < set.size; ++i) {
        if (i > 0) {
          EXPECT_LT(set.site[i - 1], set.site[i]) << where << ": sites ascending";
        }
        const ContactSite& site = sampled.sites[static_cast<std::size_t>(set.site[i])];
        EXPECT_TRUE(site.usable()) << where;
        const Finger& f = a.fingers[static_cast<std::size_t>(start.finger[i])];
        fingers.insert(start.finger[i]);
        const std::string link = a.links[f.tip_link].name;
        const Eigen::Vector3d centre = start.X_OB * walk.Pose(link, q) * f.p_LT;
        EXPECT_LT((centre - (site.p_OC + f.radius * site.nhat_C)).norm(), 1e-4) << where << " contact " << i;
        planned.p_OC.push_back(site.p_OC);
        planned.finger_links.push_back(link);
      }
      EXPECT_EQ(fingers.size(), a.fingers.size()) << where << ": one finger per site";
      // Each set's pressing forces balance within the friction cones (atan μ).
      ExpectBalancedWithin(set, sampled.sites, ctx, std::atan(*hand.friction), where);
      if (k >= 8) continue;  // the exact clearance of the first few (each samples the whole hand)
      const test::HandClearance clearance = test::RecheckHandGrasp(a, walk, samples, signed_distance, planned);
      for (const auto& d : clearance.links)
        EXPECT_LE(d.depth, kRecheckTolerance) << where << ": " << d.link << " inside the sphere";
      for (std::size_t i = 0; i < clearance.contact_off_surface.size(); ++i)
        EXPECT_LE(clearance.contact_off_surface[i], kRecheckTolerance) << where << " contact " << i << " off its finger";
    }
  }
}

TEST(UrdfHandTest, PalmPoseSetsBalanceWithoutFriction) {
  // Without friction a set's forces may tilt from its normals by 3 max_tilt only; on an
  // ellipsoid (normals that miss its centre) many combinations tilt more, and those within 3
  // times that are moved toward balance first: every set that comes out must balance within it.
  geometry::TriangleMesh mesh = geometry::testing::MakeIcosphere(1, 4);
  mesh.V.col(0) *= 0.05;
  mesh.V.col(1) *= 0.035;
  mesh.V.col(2) *= 0.025;
  const ObjectModel object(mesh);
  HandModel hand = LoadHand("barrett_bh282");
  hand.friction.reset();
  const SampledSites sampled = SampleContactSites(object, hand, 0.005, 1, 5e-4, Deadline{});
  const double max_tilt = 2.5 * M_PI / 180;
  const internal::PlacementContext ctx{sampled.sites, hand, object.reference_point(), 0.035, max_tilt, 0.01,
                                       std::nullopt, 0.1};
  const internal::PosingContext posing{*hand.articulated, object.clearance(), nullptr, object.reference_point()};
  const internal::HandProposals proposals = internal::ProposeFromHand(ctx, posing, Deadline{});
  EXPECT_GE(proposals.counts.sets, 3);
  for (std::size_t k = 0; k < proposals.sets.size(); ++k)
    ExpectBalancedWithin(proposals.sets[k], sampled.sites, ctx, 3 * max_tilt, "set " + std::to_string(k));
}

TEST(UrdfHandTest, PalmPoseGraspsArePlannedAndCheckOutIndependently) {
  // The Barrett hand on the sphere: the plan reports grasps of the palm-pose family (posed from
  // their own posture first), and every reported grasp passes the full outside re-check.
  const geometry::TriangleMesh mesh = Apple();
  const HandModel hand = LoadHand("barrett_bh282");
  const GraspPlanResult result = PlanGrasps(mesh, hand, SmallRequest(2));
  ASSERT_EQ(result.status, GraspPlanStatus::kSuccess) << result.message;
  int from_palm_poses = 0;
  for (const auto* list : {&result.grasps, &result.frictional_grasps})
    for (const PlannedGrasp& g : *list) from_palm_poses += g.family == CandidateFamily::kPalmPose;
  EXPECT_GT(from_palm_poses, 0);
  long sets = -1;
  for (const auto& [k, v] : result.stats.hand_proposals)
    if (k == "sets") sets = v;
  EXPECT_GE(sets, from_palm_poses);
  CheckGrasps("barrett_bh282 on a sphere", hand, result, mesh);
}

TEST(UrdfHandTest, OnATableNoLinkReachesBelowIt) {
  const geometry::TriangleMesh mesh = geometry::LoadMesh(GRASP_SHARED_MESHES "/ycb_006_mustard_bottle.obj").mesh;
  HandModel hand = LoadHand("allegro_right");
  hand.table = TablePlane{Eigen::Vector3d::UnitZ(), mesh.V.col(2).minCoeff()};
  hand.friction.reset();  // the table is the subject; the frictional list doubles the cost under ASan
  const GraspPlanResult result = PlanGrasps(mesh, hand, SmallRequest(2));
  ASSERT_FALSE(result.grasps.empty() && result.frictional_grasps.empty()) << result.message;
  CheckGrasps("allegro_right on a table", hand, result, mesh);
}

TEST(UrdfHandTest, OutputIsTheSameForOneAndTwoThreads) {
  const geometry::TriangleMesh mesh = geometry::LoadMesh(GRASP_SHARED_MESHES "/ycb_010_potted_meat_can.obj").mesh;
  for (const char* name : {"allegro_right", "franka_hand"}) {
    const HandModel hand = LoadHand(name);
    auto plan = [&](int threads) {
      nlohmann::json j = io::PlanToJson(PlanGrasps(mesh, hand, SmallRequest(threads)), {"m", 1.0, 0, {}}, hand, {});
      j["stats"].erase("seconds");
      return j;
    };
    const nlohmann::json one = plan(1);
    // Posed grasps to compare, not two empty plans.
    ASSERT_GT(one["grasps"].size() + one["frictional_grasps"].size(), 0u) << name;
    EXPECT_EQ(one.dump(), plan(2).dump()) << name;
  }
}

/// A contact on a box face: outward normal n, pressed with 5 N.
stability::Contact On(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  stability::Contact c;
  c.p_OC = p;
  c.nhat_C = n.normalized();
  c.d1_C = std::abs(c.nhat_C.z()) < 0.9 ? c.nhat_C.cross(Eigen::Vector3d::UnitZ()).normalized()
                                        : c.nhat_C.cross(Eigen::Vector3d::UnitX()).normalized();
  c.f_C = -5 * c.nhat_C;
  return c;
}

TEST(UrdfHandTest, TheStarAndTheFourSidedBoxGraspAreImpossibleForEveryHand) {
  // The 5-finger star around a sphere of 40 mm radius (normals radiating in a plane), and
  // one finger on each of the four side faces of the cracker box (16 × 6 × 21 cm), as the
  // free-fingertip model produced them.
  geometry::TriangleMesh box = geometry::CollisionShape::Box({0.16, 0.06, 0.21}).triangles();
  const geometry::ClearanceChecker box_clearance(box);
  std::vector<stability::Contact> star, four_sides;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d n(std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), 0);
    star.push_back(On(0.04 * n, n));
  }
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0),
                                   Eigen::Vector3d(0, -1, 0)})
    four_sides.push_back(On(Eigen::Vector3d(0.08 * n.x(), 0.03 * n.y(), 0), n));
  for (const char* name : kHands) {
    const HandModel hand = LoadHand(name);
    const internal::PosingContext ctx{*hand.articulated, box_clearance, nullptr, Eigen::Vector3d::Zero()};
    HandPosture posture;
    EXPECT_TRUE(internal::PoseHand(star, ctx, &posture).has_value()) << name << ": the star";
    EXPECT_TRUE(internal::PoseHand(four_sides, ctx, &posture).has_value()) << name << ": the four-sided box";
  }
  // And a grasp a hand can make is posed: the Franka jaws across the box's 6 cm, 2 cm below its top
  const HandModel franka = LoadHand("franka_hand");
  const internal::PosingContext ctx{*franka.articulated, box_clearance, nullptr, Eigen::Vector3d::Zero()};
  HandPosture posture;
  const auto rejection = internal::PoseHand({On({0, 0.03, 0.085}, {0, 1, 0}), On({0, -0.03, 0.085}, {0, -1, 0})}, ctx, &posture);
  EXPECT_FALSE(rejection.has_value()) << ToString(*rejection);
}

}  // namespace
}  // namespace grasp::planner

namespace grasp::planner {
namespace {

TEST(UrdfHandTest, TheContactMapIsWhereTheTipSphereLiesOnTheFingerMesh) {
  // The Barrett's fitted sphere against the test's own exact distance to the distal link's
  // collision mesh: a contact direction counts as the finger's where the sphere lies on it.
  // Every finger: the three share one tip, whose map is made once and copied.
  const HandModel barrett = LoadHand("barrett_bh282");
  const ArticulatedHand& a = *barrett.articulated;
  std::vector<Eigen::Isometry3d> X_BL;
  a.LinkPoses(a.preshape, &X_BL);
  for (const Finger& f : a.fingers) {
    SCOPED_TRACE(f.name);
    ASSERT_FALSE(f.on_surface.empty());
    geometry::TriangleMesh tip;  // the tip's rigid body, in the tip link's frame
    for (std::size_t l = 0; l < a.links.size(); ++l) {
      if (a.RigidParentOf(static_cast<int>(l)) != a.RigidParentOf(f.tip_link)) continue;
      for (const LinkBody& body : a.links[l].bodies) {
        const geometry::TriangleMesh& m = body.shape.triangles();
        const Eigen::Isometry3d X = X_BL[f.tip_link].inverse() * X_BL[l] * body.X_LS;
        const Eigen::Index v0 = tip.num_vertices(), f0 = tip.num_faces();
        tip.V.conservativeResize(v0 + m.num_vertices(), 3);
        tip.F.conservativeResize(f0 + m.num_faces(), 3);
        for (Eigen::Index v = 0; v < m.num_vertices(); ++v) tip.V.row(v0 + v) = (X * Eigen::Vector3d(m.V.row(v))).transpose();
        tip.F.bottomRows(m.num_faces()) = m.F.array() + static_cast<int>(v0);
      }
    }
    const test::SignedDistance distance(tip);
    int on = 0, on_in_map = 0, off = 0, off_in_map = 0;
    constexpr int kDirections = 3000;
    for (int i = 0; i < kDirections; ++i) {
      const double z = 1 - (2.0 * i + 1) / kDirections, s = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
      const Eigen::Vector3d p = f.p_LT + f.radius * Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z);
      const double d = distance.Distance(p, 0.01);
      if (d <= 2.5e-4) {
        ++on;
        on_in_map += f.OnSurface(p);
      } else if (d >= 8e-4) {
        ++off;
        off_in_map += f.OnSurface(p);
      }
    }
    EXPECT_GT(on, kDirections / 20) << "the sphere should lie on the mesh over a patch";
    EXPECT_GE(on_in_map, 0.97 * on) << on_in_map << " of " << on;
    EXPECT_LE(off_in_map, 0.03 * off) << off_in_map << " of " << off;
    // The cone the reach steers into is on the finger's inner side (+y of the distal link).
    EXPECT_GT(f.cone_axis_L.y(), 0.9);
  }
  // The Allegro's spheres are its collision bodies: on the surface everywhere, and the cone
  // about the tip's end (+z), the distal box reaching beyond the sphere sideways.
  const HandModel allegro = LoadHand("allegro_right");
  for (const Finger& g : allegro.articulated->fingers) {
    EXPECT_TRUE(g.on_surface.empty()) << g.name;
    EXPECT_GT(g.cone_axis_L.z(), 0.99) << g.name;
    EXPECT_GT(g.cone_cos, 0.0) << g.name;
  }
}

}  // namespace
}  // namespace grasp::planner
