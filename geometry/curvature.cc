#include "geometry/curvature.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace grasp::geometry {
namespace {

using Eigen::Vector3d;
constexpr int kTerms = 15;  // bivariate polynomial of degree 4
using Vector15d = Eigen::Matrix<double, kTerms, 1>;
using Matrix15d = Eigen::Matrix<double, kTerms, kTerms>;

/// 1, u, v, u², uv, v², u³, u²v, uv², v³, u⁴, u³v, u²v², uv³, v⁴.
Vector15d Monomials(double u, double v) {
  const double u2 = u * u, v2 = v * v;
  Vector15d m;
  m << 1, u, v, u2, u * v, v2, u2 * u, u2 * v, u * v2, v2 * v, u2 * u2, u2 * u * v, u2 * v2, u * v2 * v, v2 * v2;
  return m;
}

/// The fit's weight of a vertex at squared distance d2 within radius² r2: (1 - d²/ρ²)², a
/// compact, smooth kernel close to a Gaussian of σ = ρ/2 (0.56 against 0.61 at d = ρ/2)
/// that needs no exp().
double Kernel(double d2, double r2) {
  const double t = 1.0 - d2 / r2;
  return t > 0.0 ? t * t : 0.0;
}

/// Any unit vector perpendicular to n.
Vector3d Perpendicular(const Vector3d& n) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return n.cross(a).normalized();
}

}  // namespace

CurvatureEstimator::CurvatureEstimator(const TriangleMesh& mesh, const CurvatureOptions& options)
    : mesh_(mesh), options_(options) {
  if (mesh.num_faces() == 0) throw std::invalid_argument("CurvatureEstimator: the mesh has no faces");
  vertex_normals_ = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  double edge_sum = 0.0;
  for (Eigen::Index f = 0; f < mesh.num_faces(); ++f) {
    const Vector3d a = mesh.Corner(f, 0), b = mesh.Corner(f, 1), c = mesh.Corner(f, 2);
    const Vector3d area_normal = 0.5 * (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) vertex_normals_.row(mesh.F(f, k)) += area_normal.transpose();
    edge_sum += (b - a).norm() + (c - b).norm() + (a - c).norm();
  }
  vertex_normals_.rowwise().normalize();
  mean_edge_ = edge_sum / (3.0 * static_cast<double>(mesh.num_faces()));
  radius_ = options.radius > 0.0 ? options.radius : options.radius_in_edges * mean_edge_;
  grid_ = std::make_unique<PointGrid>(mesh.V, radius_);
}

SurfaceCurvature CurvatureEstimator::At(const Vector3d& p, const Vector3d* facing) const {
  // One grid query at the largest radius; tighter fits filter the same neighbourhood.
  Neighbourhood hood;
  double gathered = radius_;
  for (int attempt = 0; attempt < 4; ++attempt) {
    hood.points.clear();
    hood.normals.clear();
    hood.d2.clear();
    grid_->ForEachWithin(p, gathered, [&](int i, double d2) {
      if (facing && vertex_normals_.row(i).dot(*facing) < 0) return;  // another sheet
      hood.points.push_back(mesh_.V.row(i).transpose());
      hood.normals.push_back(vertex_normals_.row(i).transpose());
      hood.d2.push_back(d2);
    });
    if (hood.points.size() >= 2 * kTerms) break;
    gathered *= 1.5;  // too sparse for the 15 coefficients: widen
  }
  // Choose the radius from a first guess of the largest curvature, so that ρ max|κ| stays
  // within max_bend; then check it with the fit itself, and tighten while it does not hold
  // (a fit over a neighbourhood that wraps round underestimates the bend).
  const double floor = std::min(gathered, options_.min_radius_in_edges * mean_edge_);
  const double guess = EstimateLargestCurvature(p, hood, floor);
  double radius = guess > 0.0 ? std::clamp(options_.max_bend / guess, floor, gathered) : gathered;
  SurfaceCurvature fit = Fit(p, hood, radius);
  for (int pass = 0; pass < 4 && fit.valid; ++pass) {
    const double kappa = std::max(std::abs(fit.kappa1), std::abs(fit.kappa2));
    if (radius * kappa <= options_.max_bend * 1.05 || radius <= floor) break;
    radius = std::max(options_.max_bend / kappa, floor);
    fit = Fit(p, hood, radius);
  }
  return fit;
}

double CurvatureEstimator::EstimateLargestCurvature(const Vector3d& p, const Neighbourhood& hood,
                                                    double radius) const {
  // Weingarten: n(q) - n(p) ≈ -S (q - p) on the tangent plane, S the shape operator. Fit the
  // 2×2 S to the vertex normals within `radius` by least squares; return max |eig(S)|.
  const double r2 = radius * radius;
  Vector3d n0 = Vector3d::Zero();
  for (std::size_t i = 0; i < hood.points.size(); ++i) n0 += Kernel(hood.d2[i], r2) * hood.normals[i];
  if (n0.norm() == 0.0) return 0.0;
  n0.normalize();
  const Vector3d t1 = Perpendicular(n0), t2 = n0.cross(t1);
  Eigen::Matrix2d XtX = Eigen::Matrix2d::Zero(), XtY = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < hood.points.size(); ++i) {
    const double w = Kernel(hood.d2[i], r2);
    if (w == 0.0) continue;
    const Vector3d d = hood.points[i] - p, dn = hood.normals[i] - n0;
    const Eigen::Vector2d x(d.dot(t1), d.dot(t2)), y(dn.dot(t1), dn.dot(t2));
    XtX += w * x * x.transpose();
    XtY += w * x * y.transpose();
  }
  if (std::abs(XtX.determinant()) <= 1e-30 * XtX.squaredNorm()) return 0.0;
  const Eigen::Matrix2d S = XtX.inverse() * XtY;
  if (!S.allFinite()) return 0.0;  // no guess: the caller fits at the gathered radius
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return 0.0;
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

SurfaceCurvature CurvatureEstimator::Fit(const Vector3d& p, const Neighbourhood& hood, double radius) const {
  // At least the 2 × 15 nearest vertices, whatever the radius asked for (the kernel gives
  // the farthest of them weight zero, hence the margin).
  const std::size_t inside = static_cast<std::size_t>(
      std::count_if(hood.d2.begin(), hood.d2.end(), [&](double d2) { return d2 < radius * radius; }));
  if (inside < 2 * kTerms && hood.d2.size() >= 2 * kTerms) {
    std::vector<double> d2 = hood.d2;
    std::nth_element(d2.begin(), d2.begin() + (2 * kTerms - 1), d2.end());
    radius = std::max(radius, 1.2 * std::sqrt(d2[2 * kTerms - 1]));
  }
  const double r2 = radius * radius;
  std::vector<int> used;
  used.reserve(hood.points.size());
  Vector3d normal_sum = Vector3d::Zero();
  Eigen::VectorXd w(hood.points.size());
  for (std::size_t i = 0; i < hood.points.size(); ++i) {
    const double wi = Kernel(hood.d2[i], r2);
    if (wi == 0.0) continue;
    w[static_cast<Eigen::Index>(used.size())] = std::sqrt(wi);
    used.push_back(static_cast<int>(i));
    normal_sum += wi * hood.normals[i];
  }
  SurfaceCurvature out;
  out.p_OS = p;
  out.neighbours = static_cast<int>(used.size());
  if (used.size() < static_cast<std::size_t>(kTerms) || normal_sum.norm() == 0.0) {
    return out;  // valid = false: too few vertices near p to fit a surface
  }
  const Eigen::Index n_used = static_cast<Eigen::Index>(used.size());

  // Fit h(u, v) in the tangent frame (t1, t2, n) of the weighted vertex normal at p, by
  // weighted least squares through the normal equations (AᵀW A) c = AᵀW h. The frame need
  // not be level: the curvature below is exact for any slope of the fit at the origin (a
  // second fit in a levelled frame changed no figure of curvature_test.cc and doubled the
  // cost on scans).
  const Vector3d n_frame = normal_sum.normalized();
  const Vector3d t1 = Perpendicular(n_frame), t2 = n_frame.cross(t1);
  const double scale = 1.0 / radius;  // fit in units of the radius: well conditioned
  Eigen::Matrix<double, Eigen::Dynamic, kTerms> A(n_used, kTerms);
  Eigen::VectorXd b(n_used);
  for (Eigen::Index k = 0; k < n_used; ++k) {
    const Vector3d d = (hood.points[used[k]] - p) * scale;
    A.row(k) = w[k] * Monomials(d.dot(t1), d.dot(t2)).transpose();
    b[k] = w[k] * d.dot(n_frame);
  }
  Matrix15d AtA = Matrix15d::Zero();
  AtA.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
  const Eigen::LDLT<Matrix15d, Eigen::Lower> ldlt(AtA);
  if (ldlt.info() != Eigen::Success) return out;  // valid = false
  const Vector15d coeff = ldlt.solve(A.transpose() * b);
  const Vector3d origin = p + (coeff[0] / scale) * n_frame;  // the fitted point above p
  const Vector3d n = (n_frame - coeff[1] * t1 - coeff[2] * t2).normalized();  // its normal

  // Curvature of the graph z = h(u, v) at (0, 0) with h in metres: h_uu = 2 c3 scale etc.
  const double hu = coeff[1], hv = coeff[2];
  const double huu = 2.0 * coeff[3] * scale, huv = coeff[4] * scale, hvv = 2.0 * coeff[5] * scale;
  Eigen::Matrix2d I, II;
  I << 1 + hu * hu, hu * hv, hu * hv, 1 + hv * hv;
  const double W = std::sqrt(1 + hu * hu + hv * hv);
  II << huu, huv, huv, hvv;
  II /= W;
  // Shape operator S = I⁻¹ II: its eigenvalues bend towards +n; convex (bending away from
  // the outward normal) is positive in the seed's convention, hence the minus sign. S is
  // similar to a symmetric matrix, so it is decomposed as the generalised symmetric
  // problem II v = λ I v (I positive definite): real eigenvalues, ascending, and
  // I-orthogonal eigenvectors, whose tangent vectors below are orthogonal in space. A
  // general (non-symmetric) solver may fail on a near-degenerate patch and leave its
  // eigenvectors uncomputed (found by fuzzing): any failure is an invalid fit.
  if (!coeff.allFinite() || !I.allFinite() || !II.allFinite()) return out;  // valid = false
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(II, I);
  if (es.info() != Eigen::Success || !es.eigenvalues().allFinite() || !es.eigenvectors().allFinite())
    return out;
  // λ ascending: κ1 = -λ0 is the larger curvature, its direction the first eigenvector.
  const Eigen::Vector2d lambda = es.eigenvalues();
  const Eigen::Vector2d e1 = es.eigenvectors().col(0);
  out.kappa1 = -lambda[0];
  out.kappa2 = -lambda[1];
  const Vector3d normal = n;  // (n_frame - ∇h) / W: the fit's normal at the surface point
  Vector3d d1 = e1[0] * (t1 + hu * n_frame) + e1[1] * (t2 + hv * n_frame);
  d1 = (d1 - d1.dot(normal) * normal).normalized();
  out.p_OS = origin;
  out.nhat = normal;
  out.d1 = d1;
  out.d2 = normal.cross(d1);
  out.valid = out.d1.allFinite() && std::isfinite(out.kappa1) && std::isfinite(out.kappa2);
  return out;
}

}  // namespace grasp::geometry
