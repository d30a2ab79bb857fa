#include "tests/stability/random_grasps.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

namespace grasp::stability::testing {
namespace {

using Eigen::Vector3d;

Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector3d v;
  do { v = Vector3d(g(rng), g(rng), g(rng)); } while (v.norm() < 1e-3);
  return v.normalized();
}

double Uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

/// Any unit vector perpendicular to n.
Vector3d RandomTangent(std::mt19937_64& rng, const Vector3d& n) {
  Vector3d t;
  do { t = RandomUnit(rng); t -= t.dot(n) * n; } while (t.norm() < 1e-2);
  return t.normalized();
}

/// A random rotation.
Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

/// A coupled stiffness in Σ_f (N/m) of the given kind.
Eigen::Matrix3d RandomStiffness(std::mt19937_64& rng, Coupling coupling) {
  const Eigen::Matrix3d R = RandomRotation(rng);
  switch (coupling) {
    case Coupling::kRandom:
      return R * Vector3d(Uniform(rng, 200, 2000), Uniform(rng, 200, 2000), Uniform(rng, 200, 2000)).asDiagonal() *
             R.transpose();
    case Coupling::kStrong:
      return R * Vector3d(30.0, Uniform(rng, 300, 1000), 3000.0).asDiagonal() * R.transpose();
    case Coupling::kJacobian: {
      // A planar-ish finger of 4 joints: J's columns are z_j × (tip - joint_j), random.
      Eigen::Matrix<double, 3, 4> J;
      for (int j = 0; j < 4; ++j) J.col(j) = RandomUnit(rng).cross(Uniform(rng, 0.02, 0.06) * RandomUnit(rng));
      Eigen::Vector4d k_q;
      for (int j = 0; j < 4; ++j) k_q[j] = Uniform(rng, 0.3, 3.0);
      const Eigen::Matrix3d compliance = J * k_q.cwiseInverse().asDiagonal() * J.transpose();
      return compliance.inverse();
    }
    case Coupling::kSeedSprings: break;
  }
  return Eigen::Matrix3d::Identity();
}

}  // namespace

std::vector<Contact> RandomEquilibriumGrasp(std::mt19937_64& rng, const RandomGraspOptions& o) {
  const int n = o.contacts;
  std::vector<Vector3d> F(n), c(n);
  for (;;) {
    // Forces: n-1 random, the last closes the force polygon.
    Vector3d sum = Vector3d::Zero();
    for (int i = 0; i + 1 < n; ++i) {
      F[i] = Uniform(rng, 1.0, 10.0) * RandomUnit(rng);
      sum += F[i];
    }
    F[n - 1] = -sum;
    if (F[n - 1].norm() < 1.0) continue;
    // Points: random, then c_{n-2} moved so that the moment left for the last contact is
    // perpendicular to its force, which the last point's position can then balance.
    for (int i = 0; i + 1 < n; ++i) c[i] = 0.05 * RandomUnit(rng) * Uniform(rng, 0.3, 1.0);
    if (n == 2) {
      // A pinch: the object lies between the fingers, along the line of the forces.
      c[1] = c[0] + Uniform(rng, 0.03, 0.1) * F[0].normalized();
    } else {
      const Vector3d axis = F[n - 2].cross(F[n - 1]);
      if (axis.norm() < 0.5) continue;
      double residual = 0.0;
      for (int i = 0; i + 1 < n; ++i) residual += c[i].dot(F[i].cross(F[n - 1]));
      c[n - 2] -= residual * axis / axis.squaredNorm();
      Vector3d M = Vector3d::Zero();
      for (int i = 0; i + 1 < n; ++i) M -= c[i].cross(F[i]);
      c[n - 1] = F[n - 1].cross(M) / F[n - 1].squaredNorm() +
                 Uniform(rng, -0.02, 0.02) * F[n - 1].normalized();
    }
    bool small = true;
    for (int i = 0; i < n; ++i) small = small && c[i].norm() < 0.12;
    if (small) break;
  }

  std::vector<Contact> contacts(n);
  for (int i = 0; i < n; ++i) {
    Contact& k = contacts[i];
    k.p_OC = c[i];
    k.f_C = F[i];
    Vector3d normal = -F[i].normalized();
    if (o.max_force_tilt > 0.0) {
      const Vector3d axis = RandomTangent(rng, normal);
      normal = Eigen::AngleAxisd(Uniform(rng, 0.2, 1.0) * o.max_force_tilt, axis) * normal;
    }
    k.nhat_C = normal;
    k.d1_C = RandomTangent(rng, normal);

    const bool cup = o.fingertip == Fingertip::kCup ||
                     (o.fingertip == Fingertip::kMixed && Uniform(rng, 0, 1) < 0.5);
    k.kappa_f = cup ? -Uniform(rng, 8.0, 25.0) : Uniform(rng, 50.0, 150.0);
    auto curvature = [&]() {
      const bool concave = !cup && (o.surface == Surface::kConcave ||
                                    (o.surface == Surface::kMixed && Uniform(rng, 0, 1) < 0.5));
      // A cup only fits a convex surface more curved than itself; a sphere fits a concave
      // surface only if it is more curved than the surface.
      if (cup) return -k.kappa_f + Uniform(rng, 10.0, 60.0);
      return concave ? -Uniform(rng, 5.0, 0.6 * k.kappa_f) : Uniform(rng, 0.0, 60.0);
    };
    k.kappa1 = curvature();
    k.kappa2 = curvature();

    const double f_x = -F[i].dot(normal);
    k.k_C[0] = Uniform(rng, 200.0, 2000.0);
    for (int j = 1; j <= 2; ++j) {
      const double kappa = j == 1 ? k.kappa1 : k.kappa2;
      const double kp = kappa * k.kappa_f / (kappa + k.kappa_f);  // κ' of Eq. 21
      const double floor = o.slip_stable ? std::max(0.0, 1.5 * f_x * kp) : 0.0;
      k.k_C[j] = floor + Uniform(rng, 100.0, 1000.0);
    }
    if (o.coupling != Coupling::kSeedSprings) {
      Eigen::Matrix3d R_f;
      R_f << normal, k.d1_C, normal.cross(k.d1_C);
      Eigen::Matrix3d K = RandomStiffness(rng, o.coupling);  // in Σ_f
      if (o.slip_stable) {
        // Stiffen the tangential block until k_tt - f_x diag(κ') keeps a margin (Eq. 21).
        const auto kp = [&](double kappa) { return kappa * k.kappa_f / (kappa + k.kappa_f); };
        Eigen::Matrix2d M = K.bottomRightCorner<2, 2>();
        M(0, 0) -= f_x * kp(k.kappa1);
        M(1, 1) -= f_x * kp(k.kappa2);
        const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M).eigenvalues()[0];
        const double floor = 0.2 * K.diagonal().maxCoeff();
        if (lowest < floor) K.bottomRightCorner<2, 2>() += (floor - lowest) * Eigen::Matrix2d::Identity();
      }
      k.K_C = R_f * K * R_f.transpose();
    }
  }
  return contacts;
}

std::vector<Contact> MakeSymmetricExample(const SymmetricExample& e) {
  std::vector<Contact> contacts;
  for (int i = 0; i < 3; ++i) {
    const double theta = 2.0 * M_PI * i / 3.0;
    Contact k;
    k.nhat_C = Vector3d(std::cos(theta), std::sin(theta), 0.0);  // r_x
    k.d1_C = Vector3d(-std::sin(theta), std::cos(theta), 0.0);   // r_y
    k.p_OC = e.l_c * k.nhat_C;
    k.kappa1 = e.kappa_b;  // along r_y
    k.kappa2 = e.kappa_a;  // along r_z
    k.kappa_f = e.kappa_f;
    k.k_C = Vector3d(e.k_x, e.k_y, e.k_z);
    k.f_C = -e.f_x * k.nhat_C;
    contacts.push_back(k);
  }
  return contacts;
}

}  // namespace grasp::stability::testing
