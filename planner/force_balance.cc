#include "planner/force_balance.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "stability/grasp_stiffness.h"

namespace grasp::planner {

std::optional<BalancedForces> BalanceForces(const std::vector<Eigen::Vector3d>& p_OC,
                                            const std::vector<Eigen::Vector3d>& nhat_C,
                                            const Eigen::Vector3d& p_ref, double L, double grip_force,
                                            double min_share, const std::optional<Eigen::Matrix<double, 6, 1>>& load,
                                            BalanceFailure* why) {
  auto fail = [&](BalanceFailure reason) -> std::optional<BalancedForces> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (why) *why = BalanceFailure::kNone;
  const int n = static_cast<int>(p_OC.size());
  if (n < 2 || n > kMaxBalancedContacts) return fail(BalanceFailure::kNoPositiveDistribution);
  // Sizes bounded by kMaxBalancedContacts, so nothing here touches the heap.
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBalancedContacts, kMaxBalancedContacts>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBalancedContacts, 1>;
  // Step 1: nearly balancing normal magnitudes, closest to equal.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxBalancedContacts> G(6, n);
  for (int i = 0; i < n; ++i) {
    G.block<3, 1>(0, i) = nhat_C[i];
    G.block<3, 1>(3, i) = (p_OC[i] - p_ref).cross(nhat_C[i]) / L;
  }
  Square regularised = Square::Zero(n, n);  // (zeroed first: GCC 12 warns of the max-size storage)
  regularised.noalias() += G.transpose() * G;
  const double rho = 0.01 * regularised.trace() / n;
  regularised.diagonal().array() += rho;
  Vector rhs = Vector::Constant(n, rho * grip_force);
  // The pressing forces -φ_i n_i carry the load: their wrench Σ φ_i [n_i; c_i × n_i] equals
  // [F; d × F] (the columns of G are that wrench per unit φ, moments / L).
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  if (load) {
    w << load->head<3>(), load->tail<3>() / L;
    rhs.noalias() += G.transpose() * w;
  }
  const Vector phi = regularised.ldlt().solve(rhs);
  if (!phi.allFinite()) return fail(BalanceFailure::kNotFinite);
  if (phi.minCoeff() <= 0) return fail(BalanceFailure::kNoPositiveDistribution);

  // Step 2: project f = -φ n onto {A f = 0}, A = [I ... I; [c_1×] ... [c_n×]] (6 × 3n),
  // c_i = (p_i - p_ref) / L:  f ← f - Aᵀ (A Aᵀ)⁺ A f, with A Aᵀ and Aᵀ y in closed form.
  std::array<Eigen::Vector3d, kMaxBalancedContacts> f, c;
  Eigen::Vector3d c_sum = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> Af = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> AAt = Eigen::Matrix<double, 6, 6>::Zero();
  if (load) {  // the residual to remove is A f + [F; d × F / L]
    Af.head<3>() = load->head<3>();
    Af.tail<3>() = load->tail<3>() / L;
  }
  for (int i = 0; i < n; ++i) {
    c[i] = (p_OC[i] - p_ref) / L;
    f[i] = -phi[i] * nhat_C[i];
    c_sum += c[i];
    Af.head<3>() += f[i];
    Af.tail<3>() += c[i].cross(f[i]);
    AAt.bottomRightCorner<3, 3>() += c[i].squaredNorm() * Eigen::Matrix3d::Identity() - c[i] * c[i].transpose();
  }
  AAt.topLeftCorner<3, 3>() = n * Eigen::Matrix3d::Identity();
  AAt.bottomLeftCorner<3, 3>() = stability::Skew(c_sum);
  AAt.topRightCorner<3, 3>() = -stability::Skew(c_sum);
  // A Aᵀ is singular for two contacts (no moment about their line): pseudo-inverse then;
  // otherwise it is positive definite unless all contacts are collinear, and LDLT solves it.
  Eigen::Matrix<double, 6, 1> y;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(AAt);
  const double pivot_floor = 1e-12 * AAt.diagonal().maxCoeff();
  if (n > 2 && ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > pivot_floor) {
    y = ldlt.solve(Af);
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(AAt);
    if (eig.info() != Eigen::Success) return fail(BalanceFailure::kNotFinite);
    const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();
    const double cutoff = 1e-12 * lambda.cwiseAbs().maxCoeff();
    y = eig.eigenvectors().transpose() * Af;
    for (int k = 0; k < 6; ++k) y[k] = lambda[k] > cutoff ? y[k] / lambda[k] : 0.0;
    y = eig.eigenvectors() * y;
  }
  for (int i = 0; i < n; ++i) f[i] -= y.head<3>() + y.tail<3>().cross(c[i]);  // ([c×]ᵀ y = y × c)

  BalancedForces out;
  out.f_C.resize(n);
  out.tilt.resize(n);
  // The grip force is the mean normal force: the mean of the parts along the normals.
  double total = 0;
  for (int i = 0; i < n; ++i) total += -f[i].dot(nhat_C[i]);
  if (!std::isfinite(total)) return fail(BalanceFailure::kNotFinite);
  if (total <= 0) return fail(BalanceFailure::kPulls);
  const double scale = load ? 1.0 : n * grip_force / total;
  for (int i = 0; i < n; ++i) {
    out.f_C[i] = scale * f[i];
    // The share is of the normal force: a force mostly tangential holds by friction only.
    const double pressing = -out.f_C[i].dot(nhat_C[i]);
    if (pressing <= 0) return fail(BalanceFailure::kPulls);
    if (pressing < min_share * grip_force) return fail(BalanceFailure::kBelowShare);
    out.tilt[i] = std::atan2(out.f_C[i].cross(nhat_C[i]).norm(), pressing);
    out.max_tilt = std::max(out.max_tilt, out.tilt[i]);
  }
  return out;
}

}  // namespace grasp::planner
