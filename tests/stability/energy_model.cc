#include "tests/stability/energy_model.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>

namespace grasp::stability::testing {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

/// The exact local model of one contact (Eqs. 4–7, outward normal convention of ERRATA.md).
struct Local {
  Vector3d c, r_x, r_y, r_z;  // contact point (from Oo) and frame, in O
  double ka, kb, kf;          // curvature along r_z, along r_y, fingertip
  Matrix3d R_f;               // [r_x r_y r_z]
  Matrix3d K;                 // spring stiffness in Σ_f: diag(k_x, k_y, k_z) or R_fᵀ K_C R_f
  Vector3d f;                 // preload in Σ_f: the finger pushes with -R_f f
  Vector3d delta_o;           // K⁻¹ f (Eq. 11)

  explicit Local(const Contact& contact) {
    c = contact.p_OC;
    r_x = contact.nhat_C;
    r_y = contact.d1_C;
    r_z = r_x.cross(r_y);
    kb = contact.kappa1;
    ka = contact.kappa2;
    kf = contact.kappa_f;
    R_f.col(0) = r_x;
    R_f.col(1) = r_y;
    R_f.col(2) = r_z;
    // The general quadratic spring ½ δᵀ K δ: K_C is given in O, so the energy is that of the
    // fingertip centre's displacement in O, written here in Σ_f.
    K = contact.K_C ? Matrix3d(R_f.transpose() * *contact.K_C * R_f) : Matrix3d(contact.k_C.asDiagonal());
    f = -R_f.transpose() * contact.f_C;
    delta_o = K.lu().solve(f);
  }
  // Surface point S(u, v) and its outward normal N(u, v), in O.
  Vector3d S(const Vector2d& u) const {
    return c + u[0] * r_z + u[1] * r_y - 0.5 * (ka * u[0] * u[0] + kb * u[1] * u[1]) * r_x;
  }
  Vector3d S_u(const Vector2d& u) const { return r_z - ka * u[0] * r_x; }
  Vector3d S_v(const Vector2d& u) const { return r_y - kb * u[1] * r_x; }
  Vector3d M(const Vector2d& u) const { return r_x + ka * u[0] * r_z + kb * u[1] * r_y; }
  Vector3d N(const Vector2d& u) const { return M(u).normalized(); }
  Vector3d N_u(const Vector2d& u) const {
    const Vector3d n = N(u), m_u = ka * r_z;
    return (m_u - n * n.dot(m_u)) / M(u).norm();
  }
  Vector3d N_v(const Vector2d& u) const {
    const Vector3d n = N(u), m_v = kb * r_y;
    return (m_v - n * n.dot(m_v)) / M(u).norm();
  }
  // Fingertip centre in O when touching at (u, v) (Eq. 10: c_oi + n_oi / κ_f).
  Vector3d Centre(const Vector2d& u) const { return S(u) + N(u) / kf; }
  // Eq. 12, one contact, less its constant ½ δ_oᵀ K δ_o (with K δ_o = f): that constant is
  // large for a soft, preloaded spring, and subtracting it in the differences would cost digits.
  double Energy(const Vector3d& delta) const { return f.dot(delta) + 0.5 * delta.dot(K * delta); }
};

struct Motion {  // q ↦ p_ref + x + R (q - p_ref)
  Vector3d p_ref, x;
  Matrix3d R;
  Motion(const Vector3d& p, const Vector6d& eps) : p_ref(p), x(eps.head<3>()) {
    const Vector3d theta = eps.tail<3>();
    const double angle = theta.norm();
    R = angle > 0.0 ? Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix()
                    : Matrix3d::Identity();
  }
  Vector3d Point(const Vector3d& q) const { return p_ref + x + R * (q - p_ref); }
};

/// Newton on a 2-vector equation with a central-difference Jacobian.
Vector2d SolveNewton(const std::function<Vector2d(const Vector2d&)>& h, double step) {
  Vector2d u = Vector2d::Zero();
  for (int iter = 0; iter < 60; ++iter) {
    const Vector2d r = h(u);
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      Vector2d du = Vector2d::Zero();
      du[j] = step;
      J.col(j) = (h(u + du) - h(u - du)) / (2.0 * step);
    }
    const Vector2d delta = J.fullPivLu().solve(r);
    u -= delta;
    if (delta.norm() < 1e-17) break;
  }
  return u;
}

double SolveFrictionless(const Local& k, const Motion& m) {
  const Vector3d x_f0 = k.Centre(Vector2d::Zero());
  auto delta = [&](const Vector2d& u) { return Vector3d(k.R_f.transpose() * (m.Point(k.Centre(u)) - x_f0)); };
  // Eq. 15: the spring force is normal to the surface at the current contact.
  auto h = [&](const Vector2d& u) {
    const Vector3d force = k.R_f * (k.f + k.K * delta(u));
    return Vector2d((m.R * k.S_u(u)).dot(force), (m.R * k.S_v(u)).dot(force));
  };
  return k.Energy(delta(SolveNewton(h, 1e-7)));
}

double SolveNormalSpring(const Local& k, const Motion& m) {
  const Vector3d x_f0 = k.Centre(Vector2d::Zero());
  auto delta = [&](const Vector2d& u) { return Vector3d(k.R_f.transpose() * (m.Point(k.Centre(u)) - x_f0)); };
  auto h = [&](const Vector2d& u) {
    const Vector3d d = delta(u);
    return Vector2d(d.y(), d.z());
  };
  const double d_x = delta(SolveNewton(h, 1e-7)).x();
  return k.f.x() * d_x + 0.5 * k.K(0, 0) * d_x * d_x;  // Eq. 12 less a constant, 1D spring
}

/// du/dt of pure rolling: (κ_f S_u + N_u) u̇ + (κ_f S_v + N_v) v̇ = -Ω × N, Ω body rate.
Vector2d RollingRate(const Local& k, const Vector2d& u, const Vector3d& omega) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = k.kf * k.S_u(u) + k.N_u(u);
  A.col(1) = k.kf * k.S_v(u) + k.N_v(u);
  const Vector3d rhs = -omega.cross(k.N(u));
  return A.colPivHouseholderQr().solve(rhs);
}

using EnergyFn = std::function<double(const Vector6d&)>;

Matrix6d FiniteDifferenceHessian(const EnergyFn& U, double L) {
  Vector6d scale;
  scale << 1, 1, 1, 1.0 / L, 1.0 / L, 1.0 / L;
  auto H_at = [&](double h) {
    Matrix6d H;
    const double U0 = U(Vector6d::Zero());
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) {
        Vector6d a = Vector6d::Zero(), b = Vector6d::Zero();
        a[i] = h * scale[i];
        b[j] = h * scale[j];
        double value;
        if (i == j) {
          value = (U(a) - 2.0 * U0 + U(-a)) / (a[i] * a[i]);
        } else {
          value = (U(a + b) - U(a - b) - U(b - a) + U(-a - b)) / (4.0 * a[i] * b[j]);
        }
        H(i, j) = H(j, i) = value;
      }
    }
    return H;
  };
  // 5e-5 L balances truncation (which grows as a slip margin of Eq. 21 shrinks: at 2e-4 L a
  // 1.6% margin gave 9e-6) against rounding in Eq. 12 (1e-7 at 1e-5 L).
  const double h = 5e-5 * L;
  return (4.0 * H_at(0.5 * h) - H_at(h)) / 3.0;  // Richardson: O(h⁴)
}

/// -F · (point(ε) - point(0)): the work a constant force does on a body-fixed point.
double LoadEnergy(const std::optional<ExternalLoad>& load, const Motion& m) {
  if (!load) return 0.0;
  return -load->force.dot(m.Point(load->point) - load->point);
}

}  // namespace

double FrictionlessEnergy(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                          const Vector6d& eps, const std::optional<ExternalLoad>& load) {
  const Motion m(p_ref, eps);
  double U = LoadEnergy(load, m);
  for (const Contact& c : contacts) U += SolveFrictionless(Local(c), m);
  return U;
}

double NormalSpringEnergy(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                          const Vector6d& eps) {
  const Motion m(p_ref, eps);
  double U = 0.0;
  for (const Contact& c : contacts) U += SolveNormalSpring(Local(c), m);
  return U;
}

double RollingEnergy(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                     const Vector6d& e, double t, const std::optional<ExternalLoad>& load) {
  constexpr int kSteps = 100;
  const Vector3d omega = e.tail<3>();  // R(t) = exp(t [ω×]): the body rate is ω throughout
  const Motion m(p_ref, t * e);
  double U = LoadEnergy(load, m);
  for (const Contact& contact : contacts) {
    const Local k(contact);
    Vector2d u = Vector2d::Zero();
    const double dt = t / kSteps;
    for (int s = 0; s < kSteps; ++s) {  // RK4
      const Vector2d k1 = RollingRate(k, u, omega);
      const Vector2d k2 = RollingRate(k, u + 0.5 * dt * k1, omega);
      const Vector2d k3 = RollingRate(k, u + 0.5 * dt * k2, omega);
      const Vector2d k4 = RollingRate(k, u + dt * k3, omega);
      u += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    const Vector3d delta = k.R_f.transpose() * (m.Point(k.Centre(u)) - k.Centre(Vector2d::Zero()));
    U += k.Energy(delta);
  }
  return U;
}

Matrix6d NumericalFrictionlessHessian(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                      double L, const std::optional<ExternalLoad>& load) {
  return FiniteDifferenceHessian(
      [&](const Vector6d& eps) { return FrictionlessEnergy(contacts, p_ref, eps, load); }, L);
}

Matrix6d NumericalNormalSpringHessian(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                      double L) {
  return FiniteDifferenceHessian(
      [&](const Vector6d& eps) { return NormalSpringEnergy(contacts, p_ref, eps); }, L);
}

Matrix6d NumericalRollingHessian(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                 double L, const std::optional<ExternalLoad>& load) {
  Vector6d scale;
  scale << 1, 1, 1, 1.0 / L, 1.0 / L, 1.0 / L;
  // d²U/dt² along ε = t e, Richardson-extrapolated central differences.
  auto curvature = [&](const Vector6d& e) {
    auto second = [&](double h) {
      return (RollingEnergy(contacts, p_ref, e, h, load) - 2.0 * RollingEnergy(contacts, p_ref, e, 0.0, load) +
              RollingEnergy(contacts, p_ref, e, -h, load)) / (h * h);
    };
    const double h = 2e-4 * L;
    return (4.0 * second(0.5 * h) - second(h)) / 3.0;
  };
  Vector6d q;
  for (int i = 0; i < 6; ++i) q[i] = curvature(scale[i] * Vector6d::Unit(i));
  Matrix6d H;
  for (int i = 0; i < 6; ++i) {
    H(i, i) = q[i] / (scale[i] * scale[i]);
    for (int j = i + 1; j < 6; ++j) {
      const double qij = curvature(scale[i] * Vector6d::Unit(i) + scale[j] * Vector6d::Unit(j));
      H(i, j) = H(j, i) = 0.5 * (qij - q[i] - q[j]) / (scale[i] * scale[j]);
    }
  }
  return H;
}

double ScaledRelativeDifference(const Matrix6d& A, const Matrix6d& B, double L) {
  Vector6d d;
  d << 1, 1, 1, 1.0 / L, 1.0 / L, 1.0 / L;
  const Matrix6d A_L = d.asDiagonal() * A * d.asDiagonal();
  const Matrix6d B_L = d.asDiagonal() * B * d.asDiagonal();
  return (A_L - B_L).cwiseAbs().maxCoeff() / B_L.cwiseAbs().maxCoeff();
}

}  // namespace grasp::stability::testing
