#include "stability/grasp_stiffness.h"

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

Matrix6d ForceScaledStiffness::At(double s) const {
  Matrix6d H = K0 + s * K1;
  for (const SlidingTerm& t : sliding) {
    const double sa = s * t.a;
    if (sa == 0.0) continue;  // no preload: the term vanishes (φ = 0)
    H -= (sa * sa / t.Margin(s)) * (t.q * t.q.transpose());
  }
  return H;
}

Matrix6d ForceScaledStiffness::DerivativeAt(double s) const {
  Matrix6d dH = K1;
  for (const SlidingTerm& t : sliding) {
    if (t.a == 0.0) continue;
    const double m = t.Margin(s);
    // d/ds [ -(s a)² / (k - s b) ] = -a² s (2k - s b) / (k - s b)²
    dH -= (t.a * t.a * s * (2.0 * t.k - s * t.b) / (m * m)) * (t.q * t.q.transpose());
  }
  return dH;
}

double ForceScaledStiffness::SlipLimitScale() const {
  double limit = std::numeric_limits<double>::infinity();
  for (const SlidingTerm& t : sliding) {
    if (t.b > 0.0) limit = std::min(limit, t.k / t.b);
  }
  return limit;
}

bool ForceScaledStiffness::SlidingTerm::Holds(double s) const {
  return Margin(s) > kSlipTolerance * (k + std::abs(s * b));
}

bool ForceScaledStiffness::SlipConditionHolds(double s) const {
  for (const SlidingTerm& t : sliding) {
    if (!t.Holds(s)) return false;
  }
  return true;
}

ForceScaledStiffness MakeFrictionlessStiffness(const std::vector<Contact>& contacts,
                                               const Vector3d& p_ref) {
  ForceScaledStiffness H;
  H.sliding.reserve(2 * contacts.size());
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

    // Eq. 19: H_kx = k_x [r_x; c × r_x][r_x; c × r_x]ᵀ.
    H.K0 += s.k_x * Outer(w_x, w_x);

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
    const int index = static_cast<int>(i);
    H.sliding.push_back({kp_b * w_y - tip_b * e_z, f, f * kp_b, s.k_y, index, 1});
    H.sliding.push_back({kp_a * w_z + tip_a * e_y, f, f * kp_a, s.k_z, index, 2});
  }
  return H;
}

ForceScaledStiffness MakeRollingStiffness(const std::vector<Contact>& contacts,
                                          const Vector3d& p_ref) {
  ForceScaledStiffness H;
  for (const Contact& contact : contacts) {
    const SeedContact s = ToSeedContact(contact, p_ref);
    const Vector3d& c = s.c;
    const auto [w_x, w_y, w_z, rho_a, rho_b] = MakeContactBasis(s);

    // Eq. 23: H_kx^r + H_kt^r.
    H.K0 += s.k_x * Outer(w_x, w_x) + s.k_y * Outer(w_y, w_y) + s.k_z * Outer(w_z, w_z);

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

Matrix6d CalcFrictionlessStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref) {
  return MakeFrictionlessStiffness(contacts, p_ref).At(1.0);
}

Matrix6d CalcRollingStiffness(const std::vector<Contact>& contacts, const Vector3d& p_ref) {
  return MakeRollingStiffness(contacts, p_ref).At(1.0);
}

Matrix6d ShiftReferencePoint(const Matrix6d& H_old, const Vector3d& d) {
  Matrix6d T = Matrix6d::Identity();
  T.topRightCorner<3, 3>() = Skew(d);  // δp_old = δp_new + d × δθ
  return T.transpose() * H_old * T;
}

}  // namespace grasp::stability
