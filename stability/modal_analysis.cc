#include "stability/modal_analysis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace grasp::stability {
namespace {

using Eigen::Vector3d;
using Matrix5d = Eigen::Matrix<double, 5, 5>;
using Matrix65d = Eigen::Matrix<double, 6, 5>;

/// Orthonormal basis of the complement of the (scaled) spin mode, 6×5.
Matrix65d ComplementBasis(const Vector6d& spin_L) {
  Eigen::HouseholderQR<Eigen::Matrix<double, 6, 1>> qr(spin_L.normalized());
  const Matrix6d Q = qr.householderQ();
  return Q.rightCols<5>();
}

/// A symmetric eigen-decomposition that did not converge (it needs finite input) is an
/// error, not a result to read.
template <typename Solver>
const Solver& Checked(const Solver& solver) {
  if (solver.info() != Eigen::Success)
    throw std::invalid_argument("the eigen-decomposition of the grasp stiffness did not converge (non-finite entries?)");
  return solver;
}

/// The hot path's answer when the decomposition did not converge: no stiffness to rank.
RankingValue NotConverged(Vector6d* weakest_mode) {
  if (weakest_mode) weakest_mode->setZero();
  return RankingValue{-std::numeric_limits<double>::infinity(), false};
}

bool PositiveDefinite(double lambda_min, double lambda_abs_max) {
  return lambda_abs_max > 0.0 && lambda_min > kDefinitenessTolerance * lambda_abs_max;
}

}  // namespace

Vector6d LengthScale(double L) {
  Vector6d d;
  d << 1.0, 1.0, 1.0, 1.0 / L, 1.0 / L, 1.0 / L;
  return d;
}

double CalcCharacteristicLength(const std::vector<Contact>& contacts, const Vector3d& p_ref) {
  double sum = 0.0;
  for (const Contact& c : contacts) sum += (c.p_OC - p_ref).squaredNorm();
  const double L = contacts.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(contacts.size()));
  if (!(L > 0.0) || !std::isfinite(L)) {
    throw std::invalid_argument(
        "characteristic length is zero: every contact coincides with the reference point");
  }
  return L;
}

std::optional<Vector6d> FindSpinMode(const std::vector<Contact>& contacts, const Vector3d& p_ref,
                                     double L) {
  if (contacts.size() < 2) return std::nullopt;
  // The line through the two contacts farthest apart.
  std::size_t i_far = 0, j_far = 1;
  double d_far = -1.0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    for (std::size_t j = i + 1; j < contacts.size(); ++j) {
      const double d = (contacts[j].p_OC - contacts[i].p_OC).norm();
      if (d > d_far) { d_far = d; i_far = i; j_far = j; }
    }
  }
  if (!(d_far > kCollinearTolerance * L)) return std::nullopt;  // coincident contacts
  const Vector3d& p0 = contacts[i_far].p_OC;
  const Vector3d a = (contacts[j_far].p_OC - p0) / d_far;
  for (const Contact& c : contacts) {
    const Vector3d r = c.p_OC - p0;
    if ((r - r.dot(a) * a).norm() > kCollinearTolerance * L) return std::nullopt;
  }
  Vector6d spin;
  spin << (p0 - p_ref).cross(a), a;
  return spin;
}

ModalAnalysis AnalyzeModes(const Matrix6d& H, double L, const std::optional<Vector6d>& spin_mode) {
  ModalAnalysis m;
  const Matrix6d H_sym = 0.5 * (H + H.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> raw(H_sym);
  Checked(raw);
  m.eigenvalues = raw.eigenvalues();
  m.eigenvectors = raw.eigenvectors();
  m.min_eigenvalue = m.eigenvalues[0];

  const Vector6d d = LengthScale(L);
  const Matrix6d H_L = d.asDiagonal() * H_sym * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> scaled(H_L);
  Checked(scaled);
  m.scaled_eigenvalues = scaled.eigenvalues();
  m.scaled_modes = d.asDiagonal() * scaled.eigenvectors();
  const double abs_max = m.scaled_eigenvalues.cwiseAbs().maxCoeff();
  m.positive_definite = PositiveDefinite(m.scaled_eigenvalues[0], abs_max);

  if (spin_mode) {
    const Matrix65d Q = ComplementBasis(spin_mode->cwiseQuotient(d));
    const Eigen::SelfAdjointEigenSolver<Matrix5d> ranked(Q.transpose() * H_L * Q);
    Checked(ranked);
    m.ranking_value = ranked.eigenvalues()[0];
    m.weakest_mode = d.asDiagonal() * (Q * ranked.eigenvectors().col(0));
    m.ranked_modes_positive_definite = PositiveDefinite(m.ranking_value, abs_max);
    m.spin_mode_excluded = true;
  } else {
    m.ranking_value = m.scaled_eigenvalues[0];
    m.weakest_mode = m.scaled_modes.col(0);
    m.ranked_modes_positive_definite = m.positive_definite;
  }
  return m;
}

RankingValue CalcRankingValue(const Matrix6d& H, double L, const std::optional<Vector6d>& spin_mode,
                              Vector6d* weakest_mode) {
  const Vector6d d = LengthScale(L);
  const Matrix6d H_L = d.asDiagonal() * (0.5 * (H + H.transpose())) * d.asDiagonal();
  const int options = weakest_mode ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly;
  RankingValue r;
  if (spin_mode) {
    const Matrix65d Q = ComplementBasis(spin_mode->cwiseQuotient(d));
    const Eigen::SelfAdjointEigenSolver<Matrix5d> es(Q.transpose() * H_L * Q, options);
    if (es.info() != Eigen::Success) return NotConverged(weakest_mode);
    // The spin mode's eigenvalue is zero, so the largest |λ| of H_L is among these five.
    r.value = es.eigenvalues()[0];
    r.positive_definite = PositiveDefinite(r.value, es.eigenvalues().cwiseAbs().maxCoeff());
    if (weakest_mode) *weakest_mode = d.asDiagonal() * (Q * es.eigenvectors().col(0));
  } else {
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(H_L, options);
    if (es.info() != Eigen::Success) return NotConverged(weakest_mode);
    r.value = es.eigenvalues()[0];
    r.positive_definite = PositiveDefinite(r.value, es.eigenvalues().cwiseAbs().maxCoeff());
    if (weakest_mode) *weakest_mode = d.asDiagonal() * es.eigenvectors().col(0);
  }
  return r;
}

}  // namespace grasp::stability
