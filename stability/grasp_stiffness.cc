#include "stability/grasp_stiffness.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace grasp::stability {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector6d Stack(const Vector3d& top, const Vector3d& bottom) {
  Vector6d v;
  v << top, bottom;
  return v;
}

Matrix6d Outer(const Vector6d& a, const Vector6d& b) { return a * b.transpose(); }

/// What both models need of one contact, independent of its force: the unit twists
/// w = [r; c × r] of Eqs. 19, 20 and 23 for each axis of Σ_fi, and the relative radii.
struct ContactBasis {
  Vector6d w_x, w_y, w_z;
  double rho_a;  ///< 1 / (κ_a + κ_f): relative radius along r_z (m).
  double rho_b;  ///< 1 / (κ_b + κ_f): relative radius along r_y (m).
};

ContactBasis MakeContactBasis(const SeedContact& s) {
  return {Stack(s.r_x, s.c.cross(s.r_x)), Stack(s.r_y, s.c.cross(s.r_y)), Stack(s.r_z, s.c.cross(s.r_z)),
          1.0 / (s.kappa_a + s.kappa_f), 1.0 / (s.kappa_b + s.kappa_f)};
}

Matrix6d SymOuter(const Vector6d& a, const Vector6d& b) { return a * b.transpose() + b * a.transpose(); }

/// ½ (c rᵀ + r cᵀ) - (cᵀ r) I: the rotation block of H_f^r in Eq. 23, per unit force along r.
Matrix3d RollingForceBlock(const Vector3d& c, const Vector3d& r) {
  return 0.5 * (c * r.transpose() + r * c.transpose()) - c.dot(r) * Matrix3d::Identity();
}

}  // namespace

Eigen::Matrix3d Skew(const Vector3d& v) {
  Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix2d ForceScaledStiffness::SlidingTerm::Margin(double s) const {
  Eigen::Matrix2d m = k;
  m(0, 0) = Margin(s, 0);
  m(1, 1) = Margin(s, 1);
  return m;
}

double ForceScaledStiffness::SlidingTerm::MinMargin(double s) const {
  if (!coupled) return std::min(Margin(s, 0), Margin(s, 1));
  const Eigen::Matrix2d m = Margin(s);
  const double mean = 0.5 * (m(0, 0) + m(1, 1)), half = 0.5 * (m(0, 0) - m(1, 1));
  return mean - std::hypot(half, m(0, 1));
}

bool ForceScaledStiffness::SlidingTerm::Holds(double s) const {
  if (!coupled) {
    for (int j = 0; j < 2; ++j) {
      if (!(Margin(s, j) > kSlipTolerance * (k(j, j) + std::abs(b0[j] + s * b[j])))) return false;
    }
    return true;
  }
  const double k_max = 0.5 * (k(0, 0) + k(1, 1)) + std::hypot(0.5 * (k(0, 0) - k(1, 1)), k(0, 1));
  const double b_max = std::max(std::abs(b0[0] + s * b[0]), std::abs(b0[1] + s * b[1]));
  return MinMargin(s) > kSlipTolerance * (k_max + b_max);
}

bool ForceScaledStiffness::SlidingTerm::Finite(double s) const {
  if (a0 + s * a == 0.0) return true;  // no preload: the term vanishes
  if (!coupled) return Margin(s, 0) != 0.0 && Margin(s, 1) != 0.0;
  return Margin(s).determinant() != 0.0;
}

double ForceScaledStiffness::SlidingTerm::UpperScale() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!coupled) {
    double limit = kInf;
    for (int j = 0; j < 2; ++j) {
      if (b[j] > 0.0) limit = std::min(limit, (k(j, j) - b0[j]) / b[j]);
    }
    return limit;
  }
  // M(s) = A - s B with B = diag(b) is positive definite on one interval of s (a convex set);
  // its ends are roots of det M(s) = b1 b2 s² - (A11 b2 + A22 b1) s + det A.
  const Eigen::Matrix2d A = Margin(0.0);
  const double qa = b[0] * b[1], qb = -(A(0, 0) * b[1] + A(1, 1) * b[0]), qc = A.determinant();
  std::vector<double> roots;
  if (qa != 0.0) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0.0) {
      const double r = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      if (r != 0.0) roots.push_back(r / qa);
      roots.push_back(r != 0.0 ? qc / r : 0.0);
    }
  } else if (qb != 0.0) {
    roots.push_back(-qc / qb);
  }
  std::sort(roots.begin(), roots.end());
  // The upper end of the positive-definite interval: the first root above a definite point.
  auto definite = [&](double s) {
    const Eigen::Matrix2d m = Margin(s);
    return m(0, 0) > 0.0 && m.determinant() > 0.0;
  };
  std::vector<double> ends = roots;
  ends.push_back(kInf);
  double below = -kInf;
  for (double end : ends) {
    const double probe = std::isinf(below) ? (std::isinf(end) ? 0.0 : end - 1.0 - std::abs(end))
                                           : (std::isinf(end) ? below + 1.0 + std::abs(below) : 0.5 * (below + end));
    if (definite(probe)) return end;
    below = end;
  }
  return -kInf;  // never positive definite
}

Matrix6d ForceScaledStiffness::At(double s) const {
  Matrix6d H = K0 + s * K1;
  for (const SlidingTerm& t : sliding) {
    const double sa = s * t.a + t.a0;
    if (sa == 0.0) continue;  // no preload: the term vanishes
    if (!t.coupled) {
      for (int j = 0; j < 2; ++j) H -= (sa * sa / t.Margin(s, j)) * (t.q.col(j) * t.q.col(j).transpose());
    } else {
      // A² Q M⁻¹ Qᵀ with the 2×2 inverse written out: Σ_ab (M⁻¹)_ab q_a q_bᵀ.
      const Eigen::Matrix2d m = t.Margin(s);
      const double f = sa * sa / m.determinant();
      const auto q0 = t.q.col(0), q1 = t.q.col(1);
      H -= f * (m(1, 1) * q0 * q0.transpose() + m(0, 0) * q1 * q1.transpose() -
                m(0, 1) * (q0 * q1.transpose() + q1 * q0.transpose()));
    }
  }
  return H;
}

Matrix6d ForceScaledStiffness::DerivativeAt(double s) const {
  Matrix6d dH = K1;
  for (const SlidingTerm& t : sliding) {
    const double A = s * t.a + t.a0;
    if (A == 0.0 && t.a == 0.0) continue;
    // d/ds [ -A² Q M⁻¹ Qᵀ ] = -2 A a Q M⁻¹ Qᵀ - A² Q M⁻¹ diag(b) M⁻¹ Qᵀ   (dM/ds = -diag(b)).
    const Eigen::Matrix2d M_inv = t.Margin(s).inverse();
    const Eigen::Matrix2d d = 2.0 * A * t.a * M_inv + A * A * (M_inv * t.b.asDiagonal() * M_inv);
    dH -= t.q * d * t.q.transpose();
  }
  return dH;
}

double ForceScaledStiffness::SlipLimitScale() const {
  double limit = std::numeric_limits<double>::infinity();
  for (const SlidingTerm& t : sliding) limit = std::min(limit, t.UpperScale());
  return limit;
}

bool ForceScaledStiffness::SlipConditionHolds(double s) const {
  for (const SlidingTerm& t : sliding) {
    if (!t.Holds(s)) return false;
  }
  return true;
}

namespace {

/// H^s(s) of the contacts' own forces (no load): Eqs. 16–20, generalised to a coupled K.
ForceScaledStiffness FrictionlessOfForces(const std::vector<Contact>& contacts, const Vector3d& p_ref) {
  ForceScaledStiffness H;
  H.sliding.reserve(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const SeedContact s = ToSeedContact(contacts[i], p_ref);
    const Vector3d& c = s.c;
    const auto [w_x, w_y, w_z, rho_a, rho_b] = MakeContactBasis(s);
    const Vector6d e_y = Stack(Vector3d::Zero(), s.r_y);
    const Vector6d e_z = Stack(Vector3d::Zero(), s.r_z);
    // κ_f/(κ + κ_f) and κ/(κ + κ_f) are the fingertip's and the object's shares of the
    // relative curvature; forming κ' from them cannot overflow for a point-like fingertip.
    const double tip_a = s.kappa_f * rho_a, tip_b = s.kappa_f * rho_b;
    const double obj_a = s.kappa_a * rho_a, obj_b = s.kappa_b * rho_b;
    const double kp_a = s.kappa_a * tip_a;  // κ'_a = κ_a κ_f / (κ_a + κ_f)
    const double kp_b = s.kappa_b * tip_b;
    const double f = s.f_x;

    // Eq. 19: H_kx = k_x [r_x; c × r_x][r_x; c × r_x]ᵀ. With a coupled K the tip slides
    // freely under the tangential springs, by β = k_tt⁻¹ k_tn per unit normal displacement,
    // which leaves k_eff = k_xx - k_tnᵀ β = 1 / (K⁻¹)_xx along the normal.
    Eigen::Vector2d beta = Eigen::Vector2d::Zero();
    double k_normal = s.k_x;
    if (s.coupled) {
      const Eigen::Matrix2d k_tt = s.K.bottomRightCorner<2, 2>();
      const Eigen::Vector2d k_tn = s.K.bottomLeftCorner<2, 1>();
      const double det = k_tt.determinant();  // > 0: K is positive definite
      beta = Eigen::Vector2d(k_tt(1, 1) * k_tn[0] - k_tt(0, 1) * k_tn[1], k_tt(0, 0) * k_tn[1] - k_tt(1, 0) * k_tn[0]) / det;
      k_normal = s.K(0, 0) - k_tn.dot(beta);
    }
    H.K0 += k_normal * Outer(w_x, w_x);

    // Eq. 17: H_f = f_x [0, [r_x×]ᵀ; [r_x×], ½([c×][r_x×]ᵀ + [r_x×][c×]ᵀ)].
    const Matrix3d R_x = Skew(s.r_x);
    H.K1.topRightCorner<3, 3>() += f * R_x.transpose();
    H.K1.bottomLeftCorner<3, 3>() += f * R_x;
    H.K1.bottomRightCorner<3, 3>() +=
        f * 0.5 * (Skew(c) * R_x.transpose() + R_x * Skew(c).transpose());

    // Eq. 18 with its vectors [r_y; c × r_y + r_z/κ_f] = w_y + e_z/κ_f and
    // [r_z; c × r_z - r_y/κ_f] = w_z - e_y/κ_f, expanded so that the 1/κ_f² parts cancel
    // against the last term f_x/κ_f (r_y r_yᵀ + r_z r_zᵀ):
    H.K1 += f * (-kp_b * Outer(w_y, w_y) - obj_b * SymOuter(e_z, w_y) + rho_b * Outer(e_z, e_z));
    H.K1 += f * (-kp_a * Outer(w_z, w_z) + obj_a * SymOuter(e_y, w_z) + rho_a * Outer(e_y, e_y));

    // Eq. 20 with the vectors of Appendix A, [r_y; c × r_y - r_z/κ_b] and
    // [r_z; c × r_z + r_y/κ_a], multiplied through by κ'.
    ForceScaledStiffness::SlidingTerm t;
    t.q.col(0) = kp_b * w_y - tip_b * e_z;
    t.q.col(1) = kp_a * w_z + tip_a * e_y;
    t.a = f;
    t.b = Eigen::Vector2d(f * kp_b, f * kp_a);
    t.k = s.K.bottomRightCorner<2, 2>();
    t.contact = static_cast<int>(i);
    if (s.coupled) {
      // A normal displacement also loads the tangential springs, so the tip slides by
      // β = k_tt⁻¹ k_tn per unit of it: each sliding direction's twist gains β_j w_x, and the
      // force terms gain their cross terms (docs/stability-model.md).
      t.coupled = true;
      const Eigen::Vector2d kp(kp_b, kp_a);
      // K1 -= f Σ_j [β_j (w_x q_jᵀ + q_j w_xᵀ) + κ'_j β_j² w_x w_xᵀ], summed over j first.
      const Vector6d q_beta = beta[0] * t.q.col(0) + beta[1] * t.q.col(1);
      const double kp_beta2 = kp[0] * beta[0] * beta[0] + kp[1] * beta[1] * beta[1];
      H.K1 -= f * (SymOuter(w_x, q_beta) + kp_beta2 * Outer(w_x, w_x));
      for (int j = 0; j < 2; ++j) t.q.col(j) += beta[j] * kp[j] * w_x;
    }
    H.sliding.push_back(t);
  }
  return H;
}

/// H^r(s) of the contacts' own forces (no load): Eq. 23, generalised to a coupled K.
ForceScaledStiffness RollingOfForces(const std::vector<Contact>& contacts, const Vector3d& p_ref) {
  ForceScaledStiffness H;
  for (const Contact& contact : contacts) {
    const SeedContact s = ToSeedContact(contact, p_ref);
    const Vector3d& c = s.c;
    const auto [w_x, w_y, w_z, rho_a, rho_b] = MakeContactBasis(s);

    // Eq. 23: H_kx^r + H_kt^r, the springs of the rolling tip, whose centre moves as the
    // contact point: δx = W ε with W's rows w_xᵀ, w_yᵀ, w_zᵀ in Σ_f, so Wᵀ K W.
    if (!s.coupled) {
      H.K0 += s.k_x * Outer(w_x, w_x) + s.k_y * Outer(w_y, w_y) + s.k_z * Outer(w_z, w_z);
    } else {
      Eigen::Matrix<double, 3, 6> W;
      W << w_x.transpose(), w_y.transpose(), w_z.transpose();
      H.K0 += W.transpose() * s.K * W;
    }

    // Eq. 23: H_f^r + H_c^r, rotation block only.
    Matrix3d B = s.f_x * RollingForceBlock(c, s.r_x) + s.f_y * RollingForceBlock(c, s.r_y) +
                 s.f_z * RollingForceBlock(c, s.r_z);
    B += s.f_x * (rho_a * s.r_y * s.r_y.transpose() + rho_b * s.r_z * s.r_z.transpose());
    B -= s.f_y * 0.5 * rho_a * (s.r_x * s.r_y.transpose() + s.r_y * s.r_x.transpose());
    B -= s.f_z * 0.5 * rho_b * (s.r_x * s.r_z.transpose() + s.r_z * s.r_x.transpose());
    H.K1.bottomRightCorner<3, 3>() += B;
  }
  return H;
}

std::vector<Contact> WithForces(std::vector<Contact> contacts, const std::vector<Vector3d>& f_C) {
  for (std::size_t i = 0; i < contacts.size(); ++i) contacts[i].f_C = f_C[i];
  return contacts;
}

/// H(s) with f_i(s) = f0_i + s f1_i, from the same model built for f0 (`of_load`) and for f1
/// (`of_grip`): H is linear in the forces except for the sliding terms, whose preloads add.
ForceScaledStiffness Combine(const ForceScaledStiffness& of_load, const ForceScaledStiffness& of_grip,
                             const Matrix6d& load_term) {
  ForceScaledStiffness H = of_grip;
  H.K0 = of_load.K0 + of_load.K1 + load_term;
  for (std::size_t i = 0; i < H.sliding.size(); ++i) {
    H.sliding[i].a0 = of_load.sliding[i].a;
    H.sliding[i].b0 = of_load.sliding[i].b;
  }
  return H;
}

}  // namespace

Vector6d LoadWrench(const ExternalLoad& load, const Vector3d& p_ref) {
  return Stack(load.force, (load.point - p_ref).cross(load.force));
}

Matrix6d CalcLoadStiffness(const ExternalLoad& load, const Vector3d& p_ref) {
  Matrix6d H = Matrix6d::Zero();
  // -F · (point(ε) - point(0)) to second order is -F · ½ δθ × (δθ × d).
  H.bottomRightCorner<3, 3>() = RollingForceBlock(load.point - p_ref, -load.force);
  return H;
}

ForceSplit SplitContactForces(const std::vector<Contact>& contacts, const ExternalLoad& load,
                              const Vector3d& p_ref, bool normal_only) {
  const int n = static_cast<int>(contacts.size());
  const int per = normal_only ? 1 : 3;
  // G x = -W: the load share's net force and moment cancel the load. Moments are divided by
  // the contacts' RMS distance so that both rows weigh alike; the least-squares smallest x.
  double L2 = 0.0;
  for (const Contact& c : contacts) L2 += (c.p_OC - p_ref).squaredNorm() / n;
  const double L = L2 > 0.0 ? std::sqrt(L2) : 1.0;
  Eigen::MatrixXd G(6, per * n);
  for (int i = 0; i < n; ++i) {
    const Vector3d c = contacts[i].p_OC - p_ref;
    if (normal_only) {
      const Vector3d f = -contacts[i].nhat_C;  // unit pressing force
      G.col(i) << f, c.cross(f) / L;
    } else {
      G.block<3, 3>(0, 3 * i).setIdentity();
      G.block<3, 3>(3, 3 * i) = Skew(c) / L;
    }
  }
  Vector6d W = LoadWrench(load, p_ref);
  W.tail<3>() /= L;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(G);
  cod.setThreshold(1e-12);
  const Eigen::VectorXd x = cod.solve(Eigen::VectorXd(-W));
  ForceSplit split;
  split.load_share.resize(n);
  split.internal.resize(n);
  for (int i = 0; i < n; ++i) {
    split.load_share[i] = normal_only ? Vector3d(-x[i] * contacts[i].nhat_C) : Vector3d(x.segment<3>(3 * i));
    split.internal[i] = contacts[i].f_C - split.load_share[i];
  }
  return split;
}

namespace {

using ModelOfForces = ForceScaledStiffness (*)(const std::vector<Contact>&, const Vector3d&);

/// A model with a load: built for the load share and for the grip share of the forces
/// (SplitContactForces()), combined, and the load's own term added.
ForceScaledStiffness WithLoad(ModelOfForces model, const std::vector<Contact>& contacts, const Vector3d& p_ref,
                              const std::optional<ExternalLoad>& load, bool normal_only) {
  if (!load) return model(contacts, p_ref);
  const ForceSplit split = SplitContactForces(contacts, *load, p_ref, normal_only);
  return Combine(model(WithForces(contacts, split.load_share), p_ref), model(WithForces(contacts, split.internal), p_ref),
                 CalcLoadStiffness(*load, p_ref));
}

/// A model at the given forces (s = 1): no split is needed, only the load's own term.
Matrix6d AtGivenForces(ModelOfForces model, const std::vector<Contact>& contacts, const Vector3d& p_ref,
                       const std::optional<ExternalLoad>& load) {
  Matrix6d H = model(contacts, p_ref).At(1.0);
  if (load) H += CalcLoadStiffness(*load, p_ref);
  return H;
}

}  // namespace

ForceScaledStiffness MakeFrictionlessStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                               const std::optional<ExternalLoad>& load) {
  return WithLoad(FrictionlessOfForces, contacts, p_ref, load, /*normal_only=*/true);
}

ForceScaledStiffness MakeRollingStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                          const std::optional<ExternalLoad>& load) {
  return WithLoad(RollingOfForces, contacts, p_ref, load, /*normal_only=*/false);
}

Matrix6d CalcFrictionlessStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                   const std::optional<ExternalLoad>& load) {
  return AtGivenForces(FrictionlessOfForces, contacts, p_ref, load);
}

Matrix6d CalcRollingStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                              const std::optional<ExternalLoad>& load) {
  return AtGivenForces(RollingOfForces, contacts, p_ref, load);
}

Matrix6d ShiftReferencePoint(const Matrix6d& H_old, const Vector3d& d) {
  Matrix6d T = Matrix6d::Identity();
  T.topRightCorner<3, 3>() = Skew(d);  // δp_old = δp_new + d × δθ
  return T.transpose() * H_old * T;
}

}  // namespace grasp::stability
