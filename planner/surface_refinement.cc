#include "planner/surface_refinement.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace grasp::planner {

Eigen::Vector3d SurfacePatch::PointAt(const Eigen::Vector2d& u) const {
  const double h = -0.5 * (kappa1 * u[0] * u[0] + kappa2 * u[1] * u[1]);
  return p_OC + u[0] * d1_C + u[1] * d2() + h * nhat_C;
}

Eigen::Vector3d SurfacePatch::NormalAt(const Eigen::Vector2d& u) const {
  return (nhat_C + kappa1 * u[0] * d1_C + kappa2 * u[1] * d2()).normalized();
}

std::optional<RefinedContacts> RefineOnSurface(const std::vector<SurfacePatch>& patches,
                                               const Eigen::Vector3d& p_ref, double L, double max_offset, double accept_residual, int iterations) {
  const int n = static_cast<int>(patches.size());
  if (n < 2 || n > 5) return std::nullopt;
  const int vars = 3 * n;  // (u1, u2) / max_offset and φ / mean φ per contact
  RefinedContacts out;
  out.offset.assign(n, Eigen::Vector2d::Zero());
  out.p_OC.resize(n);
  out.nhat_C.resize(n);
  // Sizes bounded by 5 contacts, so nothing here touches the heap in the hot loop.
  using Vars = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 15, 1>;
  Vars psi = Vars::Ones(n);  // φ / mean φ
  Eigen::Matrix<double, 7, Eigen::Dynamic, 0, 7, 15> J(7, vars);
  Eigen::Matrix<double, 7, 1> r;
  Eigen::Vector3d d2[5];  // each patch's second principal direction, once (d2() is a cross product)
  for (int i = 0; i < n; ++i) d2[i] = patches[i].d2();
  for (int it = 0;; ++it) {
    // The wrenches at the current offsets, and the residual with the normalisation row.
    r.setZero();
    J.setZero();
    for (int i = 0; i < n; ++i) {
      const SurfacePatch& s = patches[i];
      const Eigen::Vector2d& u = out.offset[i];
      // s.PointAt(u) and s.NormalAt(u), with d2 computed once.
      out.p_OC[i] = s.p_OC + u[0] * s.d1_C + u[1] * d2[i] + (-0.5 * (s.kappa1 * u[0] * u[0] + s.kappa2 * u[1] * u[1])) * s.nhat_C;
      out.nhat_C[i] = (s.nhat_C + s.kappa1 * u[0] * s.d1_C + s.kappa2 * u[1] * d2[i]).normalized();
      const Eigen::Vector3d c = (out.p_OC[i] - p_ref) / L;
      const Eigen::Vector3d& nh = out.nhat_C[i];
      r.head<3>() += psi[i] * nh;
      r.segment<3>(3) += psi[i] * c.cross(nh);
      r[6] += psi[i];
      J.block<3, 1>(0, 3 * i + 2) = nh;
      J.block<3, 1>(3, 3 * i + 2) = c.cross(nh);
      J(6, 3 * i + 2) = 1;
      // d/du_k of [n; c × n] = [κ_k d_k; (d_k / L) × n + c × κ_k d_k], scaled by max_offset.
      const Eigen::Vector3d d[2] = {s.d1_C, d2[i]};
      const double kappa[2] = {s.kappa1, s.kappa2};
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d dn = kappa[k] * d[k];
        J.block<3, 1>(0, 3 * i + k) = psi[i] * max_offset * dn;
        J.block<3, 1>(3, 3 * i + k) = psi[i] * max_offset * ((d[k] / L).cross(nh) + c.cross(dn));
      }
    }
    r[6] -= n;
    out.residual = r.head<6>().norm() / n;
    if (out.residual < 1e-9 || it == iterations) break;
    // The smallest step that zeroes the linearised residual: Δ = -Jᵀ (J Jᵀ + μ I)⁻¹ r;
    // μ keeps collinear contacts (which cannot balance a moment about their line) finite.
    // J Jᵀ is symmetric: its lower triangle, mirrored (each entry the same sum, in the same
    // order, as the full product's).
    // J Jᵀ is symmetric: its lower triangle, mirrored (each entry the same sum, in the same
    // order, as the full product's).
    Eigen::Matrix<double, 7, 7> JJt;
    for (int a = 0; a < 7; ++a) {
      for (int b = a; b < 7; ++b) JJt(a, b) = JJt(b, a) = J.row(b).dot(J.row(a));
    }
    JJt.diagonal().array() += 1e-10 * JJt.trace() + 1e-300;
    const Eigen::LDLT<Eigen::Matrix<double, 7, 7>> ldlt(JJt);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    const Vars step = -J.transpose() * ldlt.solve(r);
    if (!step.allFinite()) return std::nullopt;
    for (int i = 0; i < n; ++i) {
      out.offset[i] += max_offset * step.segment<2>(3 * i);
      psi[i] += step[3 * i + 2];
      if (out.offset[i].norm() > max_offset || psi[i] <= 0) return std::nullopt;
    }
  }
  if (!(out.residual <= accept_residual)) return std::nullopt;
  return out;
}

}  // namespace grasp::planner
