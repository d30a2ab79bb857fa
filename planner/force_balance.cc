#include "planner/force_balance.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "stability/grasp_stiffness.h"

namespace grasp::planner {

std::optional<BalancedForces> BalanceForces(const std::vector<Eigen::Vector3d>& p_OC,
                                            const std::vector<Eigen::Vector3d>& nhat_C,
                                            const Eigen::Vector3d& p_ref, double L, double grip_force,
                                            double min_share) {
  const int n = static_cast<int>(p_OC.size());
  // Step 1: nearly balancing normal magnitudes, closest to equal.
  Eigen::MatrixXd G(6, n);
  for (int i = 0; i < n; ++i) {
    G.block<3, 1>(0, i) = nhat_C[i];
    G.block<3, 1>(3, i) = (p_OC[i] - p_ref).cross(nhat_C[i]) / L;
  }
  const Eigen::MatrixXd M = G.transpose() * G;
  const double rho = 0.01 * M.trace() / n;
  Eigen::MatrixXd regularised = M;
  regularised.diagonal().array() += rho;
  Eigen::VectorXd phi = regularised.ldlt().solve(Eigen::VectorXd::Constant(n, rho * grip_force));
  if (!phi.allFinite() || phi.minCoeff() <= 0) return std::nullopt;

  // Step 2: project f = -φ n onto {A f = 0}, A = [I ... I; [c_1×] ... [c_n×]] (6 × 3n).
  Eigen::MatrixXd A(6, 3 * n);
  Eigen::VectorXd f(3 * n);
  for (int i = 0; i < n; ++i) {
    A.block<3, 3>(0, 3 * i).setIdentity();
    A.block<3, 3>(3, 3 * i) = stability::Skew((p_OC[i] - p_ref) / L);
    f.segment<3>(3 * i) = -phi[i] * nhat_C[i];
  }
  // (A Aᵀ) is singular for collinear contacts (no moment about their line): pseudo-inverse.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A * A.transpose());
  const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();
  const double cutoff = 1e-12 * lambda.cwiseAbs().maxCoeff();
  Eigen::Matrix<double, 6, 1> y = eig.eigenvectors().transpose() * (A * f);
  for (int k = 0; k < 6; ++k) y[k] = lambda[k] > cutoff ? y[k] / lambda[k] : 0.0;
  f -= A.transpose() * (eig.eigenvectors() * y);

  BalancedForces out;
  out.f_C.resize(n);
  out.tilt.resize(n);
  double total = 0;
  for (int i = 0; i < n; ++i) total += f.segment<3>(3 * i).norm();
  if (!std::isfinite(total) || total <= 0) return std::nullopt;
  const double scale = n * grip_force / total;
  for (int i = 0; i < n; ++i) {
    out.f_C[i] = scale * f.segment<3>(3 * i);
    const double magnitude = out.f_C[i].norm();
    if (magnitude < min_share * grip_force) return std::nullopt;
    const double pressing = -out.f_C[i].dot(nhat_C[i]);
    out.tilt[i] = std::atan2(out.f_C[i].cross(nhat_C[i]).norm(), pressing);
    out.max_tilt = std::max(out.max_tilt, out.tilt[i]);
  }
  return out;
}

}  // namespace grasp::planner
