#include "stability/grasp_quality.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace grasp::stability {

FerrariCanny CalcFerrariCanny(const std::vector<Contact>& contacts, const Eigen::Vector3d& p_ref, double mu, double L) {
  if (!(mu >= 0) || !std::isfinite(mu)) throw std::invalid_argument("friction coefficient mu must be ≥ 0");
  if (!(L > 0)) throw std::invalid_argument("characteristic length L must be > 0");
  if (contacts.size() > 5) throw std::invalid_argument("Ferrari–Canny ε is computed for up to 5 contacts");
  // The primitive wrenches [f; (c × f) / L] of the pyramid edges, unit normal force.
  std::vector<Vector6d> w;
  for (const Contact& c : contacts) {
    const Eigen::Vector3d d2 = c.nhat_C.cross(c.d1_C);
    for (int k = 0; k < kFrictionPyramidSides; ++k) {
      const double a = 2 * M_PI * k / kFrictionPyramidSides;
      const Eigen::Vector3d f = -c.nhat_C + mu * (std::cos(a) * c.d1_C + std::sin(a) * d2);  // pushes in
      Vector6d wrench;
      wrench << f, (c.p_OC - p_ref).cross(f) / L;
      w.push_back(wrench);
    }
  }
  const int m = static_cast<int>(w.size());
  FerrariCanny out;
  if (m < 7) return out;  // a 6-D hull needs 7 points to hold the origin inside
  double scale = 0;
  for (const Vector6d& v : w) scale = std::max(scale, v.norm());
  const double tol = 1e-12 * scale;
  // Every hyperplane through 6 of the points that has all points on one side supports the
  // hull; the smallest offset from the origin over them is ε (facets are among them).
  double epsilon = std::numeric_limits<double>::infinity();
  std::array<int, 6> idx{0, 1, 2, 3, 4, 5};
  Eigen::Matrix<double, 5, 6> D;
  while (true) {
    for (int r = 0; r < 5; ++r) D.row(r) = (w[idx[r + 1]] - w[idx[0]]).transpose();
    // The normal spans the null space of D (rank 5 for points in general position).
    const Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(D);
    if (lu.rank() == 5) {
      Vector6d n = lu.kernel().col(0).normalized();
      double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
      const double base = n.dot(w[idx[0]]);
      for (const Vector6d& v : w) {
        const double s = n.dot(v) - base;
        hi = std::max(hi, s);
        lo = std::min(lo, s);
      }
      if (hi <= tol && lo >= -tol) return out;  // every point on one hyperplane: the hull is flat
      if (hi <= tol || lo >= -tol) {  // supporting: orient n outward, the offset is n·w0
        if (hi > tol) n = -n;
        epsilon = std::min(epsilon, n.dot(w[idx[0]]));
      }
    }
    // Next 6-subset in lexicographic order.
    int i = 5;
    while (i >= 0 && idx[i] == m - 6 + i) --i;
    if (i < 0) break;
    ++idx[i];
    for (int j = i + 1; j < 6; ++j) idx[j] = idx[j - 1] + 1;
  }
  if (std::isfinite(epsilon) && epsilon > tol) {
    out.epsilon = epsilon;
    out.force_closure = true;
  }
  return out;
}

}  // namespace grasp::stability
