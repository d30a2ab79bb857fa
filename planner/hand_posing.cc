#include "planner/hand_posing.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace grasp::planner::internal {
namespace {

/// The skew matrix [a]× (a × b = [a]× b).
Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

/// A unit vector perpendicular to n.
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d t = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(t).normalized();
}

/// Length that weighs a pad's normal error (rad) against its position errors (m).
constexpr double kAngleWeight = 0.02;
/// A pad's contact may lie this fraction of its half extent from the pad's centre before
/// the reach pulls it back.
constexpr double kPadUsableFraction = 0.8;
constexpr int kMaxIterations = 80;
/// A solve stops when kStallIterations iterations have not brought its cost below
/// kStallRatio of what it was.
constexpr int kStallIterations = 5;
constexpr double kStallRatio = 0.25;

/// The reach's matrices, with sizes bounded so that they live on the stack and Eigen uses
/// its small-matrix kernels: at most 5 fingers × 5 residuals, 6 + kMaxHandVariables columns.
using ResidualVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 25, 1>;
using ReachJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 25, 6 + kMaxHandVariables>;
using NormalMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 + kMaxHandVariables, 6 + kMaxHandVariables>;
using StepVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 + kMaxHandVariables, 1>;
using RowBlock = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 6 + kMaxHandVariables>;

/// The reach's residual rows of a finger: a sphere's centre (3), and its cone's row (1) when
/// the sphere has one; a pad's 5.
int RowsOf(const Finger& f) { return f.kind == TipKind::kPad ? 5 : f.cone_cos > -1 ? 4 : 3; }

/// One reach problem: the hand, the contacts, and which finger takes each.
class Reach {
 public:
  Reach(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts, const std::vector<int>& finger)
      : hand_(hand), contacts_(contacts), finger_(finger) {
    for (int f : finger_) rows_ += RowsOf(hand.fingers[f]);
    cols_ = 6 + hand.num_variables();
  }

  /// The residual r (m) at (X_OB, x), and with J its Jacobian over (ω, v, x): the palm
  /// perturbed as X_OB ← (Rot(ω) about X_OB's origin, then + v) X_OB.
  void Evaluate(const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& x, ResidualVector* r,
                ReachJacobian* J) const {
    hand_.LinkPoses(x, &X_BL_);
    r->setZero(rows_);
    if (J) J->setZero(rows_, cols_);
    const Eigen::Matrix3d R_OB = X_OB.linear();
    const Eigen::Vector3d c = X_OB.translation();
    int row = 0;
    for (std::size_t i = 0; i < contacts_.size(); ++i) {
      const Finger& f = hand_.fingers[finger_[i]];
      const stability::Contact& k = contacts_[i];
      const Eigen::Isometry3d& X_BL = X_BL_[f.tip_link];
      const Eigen::Vector3d p_B = X_BL * f.p_LT;
      const Eigen::Vector3d p = X_OB * p_B;
      // d(point)/d(variables) and d(direction)/d(variables) through the finger's joints.
      auto joint_columns = [&](const Eigen::Vector3d& point_B, const Eigen::Vector3d* dir_B, RowBlock* Jp,
                               RowBlock* Jd) {
        for (int j : f.joints) {
          const HandJoint& joint = hand_.joints[j];
          if (joint.variable < 0) continue;
          const Eigen::Isometry3d& X_BC = X_BL_[joint.child];
          const Eigen::Vector3d a = X_BC.linear() * joint.axis;
          if (joint.type == JointType::kPrismatic) {
            Jp->col(joint.variable) += joint.multiplier * (R_OB * a);
          } else {
            Jp->col(joint.variable) += joint.multiplier * (R_OB * a.cross(point_B - X_BC.translation()));
            if (dir_B) Jd->col(joint.variable) += joint.multiplier * (R_OB * a.cross(*dir_B));
          }
        }
      };
      if (f.kind == TipKind::kSphere) {
        r->segment<3>(row) = p - (k.p_OC + f.radius * k.nhat_C);
        if (J) {
          J->block<3, 3>(row, 0) = -Skew(p - c);
          J->block<3, 3>(row, 3).setIdentity();
          RowBlock Jx = RowBlock::Zero(3, hand_.num_variables());
          joint_columns(p_B, nullptr, &Jx, nullptr);
          J->block(row, 6, 3, hand_.num_variables()) = Jx;
        }
        row += 3;
        if (f.cone_cos > -1) {
          // The contact's direction from the centre, -n̂, inside the tip's cone about a (in O):
          // the hinge of cos α + a · n̂ (≤ 0 inside).
          const Eigen::Vector3d a_B = X_BL.linear() * f.cone_axis_L, a = R_OB * a_B;
          const double outside = f.cone_cos + a.dot(k.nhat_C);
          if (outside > 0) {
            (*r)[row] = kAngleWeight * outside;
            if (J) {
              RowBlock Jax = RowBlock::Zero(3, hand_.num_variables()), unused = RowBlock::Zero(3, hand_.num_variables());
              joint_columns(p_B, &a_B, &unused, &Jax);
              J->block<1, 3>(row, 0) = kAngleWeight * k.nhat_C.transpose() * -Skew(a);
              J->block(row, 6, 1, hand_.num_variables()) = kAngleWeight * k.nhat_C.transpose() * Jax;
            }
          }
          row += 1;
        }
        continue;
      }
      // A pad: its plane through the contact, its normal against the object's, the contact
      // on the pad.
      const Eigen::Matrix3d R_BL = X_BL.linear();
      const Eigen::Vector3d m_B = R_BL * f.n_L, u_B = R_BL * f.u_L, w_B = m_B.cross(u_B);
      const Eigen::Vector3d m = R_OB * m_B, u = R_OB * u_B, w = R_OB * w_B;
      const Eigen::Vector3d t1 = AnyPerpendicular(k.nhat_C), t2 = k.nhat_C.cross(t1);
      const Eigen::Vector3d e = k.p_OC - p;  // from the pad centre to the contact
      const double eu = u.dot(e), ew = w.dot(e);
      const double hu = kPadUsableFraction * f.half_extent[0], hw = kPadUsableFraction * f.half_extent[1];
      auto hinge = [](double value, double half) {
        return value > half ? value - half : value < -half ? value + half : 0.0;
      };
      (*r)[row] = m.dot(p - k.p_OC);
      (*r)[row + 1] = kAngleWeight * m.dot(t1);
      (*r)[row + 2] = kAngleWeight * m.dot(t2);
      (*r)[row + 3] = hinge(eu, hu);
      (*r)[row + 4] = hinge(ew, hw);
      if (J) {
        const int n = hand_.num_variables();
        // Palm: dp = ω × (p - c) + v, d(dir) = ω × dir.
        RowBlock Jp = RowBlock::Zero(3, cols_), Jm = RowBlock::Zero(3, cols_), Ju = RowBlock::Zero(3, cols_),
                 Jw = RowBlock::Zero(3, cols_);
        Jp.block<3, 3>(0, 0) = -Skew(p - c);
        Jp.block<3, 3>(0, 3).setIdentity();
        Jm.block<3, 3>(0, 0) = -Skew(m);
        Ju.block<3, 3>(0, 0) = -Skew(u);
        Jw.block<3, 3>(0, 0) = -Skew(w);
        RowBlock Jpx = RowBlock::Zero(3, n), Jmx = RowBlock::Zero(3, n), Jux = RowBlock::Zero(3, n),
                 Jwx = RowBlock::Zero(3, n), unused(3, n);
        joint_columns(p_B, &m_B, &Jpx, &Jmx);
        unused.setZero();
        joint_columns(p_B, &u_B, &unused, &Jux);
        unused.setZero();
        joint_columns(p_B, &w_B, &unused, &Jwx);
        Jp.rightCols(n) = Jpx;
        Jm.rightCols(n) = Jmx;
        Ju.rightCols(n) = Jux;
        Jw.rightCols(n) = Jwx;
        J->row(row) = (p - k.p_OC).transpose() * Jm + m.transpose() * Jp;
        J->row(row + 1) = kAngleWeight * t1.transpose() * Jm;
        J->row(row + 2) = kAngleWeight * t2.transpose() * Jm;
        if ((*r)[row + 3] != 0) J->row(row + 3) = e.transpose() * Ju - u.transpose() * Jp;
        if ((*r)[row + 4] != 0) J->row(row + 4) = e.transpose() * Jw - w.transpose() * Jp;
      }
      row += 5;
    }
  }

  /// Projected Levenberg–Marquardt from (X_OB, x); true when every residual is within the
  /// tolerances, each pad faces its contact and each contact lies on its finger's collision
  /// surface (Finger::OnSurface).
  bool Solve(Eigen::Isometry3d* X_OB, Eigen::VectorXd* x) const {
    ResidualVector r, r_try;
    ReachJacobian J;
    *x = hand_.Clamp(*x);
    Evaluate(*X_OB, *x, &r, &J);
    double cost = r.squaredNorm();
    double lambda = 1e-3;
    double cost_checked = cost;  // the cost kStallIterations ago
    for (int it = 0; it < kMaxIterations && !Converged(r); ++it) {
      // A solve that has stopped making progress (a cone or a limit it cannot meet) ends here
      // rather than at kMaxIterations.
      if (it > 0 && it % kStallIterations == 0) {
        if (cost > kStallRatio * cost_checked) break;
        cost_checked = cost;
      }
      NormalMatrix A(cols_, cols_);
      A.noalias() = J.transpose().lazyProduct(J);
      const StepVector g = J.transpose().lazyProduct(r);
      NormalMatrix M = A;
      M.diagonal() += lambda * A.diagonal() + StepVector::Constant(cols_, 1e-9);
      const StepVector delta = M.ldlt().solve(-g);
      if (!delta.allFinite()) return false;
      Eigen::Isometry3d X_try = *X_OB;
      const Eigen::Vector3d omega = delta.head<3>();
      if (omega.norm() > 0) X_try.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()) * X_OB->linear();
      X_try.translation() += delta.segment<3>(3);
      const Eigen::VectorXd x_try = hand_.Clamp(*x + delta.tail(hand_.num_variables()));
      Evaluate(X_try, x_try, &r_try, nullptr);
      const double cost_try = r_try.squaredNorm();
      if (cost_try < cost) {
        *X_OB = X_try;
        *x = x_try;
        cost = cost_try;
        lambda = std::max(1e-9, lambda * 0.3);
        Evaluate(*X_OB, *x, &r, &J);
      } else {
        lambda *= 5;
        if (lambda > 1e8) break;
      }
    }
    if (!Converged(r) && !Acceptable(r)) return false;
    hand_.LinkPoses(*x, &X_BL_);
    for (std::size_t i = 0; i < contacts_.size(); ++i) {
      const Finger& f = hand_.fingers[finger_[i]];
      const Eigen::Isometry3d X_OL = *X_OB * X_BL_[f.tip_link];
      // A pad must face its contact, not turn its back to it.
      if (f.kind == TipKind::kPad && (X_OL.linear() * f.n_L).dot(contacts_[i].nhat_C) > -std::cos(kPadMaxTilt))
        return false;
      // The contact must lie on the finger's own collision surface: a sphere's point facing the
      // object, or the contact on a pad.
      const Eigen::Vector3d p_O = f.kind == TipKind::kSphere
                                      ? Eigen::Vector3d(X_OL * f.p_LT - f.radius * contacts_[i].nhat_C)
                                      : contacts_[i].p_OC;
      if (!f.OnSurface(X_OL.inverse() * p_O)) return false;
    }
    return true;
  }

 private:
  /// Every fingertip on its target (kReachTolerance), each pad's normal within `pad_angle`
  /// (rad) of the contact's opposite, and with `in_cones` each sphere's contact in its cone.
  bool WithinTolerance(const ResidualVector& r, double pad_angle, bool in_cones) const {
    int row = 0;
    for (std::size_t i = 0; i < contacts_.size(); ++i) {
      const Finger& f = hand_.fingers[finger_[i]];
      if (f.kind == TipKind::kSphere) {
        if (r.segment<3>(row).norm() > kReachTolerance) return false;
        // The cone steers the solve; where the contact may lie is decided by Finger::on_surface
        // afterwards, so it is only asked of convergence, not of acceptance.
        if (in_cones && f.cone_cos > -1 && r[row + 3] > kAngleWeight * 1e-6) return false;
        row += RowsOf(f);
      } else {
        if (std::abs(r[row]) > kReachTolerance || r.segment<2>(row + 1).norm() > kAngleWeight * std::sin(pad_angle) ||
            r.segment<2>(row + 3).norm() > kReachTolerance)
          return false;
        row += 5;
      }
    }
    return true;
  }
  /// What the solve iterates toward.
  bool Converged(const ResidualVector& r) const { return WithinTolerance(r, kPadAngleTolerance, /*in_cones=*/true); }
  /// What it accepts when it stops short of that: a pad whose normal cannot be made exactly
  /// opposite the contact's (two pads on normals that are not quite parallel), up to
  /// kPadMaxTilt.
  bool Acceptable(const ResidualVector& r) const { return WithinTolerance(r, kPadMaxTilt, /*in_cones=*/false); }

  const ArticulatedHand& hand_;
  const std::vector<stability::Contact>& contacts_;
  const std::vector<int>& finger_;
  int rows_{0}, cols_{0};
  mutable std::vector<Eigen::Isometry3d> X_BL_;
};

/// A fingertip's target point: a sphere's centre, or a pad's contact.
Eigen::Vector3d Target(const Finger& f, const stability::Contact& c) {
  return f.kind == TipKind::kSphere ? Eigen::Vector3d(c.p_OC + f.radius * c.nhat_C) : c.p_OC;
}

struct Start {
  Eigen::Isometry3d X_OB;
  std::vector<int> finger;
  double cost;
};

/// Starts for the reach: palm directions d (the palm sits on the +d side of the contacts
/// and approaches along -d), rolls about d, and for each the assignment of fingers to
/// contacts that puts the preshape's tips closest to their targets. Best first.
std::vector<Start> Starts(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                          const Eigen::Vector3d& p_ref) {
  const int n = static_cast<int>(contacts.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& c : contacts) centroid += c.p_OC;
  centroid /= n;
  std::vector<Eigen::Vector3d> directions;
  Eigen::Vector3d away = centroid - p_ref;
  if (n == 2) {
    const Eigen::Vector3d e = (contacts[1].p_OC - contacts[0].p_OC).normalized();
    away -= away.dot(e) * e;
    const Eigen::Vector3d d0 = away.norm() > 1e-6 ? Eigen::Vector3d(away.normalized()) : AnyPerpendicular(e);
    for (int k = 0; k < 6; ++k) directions.push_back(Eigen::AngleAxisd(k * M_PI / 3, e) * d0);
  } else {
    Eigen::MatrixXd P(3, n);
    for (int i = 0; i < n; ++i) P.col(i) = contacts[i].p_OC - centroid;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeFullU);
    const Eigen::Vector3d normal = svd.matrixU().col(2);
    directions.push_back(normal);
    directions.push_back(-normal);
    if (away.norm() > 1e-6) directions.push_back(away.normalized());
  }
  // The preshape in B: tip targets' counterparts and the palm's approach axis.
  std::vector<Eigen::Isometry3d> X_BL;
  hand.LinkPoses(hand.preshape, &X_BL);
  std::vector<Eigen::Vector3d> tip_B;
  Eigen::Vector3d tip_centroid = Eigen::Vector3d::Zero();
  for (const Finger& f : hand.fingers) {
    tip_B.push_back(X_BL[f.tip_link] * f.p_LT);
  }
  std::vector<int> perm(hand.fingers.size());
  std::iota(perm.begin(), perm.end(), 0);
  const Eigen::Vector3d approach_B = hand.X_BP.linear() * hand.approach_P;
  std::vector<Start> starts;
  constexpr int kRolls = 6;
  for (const Eigen::Vector3d& d : directions) {
    // R_OB takes the approach axis onto -d; then rolls about d.
    const Eigen::Matrix3d R0 = Eigen::Quaterniond::FromTwoVectors(approach_B, -d).toRotationMatrix();
    for (int k = 0; k < kRolls; ++k) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI * k / kRolls, d) * R0;
      // The best assignment of fingers (any n of them) to contacts, with the palm placed so
      // that the assigned tips' centroid meets the targets'.
      std::vector<int> order = perm;
      std::sort(order.begin(), order.end());
      Start best{Eigen::Isometry3d::Identity(), {}, std::numeric_limits<double>::infinity()};
      do {
        Eigen::Vector3d target_mean = Eigen::Vector3d::Zero();
        tip_centroid.setZero();
        for (int i = 0; i < n; ++i) {
          target_mean += Target(hand.fingers[order[i]], contacts[i]);
          tip_centroid += R * tip_B[order[i]];
        }
        const Eigen::Vector3d t = (target_mean - tip_centroid) / n;
        double cost = 0;
        for (int i = 0; i < n; ++i)
          cost += (R * tip_B[order[i]] + t - Target(hand.fingers[order[i]], contacts[i])).squaredNorm();
        if (cost < best.cost) {
          best.cost = cost;
          best.finger.assign(order.begin(), order.begin() + n);
          best.X_OB.linear() = R;
          best.X_OB.translation() = t;
        }
      } while (std::next_permutation(order.begin(), order.end()));
      starts.push_back(best);
    }
  }
  std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
  return starts;
}

/// Which check a posture fails, if any. `touching`: the fingertips touch the object at their
/// contacts (in the grasp, and while closing onto it); otherwise nothing may. Only the contact
/// geometry touches: the bodies of each contact's tip link (which carry its sphere or pad)
/// may reach into the object no deeper than kOnSurfaceTolerance along the contact's normal
/// (the body backed off by that much must clear it); every other body of the hand, the links
/// fixed to a tip link included, must clear the object.
std::optional<CandidateRejection> Collides(const PosingContext& ctx, const std::vector<stability::Contact>& contacts,
                                           const std::vector<int>& finger, const Eigen::Isometry3d& X_OB,
                                           const Eigen::VectorXd& x, bool touching, bool check_self) {
  const ArticulatedHand& hand = ctx.hand;
  std::vector<Eigen::Isometry3d> X_BL;
  hand.LinkPoses(x, &X_BL);
  if (check_self)
    for (const auto& [a, b] : hand.self_collision_pairs)
      for (const LinkBody& ba : hand.links[a].bodies)
        for (const LinkBody& bb : hand.links[b].bodies)
          if (geometry::BodiesCollide(ba.shape, X_BL[a] * ba.X_LS, bb.shape, X_BL[b] * bb.X_LS))
            return CandidateRejection::kHandSelfCollision;
  if (ctx.table)
    for (std::size_t l = 0; l < hand.links.size(); ++l)
      for (const LinkBody& body : hand.links[l].bodies)
        if (ctx.table->BodyHits(body.shape, X_OB * X_BL[l] * body.X_LS)) return CandidateRejection::kHandBelowTable;
  // The contact each tip link carries.
  std::vector<int> contact_of_link(hand.links.size(), -1);
  if (touching)
    for (std::size_t i = 0; i < contacts.size(); ++i) contact_of_link[hand.fingers[finger[i]].tip_link] = static_cast<int>(i);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const int c = contact_of_link[l];
    for (const LinkBody& body : hand.links[l].bodies) {
      Eigen::Isometry3d X_OS = X_OB * X_BL[l] * body.X_LS;
      if (c >= 0) X_OS.pretranslate(kOnSurfaceTolerance * contacts[c].nhat_C);
      if (ctx.object.BodyHits(body.shape, X_OS)) return CandidateRejection::kHandHitsObject;
    }
  }
  return std::nullopt;
}

Eigen::VectorXd JointTorques(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                             const std::vector<int>& finger, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& x) {
  std::vector<Eigen::Isometry3d> X_BL;
  hand.LinkPoses(x, &X_BL);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (int j : hand.fingers[finger[i]].joints) {
      const HandJoint& joint = hand.joints[j];
      const Eigen::Isometry3d X_OC = X_OB * X_BL[joint.child];
      const Eigen::Vector3d a = X_OC.linear() * joint.axis;
      // Virtual work: the joint holds the finger's push f_C at the contact, τ = Jᵀ f.
      tau[j] += joint.type == JointType::kPrismatic ? a.dot(contacts[i].f_C)
                                                    : a.cross(contacts[i].p_OC - X_OC.translation()).dot(contacts[i].f_C);
    }
  }
  return tau;
}

/// The pre-grasp and the path from it: the palm in from the retreat with the fingers open,
/// then the fingers closing. Tries the open hand, then half open.
std::optional<CandidateRejection> PlanPregrasp(const PosingContext& ctx, const std::vector<stability::Contact>& contacts,
                                               const std::vector<int>& finger, HandPosture* out) {
  const ArticulatedHand& hand = ctx.hand;
  const Eigen::Vector3d approach = out->X_OP.linear() * hand.approach_P;
  for (double opening : {1.0, 0.5}) {
    Eigen::VectorXd x_open = out->x;
    for (const auto& [k, value] : hand.open) x_open[k] += opening * (value - out->x[k]);
    bool clear = true;
    for (int step = 0; step <= 4 && clear; ++step) {  // the palm moving in, fingers open
      Eigen::Isometry3d X = out->X_OB;
      X.pretranslate(-hand.retreat * (1.0 - step / 4.0) * approach);
      clear = !Collides(ctx, contacts, finger, X, x_open, /*touching=*/false, /*check_self=*/step == 0);
    }
    for (int step = 1; step <= 3 && clear; ++step) {  // the fingers closing
      const Eigen::VectorXd x_step = x_open + step / 4.0 * (out->x - x_open);
      clear = !Collides(ctx, contacts, finger, out->X_OB, x_step, /*touching=*/true, /*check_self=*/true);
    }
    if (!clear) continue;
    out->pregrasp_X_OB = out->X_OB;
    out->pregrasp_X_OB.pretranslate(-hand.retreat * approach);
    out->pregrasp_X_OP = out->pregrasp_X_OB * hand.X_BP;
    out->pregrasp_x = x_open;
    out->pregrasp_q = hand.JointPositions(x_open);
    return std::nullopt;
  }
  return CandidateRejection::kHandPregraspBlocked;
}

}  // namespace

}  // namespace grasp::planner::internal

namespace grasp::planner {

std::vector<PosedLinkMesh> PosedHandMeshes(const ArticulatedHand& hand, const HandPosture& posture, bool pregrasp) {
  std::vector<Eigen::Isometry3d> X_BL;
  hand.LinkPoses(pregrasp ? posture.pregrasp_x : posture.x, &X_BL);
  const Eigen::Isometry3d& X_OB = pregrasp ? posture.pregrasp_X_OB : posture.X_OB;
  std::vector<PosedLinkMesh> out;
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const LinkBody& body : hand.links[l].bodies) {
      PosedLinkMesh& m = out.emplace_back();
      m.link = hand.links[l].name;
      m.mesh = body.shape.triangles();
      const Eigen::Isometry3d X = X_OB * X_BL[l] * body.X_LS;
      for (Eigen::Index v = 0; v < m.mesh.num_vertices(); ++v) m.mesh.V.row(v) = (X * Eigen::Vector3d(m.mesh.V.row(v))).transpose();
    }
  return out;
}

}  // namespace grasp::planner

namespace grasp::planner::internal {

void ReachResidual(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                   const std::vector<int>& finger, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& x,
                   Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const Reach reach(hand, contacts, finger);
  ResidualVector residual;
  ReachJacobian jacobian;
  reach.Evaluate(X_OB, x, &residual, J ? &jacobian : nullptr);
  *r = residual;
  if (J) *J = jacobian;
}

bool SolveReach(const ArticulatedHand& hand, const std::vector<stability::Contact>& contacts,
                const std::vector<int>& finger, Eigen::Isometry3d* X_OB, Eigen::VectorXd* x) {
  return Reach(hand, contacts, finger).Solve(X_OB, x);
}

std::optional<CandidateRejection> HandCollides(const PosingContext& ctx, const std::vector<stability::Contact>& contacts,
                                               const std::vector<int>& finger, const Eigen::Isometry3d& X_OB,
                                               const Eigen::VectorXd& x, bool touching, bool check_self) {
  return Collides(ctx, contacts, finger, X_OB, x, touching, check_self);
}

std::optional<CandidateRejection> PoseHand(const std::vector<stability::Contact>& contacts, const PosingContext& ctx,
                                           HandPosture* out, const ReachStart* first) {
  const ArticulatedHand& hand = ctx.hand;
  if (contacts.size() > hand.fingers.size() || contacts.empty()) return CandidateRejection::kHandUnreachable;
  std::optional<CandidateRejection> furthest = CandidateRejection::kHandUnreachable;
  auto further = [&](CandidateRejection r) {
    if (static_cast<int>(r) > static_cast<int>(*furthest)) furthest = r;
  };
  std::vector<Start> starts;
  if (first) starts.push_back({first->X_OB, first->finger, 0.0});
  for (Start& s : Starts(hand, contacts, ctx.p_ref)) starts.push_back(std::move(s));
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const Start& start = starts[k];
    Eigen::Isometry3d X_OB = start.X_OB;
    Eigen::VectorXd x = first && k == 0 ? first->x : hand.preshape;
    const Reach reach(hand, contacts, start.finger);
    if (!reach.Solve(&X_OB, &x)) continue;
    if (const auto hit = Collides(ctx, contacts, start.finger, X_OB, x, /*touching=*/true, /*check_self=*/true)) {
      further(*hit);
      continue;
    }
    const Eigen::VectorXd tau = JointTorques(hand, contacts, start.finger, X_OB, x);
    bool within_effort = true;
    for (std::size_t j = 0; j < hand.joints.size(); ++j)
      if (hand.joints[j].effort > 0 && std::abs(tau[static_cast<Eigen::Index>(j)]) > hand.joints[j].effort)
        within_effort = false;
    if (!within_effort) {
      further(CandidateRejection::kHandEffortLimit);
      continue;
    }
    HandPosture posture;
    posture.X_OB = X_OB;
    posture.X_OP = X_OB * hand.X_BP;
    posture.x = x;
    posture.q = hand.JointPositions(x);
    posture.finger = start.finger;
    posture.joint_torques = tau;
    std::vector<Eigen::Isometry3d> X_BL;
    hand.LinkPoses(x, &X_BL);
    for (int f : start.finger) posture.fingertip_centres.push_back(X_OB * X_BL[hand.fingers[f].tip_link] * hand.fingers[f].p_LT);
    if (hand.variable_stiffness.size() > 0) {
      const Eigen::Matrix3d R_OB = X_OB.linear();
      const Eigen::Isometry3d X_BO = X_OB.inverse();
      for (std::size_t i = 0; i < contacts.size(); ++i) {
        const Finger& f = hand.fingers[start.finger[i]];
        // Where the spring model's fingertip translates: a sphere's centre, a pad's contact.
        const Eigen::Vector3d p_B = f.kind == TipKind::kSphere ? Eigen::Vector3d(X_BL[f.tip_link] * f.p_LT)
                                                               : Eigen::Vector3d(X_BO * contacts[i].p_OC);
        posture.fingertip_stiffness.push_back(R_OB * hand.FingertipStiffness(start.finger[i], X_BL, p_B) *
                                              R_OB.transpose());
      }
    }
    if (const auto blocked = PlanPregrasp(ctx, contacts, start.finger, &posture)) {
      further(*blocked);
      continue;
    }
    *out = std::move(posture);
    return std::nullopt;
  }
  return furthest;
}

}  // namespace grasp::planner::internal
